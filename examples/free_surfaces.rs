//! Free surfaces (issue 15): how stiff SPH reads where the kernel support is cut off — the hoop
//! stress at a hole's wall against Kirsch, the oscillating plate's period, and the modulus of a
//! specimen whose faces are not lattice rows — for each free-surface treatment.
//!
//! Treatments: `plain` (no correction), `correction` (Bonet–Lok on the velocity gradient and
//! continuity, the library's option so far), `corrected-momentum` (also the symmetrised
//! corrected gradient in the momentum equation, `Builder::corrected_momentum`).
//!
//! The last four lines are the comparison, for `--treatment` (default
//! `corrected-momentum`): Kirsch at 20 particles across the radius (ring packing, K0 = 0),
//! the plate at H/Δx = 10, a lattice rotated by 30° (its particles given their Voronoi cells in
//! the block, between platens of `--wall`, default `dummy`, with the hourglass control
//! `--hourglass`, default α = 5). `--study` first prints every
//! treatment, packing, far field, resolution and wall model, and where specimen (1) on a rotated
//! lattice first fails (contact or flaw; Δx 1 mm) (≈ 15 min on 2 cores); `--quick` halves the
//! resolutions.
//!
//! Run: `cargo run --release --example free_surfaces [-- --study] [--quick]`
use clap::Parser;
use iksph::accuracy::{
    Hole, HolePacking, Knobs, first_failures, plane_strain_modulus, plane_strain_modulus_rotated,
    plate_period,
};
use iksph::boundary::WallModel;

#[derive(Parser)]
#[command(about = "Free-surface accuracy: Kirsch hole, plate period, rotated lattice")]
struct Flags {
    /// plain | correction | corrected-momentum
    #[arg(long, default_value = "corrected-momentum")]
    treatment: String,
    /// Platens of the rotated block: mirror | dummy.
    #[arg(long, default_value = "dummy")]
    wall: String,
    /// Hourglass coefficient α of the block runs (`Builder::hourglass_control`; 0: off).
    #[arg(long, default_value_t = 5.0)]
    hourglass: f64,
    /// Print the whole study first.
    #[arg(long)]
    study: bool,
    /// Half the resolutions (a/Δx 10, H/Δx 5, Δx 2.5 mm for the block).
    #[arg(long)]
    quick: bool,
}

fn treat(k: Knobs, name: &str) -> Knobs {
    match name {
        "plain" => Knobs {
            correction: false,
            corrected_momentum: false,
            ..k
        },
        "correction" => Knobs {
            correction: true,
            corrected_momentum: false,
            ..k
        },
        "corrected-momentum" => Knobs {
            correction: true,
            corrected_momentum: true,
            ..k
        },
        other => {
            eprintln!(
                "error: --treatment {other}: expected plain, correction or corrected-momentum"
            );
            std::process::exit(2);
        }
    }
}

fn wall_model(name: &str) -> WallModel {
    match name {
        "mirror" => WallModel::Mirror,
        "dummy" => WallModel::Dummy,
        other => {
            eprintln!("error: --wall {other}: expected mirror or dummy");
            std::process::exit(2);
        }
    }
}

fn pct(e: f64) -> String {
    format!("{:+.2}", 100.0 * e)
}

fn hole(
    a_dx: f64,
    k0: f64,
    packing: HolePacking,
    t: &str,
) -> iksph::Result<iksph::accuracy::HoleOutcome> {
    let mut h = Hole::new(a_dx, k0, packing);
    h.knobs = treat(h.knobs, t);
    h.run()
}

