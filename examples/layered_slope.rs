//! A slope with a weak seam (issue 17): the paper slope's geometry, rock and quasi-static
//! gravity overload (λ = 1 /s) with one weak seam instead of the joint set — 3 Δx thick,
//! dipping 45° out of the face 5 m above the toe, c 30 kPa, φ 30°, σ_t 10 kPa
//! (`iksph::paper::WeakSeam::default_for`). The wedge above the seam can slide on it; limit
//! equilibrium (Hoek & Bray) gives the overload factor at which it does,
//! F_c = c L / (ρ g A (sin ψ − cos ψ tan φ)) = 1.05.
//!
//! Runs the scene `iksph new layered_slope` (`--dx` rebuilds it with the seam 3 Δx thick),
//! writes every file of a scene run into `out/layered_slope/`, and prints the overload factor
//! at the first failure (in the seam and in the rock), at mobilisation (the largest displacement
//! above Δx), the share of the failed particles that lie in the seam there, and last the line
//! `mobilisation against limit equilibrium: <pct>`.
//!
//! Default Δx = 0.35 m (11.7 k particles, ≈ 10 min on 2 cores); `--dx 0.7` is ≈ 8× faster
//! (its seam is then 2.1 m thick).
//!
//! Run: `cargo run --release --example layered_slope [-- --dx 0.7]`
mod common;

use iksph::paper::{Slope, WeakSeam};
use iksph::specimen::point_in_polygon;

fn main() {
    let (scene, outcome) = common::run("layered_slope");
    let Some(failures) = &outcome.failures else {
        return;
    };
    let dx = scene.specimen.dx_m;
    let seam = WeakSeam::default_for(dx);
    let rock = iksph::paper::paper_rock();
    let critical = seam.critical_overload(rock.density(), 9.81);
    let slope = Slope::new(dx);
    let o = slope.observations(&failures.map(), &outcome.record);
    let band = seam.band();
    let rate = scene
        .gravity
        .as_ref()
        .and_then(|g| g.overload_rate_per_s)
        .unwrap_or(1.0);
    // First failure (as an overload factor) inside and outside the seam, and the seam's share
    // of the failures at mobilisation.
    let (mut first_seam, mut first_rock) = (f64::INFINITY, f64::INFINITY);
    let mobilised = o.mobilisation_overload.map_or(f64::INFINITY, |f| f / rate);
    let (mut failed, mut in_seam) = (0usize, 0usize);
    for (i, &p) in failures.positions.iter().enumerate() {
        let t = failures.times[i];
        if !failures.modes[i].is_failed() || t.is_nan() {
            continue;
        }
        let inside = point_in_polygon(p, &band);
        if inside {
            first_seam = first_seam.min(t * rate);
        } else {
            first_rock = first_rock.min(t * rate);
        }
        if t <= mobilised {
            failed += 1;
            in_seam += usize::from(inside);
        }
    }
    let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    println!(
        "first failure in the seam at F_o {first_seam:.3}, in the rock at F_o {first_rock:.3}"
    );
    println!(
        "mobilisation (displacement > Δx) at F_o {}; limit equilibrium F_c {critical:.3}",
        f(o.mobilisation_overload)
    );
    println!(
        "at mobilisation: {failed} failed particles, {:.1} % of them in the seam; {} of the slope failed",
        100.0 * in_seam as f64 / failed.max(1) as f64,
        o.failed_at_mobilisation
            .map_or("–".to_string(), |v| format!("{:.1} %", 100.0 * v))
    );
    match o.mobilisation_overload {
        Some(m) => println!(
            "mobilisation against limit equilibrium: {:+.1}%",
            100.0 * (m / critical - 1.0)
        ),
        None => println!("mobilisation against limit equilibrium: not mobilised"),
    }
}
