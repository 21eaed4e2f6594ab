//! Strength reference: the Brazilian disc (indirect tension; PHYSICS.md C5).
//!
//! A 50 mm disc of the paper's rock (default Δx = 0.5 mm, ≈ 7 800 particles) with two flats cut
//! for a 20° loading arc is pressed between frictionless platens closing at 12 mm/s. Expect the
//! first failure in tension near the centre, a crack along the loaded diameter, and a peak load
//! P' = σ_t π D / (2 · 0.960) = 163.6 kN/m (Hondros factor for 2α = 20°).
//!
//! Flags: `--dx <m>`, `--rate <m/s>` (platen closing speed), `--coupling degrade|pair|row`,
//! `--packing square|hexagonal|jittered|relaxed` (with `--jitter-fraction <f>`, `--jitter-seed <n>`),
//! `--shielding`, `--nonlocal`, `--residual-friction <μ_r>`, `--out <dir>`, `--quiet`; the example runs the disc's scene through the same path
//! as `iksph run` and writes the same files, then prints the checks of PHYSICS.md C5.
//!
//! What the flags cost and buy (docs/accuracy-cost.md): `--dx 1e-3` is ≈ 6× faster than the
//! default 0.5 mm and within 0.8 % of the reference (0.5 mm: +6.3 %; 2 mm: +29 %); a 2× faster
//! `--rate` halves the time and moves the peak by < 2 points; `--coupling pair` / `row` raise
//! the peak by 3 / 7 points at 2 mm.
//!
//! Run: `cargo run --release --example brazilian_disc`
mod common;
use iksph::failure::FailureMode;
use iksph::loading::principal_axis_from_vertical;
use iksph::paper::Brazilian;

fn main() {
    let (scene, outcome) = common::run("brazilian_disc");
    let rec = &outcome.record;
    let test = Brazilian::new(scene.specimen.dx_m);
    let peak = rec.peak_sample();
    let failed: Vec<_> = rec.snapshots.last().map_or(Vec::new(), |s| {
        s.positions
            .iter()
            .zip(&s.modes)
            .filter(|(_, m)| **m != FailureMode::Intact)
            .map(|(p, _)| *p)
            .collect()
    });
    let angle = principal_axis_from_vertical(&failed).map(f64::to_degrees);
    let ff = rec.first_failure;
    let dist = ff.map(|f| f.position[0].hypot(f.position[1]) / test.diameter);
    println!(
        "peak {:.1} kN/m (expected σ_t πD/(2·Hondros) = {:.1}, {:+.1} %); first failure {:?} at {:.3} D from the centre; failed particles {:.1}° from the loaded diameter",
        peak.stress / 1e3,
        test.expected_peak_load() / 1e3,
        100.0 * (peak.stress / test.expected_peak_load() - 1.0),
        ff.map(|f| f.mode),
        dist.unwrap_or(f64::NAN),
        angle.unwrap_or(f64::NAN)
    );
}
