//! Stability case: colliding rubber rings (Gray, Monaghan & Swift 2001; PHYSICS.md C4).
//!
//! Two rings (inner radius 30 mm, outer 40 mm, centres 82 mm apart) of a soft elastic material
//! (ρ 1, E 10⁷, ν 0.3975 in model units) meet at ±237.9 m/s (0.059 c0). Default Δx = 0.5 mm
//! (Gray et al.'s resolution, ≈ 17.6 k particles), h = 1.5 Δx, viscosity α = β = 1, XSPH 0.5,
//! energy equation. Run once with artificial stress (ε = 0.3, n = 4) and once without, both with
//! the clumping monitor at 0.4 Δx, to 120 µs.
//!
//! Expect (measured at Δx = 0.5 mm, 2026-12-13): without artificial stress two particles of the
//! same ring clump (0.5 Δx at 34.8 µs, 0.4 Δx at 35.7 µs) and the monitor stops the run with
//! `Error::Clumping`; with it the rings stay whole through the impact, and the first pair to
//! reach 0.4 Δx is a contact pair, one particle of each ring pressed together, at 86 µs. Energy
//! (kinetic + internal) is conserved to 5 × 10⁻¹⁴ in both.
//!
//! Writes `out/rubber_rings/{with,without}_artificial_stress_<k>.png` (every 20 µs, particles
//! coloured by ring) and prints the closest pair, the neighbour loss and the energy drift.
//! What the flags cost and buy: `--dx 1e-3` is ≈ 8× faster (there, with artificial stress, the
//! rings run to 120 µs with the closest pair at 0.50 Δx; without, the monitor stops at 55 µs).
//!
//! The same rings as a scene, with artificial stress and without the energy equation and the
//! clumping monitor: `iksph new rubber_rings` (`scenes/rubber_rings.toml`, docs/rock-tests.md).
//!
//! Run: `cargo run --release --example rubber_rings [-- --dx 1e-3] [--out DIR]`
use clap::Parser;
use iksph::effects::Effect;
use iksph::prelude::*;
use iksph::report::{Decorations, MapView, particle_map};
use std::path::{Path, PathBuf};

/// Colliding rubber rings, with and without artificial stress.
#[derive(Parser)]
struct Flags {
    /// Particle spacing Δx [m].
    #[arg(long, default_value_t = 0.5e-3)]
    dx: f64,
    /// Output folder.
    #[arg(long, default_value = "out/rubber_rings")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Flags { dx, out } = Flags::parse();
    std::fs::create_dir_all(&out)?;
    let av = ArtificialViscosity::new(1.0, 1.0)?;
    let with = (
        av,
        ArtificialStress::new(0.3, 4)?,
        Xsph::new(0.5)?,
        EnergyEquation,
    );
    run("with_artificial_stress", dx, &out, with)?;
    run(
        "without_artificial_stress",
        dx,
        &out,
        (av, Xsph::new(0.5)?, EnergyEquation),
    )?;
    Ok(())
}

fn run<X: Effect>(
    name: &str,
    dx: f64,
    out: &Path,
    effects: X,
) -> Result<(), Box<dyn std::error::Error>> {
    // Material and geometry (the left ring is the first half of the particles).
    let rubber = iksph::peers::ring_rubber();
    let rings = iksph::peers::colliding_rings(dx)?;
    let half = rings.len() / 2;
    // Model, integration.
    let mut sim = Simulation::builder(rings)
        .material(Material::elastic(rubber))
        .smoothing_ratio(1.5)
        .clumping_limit(0.4)
        .domain(Vector::splat(-0.5), Vector::splat(0.5))
        .effects(effects)
        .build()?;
    let energy =
        |s: &Simulation<_, _, _, _, _, X>| s.kinetic_energy() + s.internal_energy().unwrap_or(0.0);
    let e0 = energy(&sim);
    let view = MapView {
        lo: Vector::new(-0.12, -0.06),
        hi: Vector::new(0.12, 0.06),
        width_px: 900,
        dx,
    };
    let (mut closest, mut ratio, mut frame) = (f64::INFINITY, f64::INFINITY, 0);
    let t_end = 1.2e-4;
    // Output: a picture every 2e-5 s.
    let result = loop {
        if sim.time() >= frame as f64 * 2e-5 || sim.time() >= t_end {
            let title = format!("{name}: t = {:.1} us", sim.time() * 1e6);
            let img = particle_map(
                sim.positions(),
                &view,
                &title,
                &Decorations::default(),
                |i| {
                    if i < half {
                        [200, 60, 40]
                    } else {
                        [40, 90, 200]
                    }
                },
            );
            img.save(&out.join(format!("{name}_{frame}.png")))?;
            frame += 1;
        }
        if sim.time() >= t_end {
            break Ok(());
        }
        if let Err(e) = sim.run_steps(10) {
            break Err(e);
        }
        let st = sim.pair_statistics();
        closest = closest.min(st.min_distance);
        ratio = ratio.min(st.min_neighbour_ratio);
    };
    println!(
        "{name}: {} particles, t = {:.3e} s, closest pair {:.3} dx, min neighbour ratio {ratio:.2}, energy drift {:.1e}; {}",
        sim.len(),
        sim.time(),
        closest / dx,
        energy(&sim) / e0 - 1.0,
        match &result {
            Ok(()) => "ran to the end".to_string(),
            Err(e) => format!("stopped: {e}"),
        }
    );
    match result {
        Ok(()) | Err(iksph::Error::Clumping { .. }) => Ok(()),
        Err(e) => Err(e.into()),
    }
}
