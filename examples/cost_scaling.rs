//! The paper's cost study (IKSPH 2021, Sec. 5.5, Fig. 12) on this machine: the 50 × 100 mm
//! single-flaw specimen at 50×100, 70×140, 100×200, 120×240 and 140×280 lattices, 1000 steps
//! each with the full fracture physics on (Mohr–Coulomb, stress degradation, crack contact,
//! viscosity, mirror-wall platens). The paper reports more than 5 h for 1000 steps at ≈ 40 000
//! particles on an i5-6500.
//!
//! Prints a table (particles, seconds, particle-steps/s, µs per particle-step, times faster than
//! the paper at 39 200), the 1- vs 2-thread speed-up at the largest size and the peak memory,
//! ends with `particle-steps/s at 39200: <number>`, and writes `docs/performance.md` (with
//! `--write-docs`) and the log-log plot `docs/img/cost_scaling.png`.
//!
//! Run: `cargo run --release --example cost_scaling [-- --steps 1000] [--write-docs]`
use iksph::PassTimes;
use iksph::paper::Compression;
use iksph::report::{Axis, Series, plot};
use std::time::Instant;

const PAPER_SECONDS_39200: f64 = 5.0 * 3600.0;

/// The part of docs/performance.md that does not come from this run.
const STATIC_DOCS: &str = "
The neighbour list costs little: with the Verlet skin (0.1 h) it is rebuilt rarely in these
quasi-static runs (before the skin, its count and fill passes were ≈ 25 % of a step).

## Linear cost, measured without the noise

Wall time on this 2-core VM varies by ±15 % between runs, so the scaling is also measured in
instructions (valgrind `callgrind`, 1 thread, the same specimen; instructions of a 30-step run
minus a 10-step run, so set-up cancels; 2026-12-13):

| particles | instructions per particle-step |
|---|---|
| 4 966 | 6 859 |
| 39 106 | 6 791 |

The work per particle-step differs by 1.0 % between the smallest and the largest size: the step
is O(N). What remains of the per-size spread in wall time is parallel overhead at small sizes.
Until 2026-12-13 the element-wise passes (drift, failure, health check) ran serially below
4 096 particles per job, so at 4 966 particles ≈ 18 % of the step ran on one thread and the
2-thread speed-up there was 1.33× (cost spread 47 % in `cargo bench -p iksph-benches --bench scaling`); with a
1 024-particle floor and drift fused into one pass, the 4 966-particle specimen runs at
3.0–3.4 × 10⁶ particle-steps/s instead of 2.7 × 10⁶.

## Particle order

`Specimen::sort_spatially` puts particles in Morton (Z-order) of their lattice cells, and the
specimen builders do so. `cargo bench -p iksph-benches --bench scaling -- order` at 39 106 particles (2 threads):
lattice (row) order 3.50, Morton order 3.49, randomly shuffled 1.97 × 10⁶ particle-steps/s.
A lattice fill is already local enough (a row of 140–280 particles and its neighbours fit in
L2), but a specimen assembled in arbitrary order (merged bodies, imported positions) steps 1.8×
slower until it is sorted. The solver does not re-sort during a run: particles of a solid move a
few Δx at most, so the initial order stays local.

## Guarantees with tests

- No heap allocation in the step loop after the first steps, with or without neighbour rebuilds
  (`tests/allocations.rs`: 0 allocations in 200 steps of the 4 966-particle specimen, and 0 in
  100 steps rebuilding the list every step).
- Bitwise identical results on 1 and 2 threads: `tests/it/fracture.rs` compares every byte of the
  state (`Simulation::state_digest` and each field) after 200 steps of a fracturing impact;
  `tests/it/determinism.rs` does the same for an elastic block with every effect on.

## Benches

- `cargo bench -p iksph-benches --bench scaling` (≈ 3 min): `kernel/cubic_spline_grad`, `neighbour_build/<N>`,
  `step/<N>` at the five sizes, `pass/<pass>/<N>` (one pass inside real steps, at the smallest
  and largest size) and `order/<input|morton|shuffled>`; throughput is in particles, so
  `step/*` reads as particle-steps per second. One run (2 threads, 2026-12-13, before the
  element-wise floor was lowered): kernel 224 × 10⁶ gradients/s; neighbour build 3.8–4.4 × 10⁶
  particles/s at every size; step 2.36 / 3.09 / 3.31 / 3.14 / 3.47 × 10⁶ particle-steps/s at
  4 966 / 9 750 / 19 932 / 28 718 / 39 106 particles (1 thread: 1.77 / 1.81 / 1.91 / 1.84 /
  1.88, a 7.7 % spread).
