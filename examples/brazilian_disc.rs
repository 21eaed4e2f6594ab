//! Strength reference: the Brazilian disc (indirect tension; PHYSICS.md C5).
//!
//! A 50 mm disc of the paper's rock (default Δx = 0.5 mm, ≈ 7 800 particles) with two flats cut
//! for a 20° loading arc is pressed between frictionless platens closing at 12 mm/s. Expect the
//! first failure in tension near the centre, a crack along the loaded diameter, and a peak load
//! P' = σ_t π D / (2 · 0.960) = 163.6 kN/m (Hondros factor for 2α = 20°).
//!
//! Flags: `--dx`, `--rate <m/s>`, `--coupling degrade|pair|row`, `--out <dir>`.
//!
//! What the flags cost and buy (docs/accuracy-cost.md): `--dx 1e-3` is ≈ 6× faster than the
//! default 0.5 mm and within 0.8 % of the reference (0.5 mm: +6.3 %; 2 mm: +29 %); a 2× faster
//! `--rate` halves the time and moves the peak by < 2 points; `--coupling pair` / `row` raise
//! the peak by 3 / 7 points at 2 mm.
//!
//! Run: `cargo run --release --example brazilian_disc`
mod common;
use iksph::mask::KernelMask;
use iksph::specimens::{Brazilian, CurveLabels, RunOptions, principal_axis_from_vertical};

fn main() {
    let flags = common::flags("brazilian_disc", 0.5e-3);
    let mut test = Brazilian::new(flags.dx);
    if let Some(r) = flags.rate {
        test.platen_speed = r;
    }
    let coupling = flags.coupling.clone();
    common::dispatch(
        &coupling,
        Job {
            flags: &flags,
            test: &test,
        },
    );
}

struct Job<'a> {
    flags: &'a common::Flags,
    test: &'a Brazilian,
}

impl common::WithCoupling for Job<'_> {
    fn run<M: KernelMask>(self, mask: M) -> Result<(), iksph::Error> {
        run(self.flags, self.test, mask)
    }
}

fn run<M: KernelMask>(
    flags: &common::Flags,
    test: &Brazilian,
    mask: M,
) -> Result<(), iksph::Error> {
    let mut sim = test.build_with_mask(mask)?;
    println!(
        "Brazilian disc: {} particles, platen closing speed {} m/s, coupling {}",
        sim.len(),
        test.platen_speed,
        flags.coupling
    );
    let opts = RunOptions {
        max_strain: 3e-3,
        ..RunOptions::default()
    };
    let rec = test.run(
        &mut sim,
        &opts,
        common::progress(flags.quiet, 20, "closure/D %", 100.0, "load kN/m", 1e-3),
    )?;
    let peak = rec.peak_sample();
    let failed: Vec<_> = sim
        .failure_modes()
        .unwrap_or(&[])
        .iter()
        .zip(sim.initial_positions())
        .filter(|(m, _)| m.is_failed())
        .map(|(_, p)| *p)
        .collect();
    let angle = principal_axis_from_vertical(&failed).map(f64::to_degrees);
    let ff = rec.first_failure;
    let dist = ff.map(|f| f.position[0].hypot(f.position[1]) / test.diameter);
    println!(
        "peak {:.1} kN/m (expected {:.1}, {:+.1} %); first failure {:?} at {:.3} D from the centre; crack {:.1}° from the loaded diameter",
        peak.stress / 1e3,
        test.expected_peak_load() / 1e3,
        100.0 * (peak.stress / test.expected_peak_load() - 1.0),
        ff.map(|f| f.mode),
        dist.unwrap_or(f64::NAN),
        angle.unwrap_or(f64::NAN)
    );
    let mut extra = serde_json::Map::new();
    extra.insert(
        "expected_peak_load_n_per_m".into(),
        test.expected_peak_load().into(),
    );
    extra.insert(
        "first_failure_distance_over_d".into(),
        dist.unwrap_or(f64::NAN).into(),
    );
    extra.insert(
        "crack_angle_from_loaded_diameter_deg".into(),
        angle.unwrap_or(f64::NAN).into(),
    );
    extra.insert("coupling".into(), flags.coupling.clone().into());
    let labels = CurveLabels {
        x: "platen closure / D (%)",
        y: "load per thickness (kN/m)",
        x_scale: 100.0,
        y_scale: 1e-3,
    };
    common::report(flags, "Brazilian disc", &rec, test.dx, labels, extra);
    Ok(())
}