fn main() -> iksph::Result<()> {
    let f = Flags::parse();
    let q = if f.quick { 2.0 } else { 1.0 };
    let treatments = ["plain", "correction", "corrected-momentum"];
    let wall = wall_model(&f.wall);
    if f.study {
        println!(
            "| treatment | packing | K0 | a/Δx | particles | wall | crown | profile to 3a | operator wall | E_kin/E_strain | s |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|");
        for t in treatments {
            for packing in [HolePacking::Rings, HolePacking::Lattice] {
                for k0 in [0.0, 0.5] {
                    for a_dx in [10.0 / q, 20.0 / q] {
                        let o = hole(a_dx, k0, packing, t)?;
                        println!(
                            "| {t} | {packing:?} | {k0} | {a_dx} | {} | {} % | {} % | {} % | {} % | {:.1e} | {:.0} |",
                            o.particles,
                            pct(o.wall_error),
                            pct(o.crown_error),
                            pct(o.profile_error),
                            pct(o.operator_wall_error),
                            o.kinetic_ratio,
                            o.seconds
                        );
                    }
                }
            }
        }
        println!();
        println!(
            "| treatment | plate H/Δx | period error | walls | block lattice angle | modulus error vs aligned |"
        );
        println!("|---|---|---|---|---|---|");
        for t in treatments {
            for hdx in [10.0 / q, 20.0 / q] {
                let p = plate_period(&treat(Knobs::at(0.02 / hdx), t))?;
                println!(
                    "| {t} | {hdx} | {} % | | | |",
                    pct(p.value / p.reference - 1.0)
                );
            }
            for (model, hourglass) in [
                (WallModel::Mirror, 0.0),
                (WallModel::Dummy, 0.0),
                (WallModel::Dummy, f.hourglass),
            ] {
                let k = Knobs {
                    wall_model: model,
                    hourglass,
                    ..treat(Knobs::at(1.25e-3 * q), t)
                };
                let e0 = plane_strain_modulus(&k)?.value;
                for angle in [15.0, 30.0, 45.0] {
                    let e = plane_strain_modulus_rotated(&k, angle)?.value;
                    println!(
                        "| {t} | | | {model:?}, hourglass {hourglass} | {angle}° | {} % |",
                        pct(e / e0 - 1.0)
                    );
                }
            }
        }
        println!();
        println!(
            "| walls | specimen (1) lattice | first failure | first at a contact | first inside | vs aligned first failure |"
        );
        println!("|---|---|---|---|---|---|");
        let mpa = |o: Option<iksph::accuracy::Onset>| {
            o.map_or("none".to_string(), |(s, p)| {
                format!(
                    "{:.2} MPa at ({:.1}, {:.1}) mm",
                    s / 1e6,
                    p.x * 1e3,
                    p.y * 1e3
                )
            })
        };
        for model in [WallModel::Mirror, WallModel::Dummy] {
            let k = Knobs {
                wall_model: model,
                ..Knobs::at(1e-3 * q)
            };
            let aligned = first_failures(&k, 0.0)?;
            let a0 = aligned.first.map_or(f64::NAN, |o| o.0);
            for angle in [0.0, 15.0, 30.0, 45.0] {
                let o = if angle == 0.0 {
                    aligned
                } else {
                    first_failures(&k, angle)?
                };
                let ratio = o
                    .contact
                    .map_or("–".to_string(), |c| format!("{:.0} %", 100.0 * c.0 / a0));
                println!(
                    "| {model:?} | {angle}° | {} | {} | {} | {ratio} |",
                    mpa(o.first),
                    mpa(o.contact),
                    mpa(o.inner),
                );
            }
        }
        println!();
    }
    let t = f.treatment.as_str();
    let o = hole(20.0 / q, 0.0, HolePacking::Rings, t)?;
    let p = plate_period(&treat(Knobs::at(0.02 / (10.0 / q)), t))?;
    let k = Knobs {
        wall_model: wall,
        hourglass: f.hourglass,
        ..treat(Knobs::at(1.25e-3 * q), t)
    };
    let e0 = plane_strain_modulus(&k)?.value;
    let e30 = plane_strain_modulus_rotated(&k, 30.0)?.value;
    println!("kirsch wall error: {}", pct(o.wall_error));
    println!(
        "kirsch profile max error to 3 radii: {}",
        pct(o.profile_error)
    );
    println!(
        "plate period error at H/dx 10: {}",
        pct(p.value / p.reference - 1.0)
    );
    println!("rotated lattice modulus error: {}", pct(e30 / e0 - 1.0));
    Ok(())
}
