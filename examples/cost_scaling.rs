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

## Work per particle-step, measured without the noise

Wall time on this 2-core VM varies by ±15 % between runs, so the work is also measured in
instructions (valgrind `callgrind`, 1 thread, `cost_scaling -- --particles <n> --steps <k>`;
instructions of a 30-step run minus a 10-step run, so set-up cancels; 2026-12-18, both
binaries built and counted in the same session):

| particles | 83ddc6d (before issue 18) | now | change |
|---|---|---|---|
| 4 966 | 5 412 | 4 583 | −15.3 % |
| 39 106 | 5 277 | 4 451 | −15.7 % |

The work per particle-step differs by 3 % between the smallest and the largest size: the step
is O(N). What remains of the per-size spread in wall time (the small sizes are the slower) is
parallel overhead at small sizes. (On 2026-12-13 these were 6 859 and 6 791; the passes changed
in between.)

What changed for issue 18, each step measured at 4 966 particles:

| change | instructions per particle-step | results |
|---|---|---|
| before (83ddc6d) | 5 412 | – |
| no kernel pass: ∇W (and W) computed inside each pair pass instead of stored per slot | 5 513 (+1.9 %) | bit for bit the same |
| every per-particle array of a pair loop cut to the particle count (one bounds check per neighbour instead of one per array); the moment matrix summed only with the gradient correction on | 4 669 | bit for bit the same |
| V_j = m_j/ρ_j once per particle (not per pair); a plain comparison for the largest μ_ij | 4 504 | bit for bit the same |
| q = r·(1/h) in the kernels (1/h is hoisted: no division per pair) | 4 583 | last bits differ (the whole test suite passes) |

The last change alters the last bits of every result, so state digests differ from 3d52c61 on.
Specimen (1) at its default 0.625 mm, rerun after it (`cargo run --release --example
single_flaw`), reads the same as docs/specimens.md's crack-band table to the digits shown:
- peak 6.240 MPa;
- 208 / 0 failures at the peak;
- first failure at 0.863 of the peak;
- a 32.1 mm wing, far direction −22.85°.

The square lattice at 1.25 mm peaks at 5.854 MPa (docs/fracture.md, issue 16: 5.85). The
hexagonal packing at 0.625 mm (scene `packing = \"hexagonal\"`) peaks at 6.384 MPa with 124 / 18
failures at the peak, its first tip failure at 0.85 of the peak and far directions −25.5°; the
table has 6.38 MPa, 124 / 18, 0.85 and −25.5°.

Recomputing ∇W costs 1.9 % more instructions than loading it, but the stored gradients were
16 bytes per slot (≈ 320 bytes per particle, read twice a step). Without them peak memory falls
from 30.3 to 18.6 MiB at 39 106 particles (`farm-bench`, whole process), and the second thread
gains more (the LAMMPS plate below: 1.53× before, 1.9–2.2× now). Replacing the division r/h,
whose latency the loop waits on, by a multiplication gives 7 % in wall time (`farm-bench`
A/B, 39 106 particles, 2 threads: 0.930) though it saves no instruction.

**The issue's target of ≤ 2 000 instructions per particle-step is missed** (4 451). From the
disassembly of the two pair loops (callgrind per instruction): the momentum loop executes ≈ 75
instructions for every neighbour and 34 more for the approaching ones (the viscosity), ≈ 95 in
all; the gradient loop ≈ 62. At ≈ 20 neighbours that is ≈ 3 100 of the 4 451; the particle-wise
passes (failure ≈ 290, drift ≈ 220, particle pass, health check, neighbour-list check) the rest.
The loops are already tight scalar code (SSE2, no spills in the gradient loop); 2 000 needs
fewer than 100 instructions per neighbour across both passes, i.e. each unique pair evaluated
once (a half list with a deterministic accumulation) and wider SIMD (AVX2 is not in the
baseline x86-64 target). Neither is built.

## The peers: LAMMPS and PySPH

`cargo run --release --example peers` times iksph on the two cases of `iksph::peers`, on 1 and
2 threads (`cargo bench -p iksph-benches --bench peers` is the criterion version). Measured
2026-12-18 on this machine, two runs each (the range), with the commit before issue 18 (83ddc6d,
the same cases built with its API) beside it:

