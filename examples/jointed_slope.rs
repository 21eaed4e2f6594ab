//! Paper example 4: progressive failure of a jointed rock slope under gravity overloading (IKSPH,
//! IJMST 2021, Fig. 10–11). The geometry of the paper's reference was not identified; this is the
//! reconstruction of PHYSICS.md E: a 30 m high, 60° slope on a 10 m base, 20 m benches (57.3 m
//! wide); joint set J1 dipping 35° out of the face (trace 6 m, bridges 3 m, spacing 5 m, rows
//! staggered), opened by PDSM. Rock: ρ 2600, E 17 GPa, ν 0.14, c 6 MPa, φ 40°, σ_t 0.3 MPa.
//! Default Δx = 0.35 m (≈ 11 k particles). Base and sides on rollers; gravity ramps from zero,
//! F_o = λ t with λ = 10 /s (one unit of overload every ≈ 4.6 wave transits across the slope).
//!
//! Reports the overload factor F_o at the first failure and at mobilisation (largest displacement
//! above Δx: the sliding surface has formed), and writes failure maps and the max-principal-stress
//! map (like Fig. 11b).
//!
//! Flags: `--dx <m>`, `--rate <1/s>` (overload rate λ), `--out <dir>`.
//!
//! Run: `cargo run --release --example jointed_slope`
mod common;
use iksph::specimens::{CurveLabels, RunOptions, Slope};

fn main() -> Result<(), iksph::Error> {
    let flags = common::flags("jointed_slope", 0.35);
    let mut slope = Slope::new(flags.dx);
    if let Some(r) = flags.rate {
        slope.overload_rate = r;
    }
    let (mut sim, pdsm) = slope.build()?;
    println!(
        "jointed slope: {} particles ({} removed by PDSM for {} joints), overload rate {} /s",
        sim.len(),
        pdsm.marked,
        slope.joints.len(),
        slope.overload_rate
    );
    // Stop at mobilisation (largest displacement 3 Δx) or F_o = 40.
    let dx = flags.dx;
    let opts = RunOptions {
        sample_every: 100,
        max_strain: 40.0,
        stop_below: 0.0,
        max_stress: 3.0 * dx,
        snapshots: true,
        ..RunOptions::default()
    };
    let rec = slope.run(
        &mut sim,
        &opts,
        common::progress(flags.quiet, 10, "F_o", 1.0, "max displacement m", 1.0),
    )?;
    let f_first = rec.first_failure.map(|f| f.sample.strain);
    let f_mob = rec.samples.iter().find(|s| s.stress > dx).map(|s| s.strain);
    println!(
        "overload factor at first failure: {f_first:?}; at mobilisation (displacement > dx): {f_mob:?}"
    );
    let mut extra = serde_json::Map::new();
    extra.insert("overload_factor_first_failure".into(), f_first.into());
    extra.insert("overload_factor_mobilisation".into(), f_mob.into());
    extra.insert("joints".into(), slope.joints.len().into());
    extra.insert("removed_by_pdsm".into(), pdsm.marked.into());
    let labels = CurveLabels {
        x: "overload factor F_o",
        y: "largest displacement (m)",
        x_scale: 1.0,
        y_scale: 1.0,
    };
    common::report(&flags, "jointed slope", &rec, dx, labels, extra);
    Ok(())
}
