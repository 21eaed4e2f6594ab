//! Flaw-tip stress before the first failure (issue 16): what the failure check reads at a flaw
//! tip, the particle's own stress against the kernel average of the nonlocal check, and whether
//! it explains where the run first fails — at one spacing per run, so that runs at several
//! spacings can be set side by side.
//!
//! The example runs a specimen's scene (default specimen (1), `single_flaw`; the flags of the
//! specimen examples apply) until the far-field stress reaches `--load-mpa` (default 1.5 MPa, below
//! the first softening of specimen (1) at every spacing measured), checks that no particle has failed or started
//! softening, and prints, for the own stress σ_i ([`SimulationView::stress`]) and for the average
//! σ̄_i ([`SimulationView::averaged_stresses`]):
//! - the **predicted first failure**: the far-field stress `S · min_i λ_i` at which the scene's
//!   criterion is first met if the stress field grows in proportion to the load
//!   (`iksph::failure::load_factor`), with the particle, its mode and its distance to the nearest
//!   flaw tip (in mm and in Δx);
//! - the **tip profile**: the largest major principal stress over the far-field stress, σ1/S, in
//!   rings of one Δx around the flaw tips (ring k holds the particles between k Δx and (k+1) Δx
//!   of a tip), own and averaged.
//!
//! With `--to-failure` the run goes on to the far-field stress at which the first particle
//! starts softening (crack band) and at which the first particle fails, and where they are.
//!
//! Run: `cargo run --release --example flaw_tip [-- --dx 1.25e-3 --packing relaxed
//! --jitter-fraction 0.05 --nonlocal --to-failure]`
mod common;

use clap::Parser;
use iksph::SimulationView;
use iksph::failure::{FailureMode, MohrCoulomb, load_factor};
use iksph::loading::{Curve, failure_counts};
use iksph::scene::Scene;
use iksph::{Stress, Vector};

#[derive(Parser)]
#[command(about = "Flaw-tip stress before the first failure: own against kernel-averaged")]
struct Flags {
    #[command(flatten)]
    specimen: common::Flags,
    /// The specimen's scene.
    #[arg(long, default_value = "single_flaw")]
    scene: String,
    /// Far-field stress at which the stress field is read [MPa].
    #[arg(long, default_value_t = 1.5)]
    load_mpa: f64,
    /// Go on to the first softening and the first failure.
    #[arg(long)]
    to_failure: bool,
    /// Rings of one Δx in the tip profile.
    #[arg(long, default_value_t = 6)]
    rings: usize,
}

/// Steps between two readings of the far-field stress.
const CHUNK: u64 = 10;