| case | particles | 83ddc6d, 1 / 2 threads | now, 1 thread | now, 2 threads | peer (issue 18, 2026-12-16) |
|---|---|---|---|---|---|
| LAMMPS plate (`peers::lammps_plate(200)`) | 40 000 | 2.11 / 3.24 × 10⁶ | 2.09–2.51 × 10⁶ | 4.60–4.79 × 10⁶ | LAMMPS `smd/ulsph`: 1.61–1.66 × 10⁶ on 1 process, 2.71–3.01 × 10⁶ on 2 MPI ranks |
| PySPH rings (`peers::pysph_rings(0.5e-3)`) | 17 608 | 0.70 / 0.96 × 10⁶ | 0.93–1.02 × 10⁶ | 1.66–2.09 × 10⁶ | PySPH 1.0b2: 2.43 × 10⁵ on one core, two force evaluations per step |

In particle-steps per second (iksph evaluates the forces once per step). Per core and per force
evaluation iksph is now 1.3–1.5× LAMMPS on one core and 1.6–1.7× on two, and 1.9–2.1× PySPH
(4.86 × 10⁵ force evaluations per particle per second) on one core. **Missed**: the issue's
targets of 3× LAMMPS (5 × 10⁶ on 1 thread) and 5× PySPH (2.5 × 10⁶ on 1 thread). The second
thread's gain (≥ 1.8× asked) is met on the plate (1.9–2.2×) and on the rings in one run of two
(1.77×, 2.05×). The peers' numbers come from issue 18 (another session of this kind of machine);
rerun them beside iksph before quoting a ratio.

The rings gained most (−41 % instructions, callgrind at Δx 1 mm: 15 090 → 8 920 per
particle-step) because the energy pass now reuses the momentum pass's pair accelerations
instead of evaluating every pair a second time (bitwise the same). The plate: 4 684 → 3 993
(callgrind, 60 × 60).

The peers' command lines:

- LAMMPS (22 Jul 2025, built with the MACHDYN package): `lmp -in lammps-ulsph-plate.in` on one
  process and `mpirun -np 2 lmp -in lammps-ulsph-plate.in` on two (the input is
  `../shared/peers/lammps-ulsph-plate.in`: 200 × 200 particles, Δx 0.5 mm, h = 1.2 Δx, skin
  0.1 h, Q1 = 0.3, linear EOS and strength, 20 warm-up and 500 timed steps; its particle-steps
  per second are 40 000 × 500 over the loop time of the second `run`).
- PySPH (1.0b2): `pysph run solid_mech.rings` with Δx 0.5 mm (17 608 particles), cubic spline,
  h = 1.5 Δx, α = β = 1, XSPH 0.5, artificial stress 0.3 / n = 4, energy equation.

iksph's side differs from LAMMPS's in one setting: the time step is Courant 0.3 by iksph's
measure (LAMMPS's fixed 0.3 h/c0 uses the bulk sound speed and would be Courant 0.61 here, above
iksph's limit); a step costs the same whatever its length.

## Particle order

`Specimen::sort_spatially` puts particles in Morton (Z-order) of their lattice cells, and the
specimen builders do so. `cargo bench -p iksph-benches --bench scaling -- order` at 39 106 particles (2 threads, 2026-12-13):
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
- The peers' cases are what their docs say (`tests/it/peers.rs`): the plate's momentum is
  conserved to round-off and it compresses; the rings' energy to 10⁻¹⁰.

## Benches

- `cargo bench -p iksph-benches --bench scaling` (≈ 3 min): `kernel/cubic_spline_grad`, `neighbour_build/<N>`,
  `step/<N>` at the five sizes, `pass/<pass>/<N>` (one pass inside real steps, at the smallest
  and largest size) and `order/<input|morton|shuffled>`; throughput is in particles, so
  `step/*` reads as particle-steps per second.
- `cargo bench -p iksph-benches --bench peers` (≈ 1 min): one step of the LAMMPS plate and of
  the PySPH rings on 1 and 2 threads.
- `cargo bench -p iksph-benches --bench effects`: one step of a 100 × 100 block with each effect.
- `cargo run --release --example cost_scaling -- --write-docs` regenerates this page;
  `cost_scaling -- --particles <n> --steps <k>` runs one size (the lattice nearest n particles)
  and prints its rate and pass shares, for callgrind.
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
            "Measured by `cargo run --release --example cost_scaling -- --write-docs` on this 2-core machine ({threads} threads, {steps} steps per size; 2026-12-18). The specimen is the paper's 50 × 100 mm single-flaw plate with the full fracture physics on (Mohr–Coulomb, stress degradation, crack contact, viscosity, mirror-wall platens); the paper (Sec. 5.5) reports more than 5 h for 1000 steps at ≈ 40 000 particles on an i5-6500.\n\n"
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
