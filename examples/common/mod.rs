//! Flags and the scene run shared by the specimen examples: each example runs the scene of its
//! specimen (`iksph new NAME`) with the flags applied, through the same library path as
//! `iksph run`, and writes the same files.
#![allow(dead_code)]

use clap::Parser;
use iksph::coupling::CouplingKind;
use iksph::scene::{PackingKind, RunOptions, RunOutcome, Scene};
use std::path::PathBuf;

/// Command-line flags of a specimen example.
#[derive(Parser, Debug)]
pub struct Flags {
    /// Particle spacing Δx [m] (default: the specimen's scene).
    #[arg(long)]
    pub dx: Option<f64>,
    /// Loading rate: platen closing speed [m/s], or the slope's overload rate [1/s].
    #[arg(long)]
    pub rate: Option<f64>,
    /// Fracture coupling: degrade (stress_degradation, the default), pair (pair_mask) or row
    /// (row_mask).
    #[arg(long)]
    pub coupling: Option<CouplingKind>,
    /// Particle packing: square (the scene's default), hexagonal, jittered or relaxed
    /// (`[specimen] packing`).
    #[arg(long)]
    pub packing: Option<PackingKind>,
    /// Largest jitter offset over Δx, with `--packing jittered` or `relaxed` [default 0.2].
    #[arg(long)]
    pub jitter_fraction: Option<f64>,
    /// Seed of the jitter, with `--packing jittered` or `relaxed` [default 1].
    #[arg(long)]
    pub jitter_seed: Option<u64>,
    /// Three-point crack shielding (`[failure] shielding = true`).
    #[arg(long)]
    pub shielding: bool,
    /// Check the criterion on the kernel-averaged stress (`[failure] nonlocal = true`).
    #[arg(long)]
    pub nonlocal: bool,
    /// The band onset σ_0 under the nonlocal check: own or checked (`[failure] band_onset`).
    #[arg(long)]
    pub band_onset: Option<iksph::damage::BandOnset>,
    /// The nonlocal check's averaging radius ℓ [m], fixed whatever Δx
    /// (`[failure] nonlocal_radius_m`; default 2h).
    #[arg(long)]
    pub nonlocal_radius: Option<f64>,
    /// Coulomb friction μ_r of failed particles (`[failure] residual_friction`).
    #[arg(long)]
    pub residual_friction: Option<f64>,
    /// PDSM search radius r_d [m]: a flaw's aperture is 2 r_d and its tips are half-discs of
    /// radius r_d (`[pdsm] radius_m`; default: the scene's `radius_over_h` × h, which scales
    /// with Δx).
    #[arg(long)]
    pub pdsm_radius: Option<f64>,
    /// Output folder [default: out/<example>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
}

/// The scene of example `name` with the flags applied, and its output folder.
pub fn scene(name: &str, flags: &Flags) -> (Scene, PathBuf) {
    let mut scene = match flags.dx {
        Some(dx) => Scene::example_at(name, dx),
        None => Scene::example(name),
    }
    .expect("every example has a scene");
    if let Some(rate) = flags.rate {
        match (&mut scene.platens, &mut scene.gravity) {
            (Some(p), _) => p.speed_m_s = rate,
            (None, Some(g)) => g.overload_rate_per_s = Some(rate),
            (None, None) => {}
        }
    }
    if let Some(c) = flags.coupling {
        scene.failure.coupling = c;
    }
    if let Some(p) = flags.packing {
        scene.specimen.packing = p;
    }
    // Left as given otherwise: the scene check refuses jitter fields without a jittered packing.
    scene.specimen.jitter_fraction = flags.jitter_fraction.or(scene.specimen.jitter_fraction);
    scene.specimen.jitter_seed = flags.jitter_seed.or(scene.specimen.jitter_seed);
    scene.failure.shielding |= flags.shielding;
    scene.failure.nonlocal |= flags.nonlocal;
    if flags.band_onset.is_some() {
        scene.failure.band_onset = flags.band_onset;
    }
    if flags.nonlocal_radius.is_some() {
        scene.failure.nonlocal_radius_m = flags.nonlocal_radius;
    }
    if flags.residual_friction.is_some() {
        scene.failure.residual_friction = flags.residual_friction;
    }
    if let Some(r) = flags.pdsm_radius {
        scene.pdsm.radius_over_h = None;
        scene.pdsm.radius_m = Some(r);
    }
    let out = flags
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(name));
    (scene, out)
}

/// Run example `name`'s scene with the command-line flags, print progress, the peak and the
/// files written; exit non-zero with the error otherwise. Returns the scene that ran and its
/// outcome.
pub fn run(name: &str) -> (Scene, RunOutcome) {
    let flags = Flags::parse();
    let (scene, out) = scene(name, &flags);
    let text = scene.to_toml();
    let plan = scene.check(&text, name).unwrap_or_else(|e| fail(&e));
    println!(
        "{name}: {} particles ({} removed or flagged by PDSM), Δx {} m, coupling {}, ≈ {} steps; writing {}",
        plan.particles,
        plan.pdsm_marked,
        scene.specimen.dx_m,
        scene.failure.coupling.name(),
        plan.estimated_steps,
        out.display()
    );
    let labels = plan.curve.labels();
    let mut k = 0usize;
    let progress = &mut |p: &iksph::scene::Progress| {
        k += 1;
        if !flags.quiet && k.is_multiple_of(20) {
            let s = p.sample;
            println!(
                "t = {:.3e} s  {} {:.4}  {} {:.3}  failed: {} tensile, {} shear",
                s.time,
                labels.x,
                s.strain * labels.x_scale,
                labels.y,
                s.stress * labels.y_scale,
                s.tensile,
                s.shear
            );
        }
    };
    let outcome = iksph::scene::run(&scene, &text, name, &RunOptions::new(&out), progress)
        .unwrap_or_else(|e| fail(&e));
    let rec = &outcome.record;
    let peak = rec.peak_sample();
    println!(
        "peak {} {:.4} at {} {:.4}; at the end {} tensile, {} shear failures; max E_kin/E_strain to peak {:.1e}; {} steps in {:.0} s",
        labels.y,
        peak.stress * labels.y_scale,
        labels.x,
        peak.strain * labels.x_scale,
        rec.samples.last().map_or(0, |s| s.tensile),
        rec.samples.last().map_or(0, |s| s.shear),
        rec.max_kinetic_ratio_to_peak(),
        rec.steps,
        rec.wall_seconds
    );
    println!("wrote {} files into {}", outcome.files.len(), out.display());
    (scene, outcome)
}

fn fail(e: &dyn std::fmt::Display) -> ! {
    eprintln!("error: {e}");
    std::process::exit(1)
}
