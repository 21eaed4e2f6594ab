//! iksph's side of the speed comparisons with other codes (issue 18; `docs/performance.md`):
//! LAMMPS MACHDYN's elastic plate ([`iksph::peers::lammps_plate`], the input
//! `../shared/peers/lammps-ulsph-plate.in`) and PySPH's colliding rubber rings
//! ([`iksph::peers::pysph_rings`]).
//!
//! Each case runs a few warm-up steps, then `--steps` timed steps on 1 and on 2 threads, and prints
//! particle-steps per second (= force evaluations per particle per second: iksph evaluates the
//! forces once per step). The peers are not run here; their command lines and numbers are in
//! `docs/performance.md`.
//!
//! Run: `cargo run --release --example peers [-- --case plate|rings|both] [--steps 500]
//! [--n 200] [--dx 5e-4] [--threads 1,2]`
use clap::Parser;
use iksph::effects::Effect;
use iksph::prelude::*;
use std::time::Instant;

/// Time iksph on the peers' cases.
#[derive(Parser)]
struct Flags {
    /// Which case: plate, rings or both.
    #[arg(long, default_value = "both")]
    case: String,
    /// Timed steps per run (after 20 warm-up steps, as in the LAMMPS input).
    #[arg(long, default_value_t = 500)]
    steps: u64,
    /// Particles per side of the plate (LAMMPS input: 200).
    #[arg(long, default_value_t = 200)]
    n: usize,
    /// Lattice spacing of the rings [m] (PySPH: 0.5 mm).
    #[arg(long, default_value_t = 0.5e-3)]
    dx: f64,
    /// Thread counts to run, comma-separated.
    #[arg(long, default_value = "1,2", value_delimiter = ',')]
    threads: Vec<usize>,
}

/// Particles and particle-steps per second of `steps` steps after 20 warm-up steps.
fn rate<X: Effect>(
    sim: &mut Simulation<CubicSpline, Linear, NoFailure, CellList, DefaultCoupling, X>,
    steps: u64,
) -> Result<(usize, f64), iksph::Error> {
    sim.run_steps(20)?;
    let t = Instant::now();
    sim.run_steps(steps)?;
    let secs = t.elapsed().as_secs_f64();
    Ok((sim.len(), sim.len() as f64 * steps as f64 / secs))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let flags = Flags::parse();
    let cases: &[&str] = match flags.case.as_str() {
        "plate" => &["plate"],
        "rings" => &["rings"],
        "both" => &["plate", "rings"],
        other => return Err(format!("--case must be plate, rings or both, not {other:?}").into()),
    };
    println!("| case | particles | threads | particle-steps/s | ×1 thread |");
    println!("|---|---|---|---|---|");
    let mut last = String::new();
    for &case in cases {
        let mut one = None;
        for &threads in &flags.threads {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()?;
            let (n, r) = pool.install(|| match case {
                "plate" => rate(&mut iksph::peers::lammps_plate(flags.n)?, flags.steps),
                _ => rate(&mut iksph::peers::pysph_rings(flags.dx)?, flags.steps),
            })?;
            let base = *one.get_or_insert(r);
            println!("| {case} | {n} | {threads} | {r:.3e} | {:.2} |", r / base);
            last = format!("{case} particle-steps/s on {threads} thread(s): {r:.4e}");
        }
    }
    println!("{last}");
    Ok(())
}