fn main() {
    let flags = Flags::parse();
    let (scene, _) = common::scene(&flags.scene, &flags.specimen);
    let built = scene.build().unwrap_or_else(|e| fail(&e));
    let Some(criterion) = built.strength else {
        fail(&"the scene has no failure criterion (`[failure] criterion`)")
    };
    if built.weibull.is_some() {
        println!("note: the strengths are heterogeneous; λ below uses the mean strengths");
    }
    let tips: Vec<Vector> = built.fissures.iter().flat_map(|f| [f.a, f.b]).collect();
    if tips.is_empty() {
        fail(&"the scene has no fissures: no flaw tip to read");
    }
    let mut sim = Scene::simulation_of(&built).unwrap_or_else(|e| fail(&e));
    let size = Vector::new(
        scene.specimen.width_m.unwrap_or(f64::NAN),
        scene.specimen.height_m.unwrap_or(f64::NAN),
    );
    let far_field = |sim: &dyn SimulationView| Curve::AxialStress.measure(sim, size, 0.0).stress;
    let dx = sim.spacing();
    println!(
        "{}: Δx {:.4} mm, {} particles, {} flaw tips, nonlocal check {}",
        flags.scene,
        dx * 1e3,
        sim.len(),
        tips.len(),
        if built.nonlocal_failure { "on" } else { "off" }
    );
    let target = flags.load_mpa * 1e6;
    let mut watch = Watch::default();
    while far_field(sim.as_ref()) < target {
        sim.run_steps(CHUNK).unwrap_or_else(|e| fail(&e));
        watch.look(sim.as_ref(), &far_field, &tips, dx);
    }
    let s = far_field(sim.as_ref());
    let (failed, softening) = counts(sim.as_ref());
    println!(
        "read at step {}: far field {:.4} MPa; {failed} failed, {softening} softening{}",
        sim.steps(),
        s * 1e-6,
        if failed + softening > 0 {
            " (past the first softening: lower --load-mpa for a prediction)"
        } else {
            ""
        }
    );
    let own: Vec<Stress> = (0..sim.len()).map(|i| sim.stress(i)).collect();
    let averaged = sim.averaged_stresses();
    let x = sim.positions().to_vec();
    // Only intact particles are checked (seeded fissure particles are failed from the start).
    let intact: Vec<bool> = (0..sim.len())
        .map(|i| sim.failure_modes().is_none_or(|m| !m[i].is_failed()))
        .collect();
    println!(
        "predicted first failure (far field S·min λ; σ1 own: the particle's own major stress \
         then, the crack band's onset σ_0):\n  {:<9} {:>9} {:>8} {:>8} {:>8} {:>9} {:>12}",
        "stress", "S [MPa]", "mode", "r [mm]", "r/Δx", "particle", "σ1 own [MPa]"
    );
    for (name, field) in [("own", &own), ("averaged", &averaged)] {
        match weakest(&criterion, field, &intact) {
            Some((i, k, mode)) => {
                let r = nearest_tip(&tips, x[i]);
                println!(
                    "  {name:<9} {:>9.4} {:>8} {:>8.3} {:>8.2} {i:>9} {:>12.4}",
                    s * k * 1e-6,
                    mode_name(mode),
                    r * 1e3,
                    r / dx,
                    own[i].principal().major * k * 1e-6
                );
            }
            None => println!("  {name:<9} nothing fails at any load"),
        }
    }
    println!("tip profile, largest σ1/S in rings of one Δx around the tips:");
    println!(
        "  {:>5} {:>9} {:>8} {:>8}",
        "ring", "r [mm]", "own", "averaged"
    );
    // Each intact particle's ring, from its distance to the nearest tip (once).
    let ring_of: Vec<Option<usize>> = (0..x.len())
        .map(|i| intact[i].then(|| (nearest_tip(&tips, x[i]) / dx).floor() as usize))
        .collect();
    for k in 0..flags.rings {
        let ring = |field: &[Stress]| {
            (0..x.len())
                .filter(|&i| ring_of[i] == Some(k))
                .map(|i| field[i].principal().major)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        println!(
            "  {k:>5} {:>9.3} {:>8.3} {:>8.3}",
            (k as f64 + 0.5) * dx * 1e3,
            ring(&own) / s,
            ring(&averaged) / s
        );
    }
    if flags.to_failure {
        while !watch.failed {
            sim.run_steps(CHUNK).unwrap_or_else(|e| fail(&e));
            watch.look(sim.as_ref(), &far_field, &tips, dx);
        }
    }
}

/// What has happened so far: the first softening and the first failure, each printed (far-field
/// stress, particle, distance to the nearest tip) when it is first seen — within `CHUNK` steps.
#[derive(Default)]
struct Watch {
    softened: bool,
    failed: bool,
}

impl Watch {
    fn look(
        &mut self,
        sim: &dyn SimulationView,
        far_field: &dyn Fn(&dyn SimulationView) -> f64,
        tips: &[Vector],
        dx: f64,
    ) {
        let x = sim.positions();
        let first = |hit: &dyn Fn(usize) -> bool| (0..sim.len()).find(|&i| hit(i));
        if !self.softened
            && let Some(i) = sim.damage().and_then(|d| first(&|i| d[i] > 0.0))
        {
            self.softened = true;
            report("first softening", sim, far_field, i, x[i], tips, dx);
        }
        if !self.failed
            && let Some(m) = sim.failure_modes()
            && let Some(i) = first(&|i| broken(m[i]))
        {
            self.failed = true;
            let what = format!("first failure ({})", mode_name(m[i]));
            report(&what, sim, far_field, i, x[i], tips, dx);
        }
    }
}

fn report(
    what: &str,
    sim: &dyn SimulationView,
    far_field: &dyn Fn(&dyn SimulationView) -> f64,
    i: usize,
    x: Vector,
    tips: &[Vector],
    dx: f64,
) {
    let r = nearest_tip(tips, x);
    println!(
        "{what}: step {}, far field {:.4} MPa, particle {i}, {:.3} mm = {:.2} Δx from a tip",
        sim.steps(),
        far_field(sim) * 1e-6,
        r * 1e3,
        r / dx
    );
}

/// The particle whose stress needs the smallest load factor to fail, the factor and the mode.
fn weakest(
    criterion: &MohrCoulomb,
    field: &[Stress],
    intact: &[bool],
) -> Option<(usize, f64, FailureMode)> {
    field
        .iter()
        .enumerate()
        .filter(|(i, _)| intact[*i])
        .filter_map(|(i, s)| load_factor(criterion, *s).map(|(k, m)| (i, k, m)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Particles failed under load (tension or shear; `loading::failure_counts`) and softening now.
fn counts(sim: &dyn SimulationView) -> (usize, usize) {
    let (tensile, shear) = failure_counts(sim.failure_modes());
    let softening = sim
        .damage()
        .map_or(0, |d| d.iter().filter(|&&d| d > 0.0 && d < 1.0).count());
    (tensile + shear, softening)
}

/// Failed under load (tension or shear), not seeded as part of a fissure.
fn broken(m: FailureMode) -> bool {
    matches!(m, FailureMode::Tensile | FailureMode::Shear)
}

fn nearest_tip(tips: &[Vector], x: Vector) -> f64 {
    tips.iter()
        .map(|t| (*t - x).length())
        .fold(f64::INFINITY, f64::min)
}

fn mode_name(m: FailureMode) -> &'static str {
    match m {
        FailureMode::Intact => "intact",
        FailureMode::Tensile => "tensile",
        FailureMode::Shear => "shear",
        FailureMode::PreExisting => "pre-existing",
    }
}

fn fail(e: &dyn std::fmt::Display) -> ! {
    eprintln!("error: {e}");
    std::process::exit(1)
}