- `cargo bench -p iksph-benches --bench effects`: one step of a 100 × 100 block with each effect.
- `cargo run --release --example cost_scaling -- --write-docs` regenerates this page.
";

fn run(nx: usize, steps: u64, threads: usize) -> (usize, f64, PassTimes) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        let test = Compression::single_flaw(0.05 / nx as f64);
        let (mut sim, _) = test.build().expect("valid specimen");
        sim.run_steps(5).expect("warm-up");
        sim.set_profiling(true);
        let t = Instant::now();
        sim.run_steps(steps).expect("run");
        let secs = t.elapsed().as_secs_f64();
        (sim.len(), secs, sim.pass_times().unwrap_or_default())
    })
}

/// The passes' names and their seconds in `times`.
fn pass_shares(times: &PassTimes) -> [(&'static str, f64); 9] {
    [
        (
            "momentum pass (stress divergence, effects, ghosts)",
            times.momentum,
        ),
        (
            "gradient pass (velocity gradient, continuity)",
            times.gradient,
        ),
        ("dummy walls (locate, interpolate)", times.dummies),
        ("particle pass (EOS, σ/ρ²)", times.particles),
        ("drift (ρ, objective stress update, x)", times.drift),
        ("kick and energy", times.kick_and_energy),
        ("failure pass", times.failure),
        ("health check", times.health),
        ("neighbour list (reuse check, rebuilds)", times.neighbours),
    ]
}

fn peak_rss_kib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The paper's cost study: steps per second against the particle count.
#[derive(clap::Parser)]
struct Flags {
    /// Steps per size.
    #[arg(long, default_value_t = 1000)]
    steps: u64,
    /// Rewrite docs/performance.md and its picture.
    #[arg(long)]
    write_docs: bool,
    /// Run one size only: the lattice closest to this many particles (≈ 2 nx² for an nx × 2nx
    /// lattice), and print its rate (for instruction counts under callgrind).
    #[arg(long)]
    particles: Option<usize>,
}

fn main() {
    let Flags {
        steps,
        write_docs,
        particles,
    } = <Flags as clap::Parser>::parse();
    let threads = rayon::current_num_threads();
    if let Some(n) = particles {
        let nx = ((n as f64 / 2.0).sqrt().round() as usize).max(4);
        let (n, secs, times) = run(nx, steps, threads);
        let rate = n as f64 * steps as f64 / secs;
        let total = times.total();
        for (name, t) in pass_shares(&times) {
            println!("{:5.1} % {name}", 100.0 * t / total);
        }
        println!(
            "{nx}×{} lattice, {n} particles, {steps} steps, {threads} threads: {secs:.3} s",
            2 * nx
        );
        println!("particle-steps/s at {n}: {rate:.4e}");
        return;
    }
    let mut rows = Vec::new();
    println!("{steps} steps per size, {threads} threads");
    println!(
        "| lattice | particles | seconds | particle-steps/s | µs per particle-step | × faster than the paper |"
    );
    println!("|---|---|---|---|---|---|");
    for nx in [50usize, 70, 100, 120, 140] {
        let (n, secs, times) = run(nx, steps, threads);
        let rate = n as f64 * steps as f64 / secs;
        let faster = if nx == 140 {
            format!(
                "{:.0}",
                PAPER_SECONDS_39200 * (steps as f64 / 1000.0) / secs
            )
        } else {
            "–".into()
        };
        let line = format!(
            "| {nx}×{} | {n} | {secs:.2} | {rate:.3e} | {:.3} | {faster} |",
            2 * nx,
            1e6 / rate
        );
        println!("{line}");
        rows.push((nx, n, secs, rate, line, times));
    }
    let (_, n_big, t2, r2, _, times) = rows[4].clone();
    let (_, t1, _) = run(140, steps, 1);
    let speedup = t1 / t2;
    let rss = peak_rss_kib().map(|k| k * 1024.0 / n_big as f64);
    let per = rows.iter().map(|r| 1e6 / r.3).collect::<Vec<_>>();
    let spread = per.iter().cloned().fold(f64::MIN, f64::max)
        / per.iter().cloned().fold(f64::MAX, f64::min)
        - 1.0;
    println!("2 threads vs 1 thread at {n_big} particles: {speedup:.2}×");
    println!(
        "cost per particle-step: spread {:.0} % between the sizes",
        100.0 * spread
    );
    if let Some(b) = rss {
        println!("peak resident memory: {b:.0} bytes per particle (whole process, largest size)");
    }
    let total = times.total();
    let mut table = String::from("| pass | share of the step |\n|---|---|\n");
    for (name, t) in pass_shares(&times) {
        table.push_str(&format!("| {name} | {:.1} % |\n", 100.0 * t / total));
    }
    println!("where the time goes at {n_big} particles:\n{table}");
    println!("particle-steps/s at 39200: {r2:.4e}");

    // Log-log plot of time against particle count, with the paper's reported point.
    let ours = Series {
        label: "iksph (this machine)".into(),
        points: rows
            .iter()
            .map(|r| (r.1 as f64, r.2 * 1000.0 / steps as f64))
            .collect(),
        colour: [20, 60, 200],
        markers: true,
    };
    let linear = Series {
        label: "linear in N".into(),
        points: vec![
            (
                4000.0,
                rows[0].2 * 1000.0 / steps as f64 * 4000.0 / rows[0].1 as f64,
            ),
            (
                45000.0,
                rows[0].2 * 1000.0 / steps as f64 * 45000.0 / rows[0].1 as f64,
            ),
        ],
        colour: [150, 150, 150],
        markers: false,
    };
    let paper = Series {
        label: "paper, > 5 h".into(),
        points: vec![(39200.0, PAPER_SECONDS_39200)],
        colour: [215, 30, 30],
        markers: true,
    };
    let img = plot(
        &[ours, linear, paper],
        "1000 steps of the single-flaw specimen",
        "particles",
        "seconds",
        (Axis::Log, Axis::Log),
        (800, 560),
    );
    if write_docs {
        std::fs::create_dir_all("docs/img").expect("docs/img");
        img.save(std::path::Path::new("docs/img/cost_scaling.png"))
            .expect("write the plot");
        let mut md = String::new();
        md.push_str("# Performance\n\n");
        md.push_str(&format!(
            "Measured by `cargo run --release --example cost_scaling -- --write-docs` on this 2-core machine ({threads} threads, {steps} steps per size; 2026-12-13). The specimen is the paper's 50 × 100 mm single-flaw plate with the full fracture physics on (Mohr–Coulomb, stress degradation, crack contact, viscosity, mirror-wall platens); the paper (Sec. 5.5) reports more than 5 h for 1000 steps at ≈ 40 000 particles on an i5-6500.\n\n"
        ));
        md.push_str("| lattice | particles | seconds | particle-steps/s | µs per particle-step | × faster than the paper |\n|---|---|---|---|---|---|\n");
        for r in &rows {
            md.push_str(&r.4);
            md.push('\n');
        }
        md.push_str(&format!(
            "\n- 2 threads against 1 thread at {n_big} particles: {speedup:.2}×.\n"
        ));
        md.push_str(&format!(
            "- Cost per particle-step varies by {:.0} % across the sizes (no growth with N beyond the noise: linear scaling).\n",
            100.0 * spread
        ));
        if let Some(b) = rss {
            md.push_str(&format!("- Peak resident memory of the whole process at the largest size: {b:.0} bytes per particle.\n"));
        }
        md.push_str(&format!("\n![time against particles](img/cost_scaling.png)\n\n## Where the time goes\n\nPer-pass wall time at {n_big} particles (`Simulation::set_profiling`):\n\n{table}"));
        md.push_str(STATIC_DOCS);
        std::fs::write("docs/performance.md", md).expect("write docs/performance.md");
        println!("wrote docs/performance.md and docs/img/cost_scaling.png");
    }
}
