//! Paper example 4: progressive failure of a jointed rock slope under gravity overloading (IKSPH,
//! IJMST 2021, Fig. 10–11). The geometry of the paper's reference was not identified; this is the
//! reconstruction of PHYSICS.md E: a 30 m high, 60° slope on a 10 m base, 20 m benches (57.3 m
//! wide); joint set J1 dipping 35° out of the face (trace 6 m, bridges 3 m, spacing 5 m, rows
//! staggered), opened by PDSM. Rock: ρ 2600, E 17 GPa, ν 0.14, c 6 MPa, φ 40°, σ_t 0.3 MPa.
//! Default Δx = 0.35 m (≈ 11 k particles). Base and sides on rollers; gravity ramps from zero,
//! F_o = λ t with λ = 1 /s (the quasi-static criterion of `Slope`: one unit of overload per
//! ≈ 46 wave transits across the slope; ≈ 77 k steps, about 8 minutes).
//!
//! Reports the overload factor F_o at the first failure and at mobilisation (largest displacement
//! above Δx: the sliding surface has formed), the paper's observations (`Slope::observations`:
//! failures first on the joints, the toe before the crest, a failed path from the toe to the top
//! surface at mobilisation and the share of particles failed by then), and writes failure maps
//! and the max-principal-stress map (like Fig. 11b).
//!
//! Flags: `--dx <m>`, `--rate <1/s>` (overload rate λ), `--coupling degrade|pair|row`, `--packing
//! square|hexagonal|jittered|relaxed` (with `--jitter-fraction <f>`, `--jitter-seed <n>`), `--shielding`, `--nonlocal`,
//! `--residual-friction <μ_r>`,
//! `--out <dir>`, `--quiet`; the example runs the slope's scene through the same path as `iksph
//! run` and writes the same files.
//!
//! Run: `cargo run --release --example jointed_slope`
mod common;

fn main() {
    let (scene, outcome) = common::run("jointed_slope");
    let Some(failures) = &outcome.failures else {
        return;
    };
    let o = iksph::paper::Slope::new(scene.specimen.dx_m)
        .observations(&failures.map(), &outcome.record);
    let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    println!(
        "overload factor at first failure: {}; at mobilisation (displacement > Δx): {}",
        f(o.first_failure_overload),
        f(o.mobilisation_overload)
    );
    println!(
        "first failure {} h from a joint; {} of the first ten within 3 h of one",
        f(o.first_failure_from_joint_h),
        o.first_ten_near_joints
    );
    println!(
        "first failure within {} m of the toe at F_o {}, of the crest edge at F_o {}",
        iksph::paper::SLOPE_ZONE_M,
        f(o.toe_overload),
        f(o.crest_overload)
    );
    println!(
        "at mobilisation: {} of the particles failed; failed path from the toe to the top surface: {:?}",
        o.failed_at_mobilisation
            .map_or("–".to_string(), |v| format!("{:.1} %", 100.0 * v)),
        o.toe_to_top_path
    );
}
