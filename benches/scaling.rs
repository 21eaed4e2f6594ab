//! Cost against problem size (issue 5, the paper's Sec. 5.5 sizes), with the full fracture
//! physics of the single-flaw specimen (Mohr–Coulomb, stress degradation, crack contact,
//! viscosity, mirror-wall platens). Every group reports throughput in particles (criterion's
//! `elem/s`), so `step/*` reads directly as particle-steps per second.
//!
//! - `kernel/cubic_spline_grad`: ∇W for one slot, over the slots of a 100 × 200 lattice.
//! - `neighbour_build/<N>`: a full cell-list build at each size.
//! - `step/<N>`: one full step at 5 000 / 9 800 / 20 000 / 28 800 / 39 200 particles.
//! - `pass/<name>/<N>`: the wall time of one pass inside real steps (`Simulation::set_profiling`
//!   laps, summed with `iter_custom`), at the smallest and the largest size.
//! - `order/<input|morton|shuffled>`: one step at 39 200 particles with the particles in lattice
//!   (row) order, in Morton order (`Specimen::sort_spatially`) and randomly shuffled.
//!
//! Run: `cargo bench -p iksph-benches --bench scaling` (about 3 minutes); compare numbers as ratios within one run.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use iksph::coupling::DefaultCoupling;
use iksph::kernel::{CubicSpline, Kernel};
use iksph::neighbour::{CellList, NeighbourList, NeighbourSearch};
use iksph::paper::{Compression, RockSim};
use iksph::{PassTimes, Specimen, Vector};
use std::hint::black_box;
use std::time::Duration;

/// Lattice columns of the paper's five sizes (rows = 2 × columns).
const COLUMNS: [usize; 5] = [50, 70, 100, 120, 140];

fn test(nx: usize) -> Compression {
    Compression::single_flaw(0.05 / nx as f64)
}

fn sim_from(nx: usize, specimen: Specimen) -> RockSim {
    let mut sim = test(nx)
        .build_from(specimen, DefaultCoupling::default())
        .expect("valid specimen");
    // Past the platen start-up, so every pass does its steady-state work.
    sim.run_steps(20).expect("warm-up");
    sim
}

fn sim(nx: usize) -> RockSim {
    sim_from(nx, test(nx).specimen().expect("valid specimen").0)
}

fn kernel(c: &mut Criterion) {
    let specimen = test(100).specimen().unwrap().0;
    let h = 1.2 * specimen.dx();
    let mut list = NeighbourList::default();
    CellList::default().build(specimen.positions(), 2.0 * h, &mut list);
    let x = specimen.positions();
    let pairs: Vec<Vector> = (0..x.len())
        .flat_map(|i| list.row(i).iter().map(move |&j| x[i] - x[j as usize]))
        .collect();
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(pairs.len() as u64));
    g.bench_function("cubic_spline_grad", |b| {
        b.iter(|| {
            let mut s = Vector::ZERO;
            for &r in &pairs {
                s += CubicSpline.grad(black_box(r), r.length(), h);
            }
            s
        })
    });
    g.finish();
}

fn neighbour_build(c: &mut Criterion) {
    let mut g = c.benchmark_group("neighbour_build");
    for nx in COLUMNS {
        let specimen = test(nx).specimen().unwrap().0;
        // 2h + the default Verlet skin 0.1 h, with h = 1.2 Δx.
        let radius = 2.1 * 1.2 * specimen.dx();
        let mut search = CellList::default();
        let mut list = NeighbourList::default();
        g.throughput(Throughput::Elements(specimen.len() as u64));
        g.bench_with_input(BenchmarkId::from_parameter(specimen.len()), &(), |b, _| {
            b.iter(|| {
                search.build(specimen.positions(), radius, &mut list);
                list.pairs()
            })
        });
    }
    g.finish();
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for nx in COLUMNS {
        let mut s = sim(nx);
        g.throughput(Throughput::Elements(s.len() as u64));
        g.bench_with_input(BenchmarkId::from_parameter(s.len()), &(), |b, _| {
            b.iter(|| {
                s.step().unwrap();
                s.time()
            })
        });
    }
    g.finish();
}

type Field = fn(&PassTimes) -> f64;

fn pass(c: &mut Criterion) {
    let passes: [(&str, Field); 9] = [
        ("neighbours", |t| t.neighbours),
        ("dummies", |t| t.dummies),
        ("particles", |t| t.particles),
        ("momentum", |t| t.momentum),
        ("kick_and_energy", |t| t.kick_and_energy),
        ("gradient", |t| t.gradient),
        ("drift", |t| t.drift),
        ("failure", |t| t.failure),
        ("health", |t| t.health),
    ];
    let mut g = c.benchmark_group("pass");
    for nx in [COLUMNS[0], COLUMNS[4]] {
        let mut s = sim(nx);
        g.throughput(Throughput::Elements(s.len() as u64));
        for (name, field) in passes {
            g.bench_with_input(BenchmarkId::new(name, s.len()), &(), |b, _| {
                b.iter_custom(|iters| {
                    s.set_profiling(false);
                    s.set_profiling(true);
                    s.run_steps(iters).unwrap();
                    Duration::from_secs_f64(field(&s.pass_times().unwrap()))
                })
            });
        }
        s.set_profiling(false);
    }
    g.finish();
}

fn order(c: &mut Criterion) {
    let nx = COLUMNS[4];
    let input = test(nx).specimen().unwrap().0;
    let mut morton = input.clone();
    morton.sort_spatially();
    let mut shuffled = input.clone();
    // Fisher–Yates with a fixed 64-bit LCG: the same shuffle on every run.
    let mut perm: Vec<usize> = (0..input.len()).collect();
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    for k in (1..perm.len()).rev() {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        perm.swap(k, (state >> 33) as usize % (k + 1));
    }
    shuffled.permute(&perm).unwrap();
    let mut g = c.benchmark_group("order");
    g.throughput(Throughput::Elements(input.len() as u64));
    for (name, specimen) in [("input", input), ("morton", morton), ("shuffled", shuffled)] {
        let mut s = sim_from(nx, specimen);
        g.bench_function(name, |b| {
            b.iter(|| {
                s.step().unwrap();
                s.time()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = kernel, neighbour_build, step, pass, order
}
criterion_main!(benches);
