//! iksph on the cases it is compared with other codes on (issue 18; `docs/performance.md`):
//!
//! - `peers/lammps_plate/<threads>`: one step of LAMMPS MACHDYN's 200 × 200 elastic plate
//!   ([`iksph::peers::lammps_plate`]; 40 000 particles).
//! - `peers/pysph_rings/<threads>`: one step of PySPH's colliding rings at Δx = 0.5 mm
//!   ([`iksph::peers::pysph_rings`]; 17 608 particles).
//!
//! On 1 and 2 threads; throughput in particles, so `elem/s` reads as particle-steps per second
//! (one force evaluation per step).
//!
//! Run: `cargo bench -p iksph-benches --bench peers` (about 1 minute).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::time::Duration;

fn peers(c: &mut Criterion) {
    let mut g = c.benchmark_group("peers");
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        let mut plate = iksph::peers::lammps_plate(200).expect("valid plate");
        pool.install(|| plate.run_steps(20)).expect("warm-up");
        g.throughput(Throughput::Elements(plate.len() as u64));
        g.bench_with_input(BenchmarkId::new("lammps_plate", threads), &(), |b, _| {
            b.iter(|| pool.install(|| plate.step()).unwrap())
        });
        let mut rings = iksph::peers::pysph_rings(0.5e-3).expect("valid rings");
        pool.install(|| rings.run_steps(20)).expect("warm-up");
        g.throughput(Throughput::Elements(rings.len() as u64));
        g.bench_with_input(BenchmarkId::new("pysph_rings", threads), &(), |b, _| {
            b.iter(|| pool.install(|| rings.step()).unwrap())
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
    targets = peers
}
criterion_main!(benches);
