//! Shared helpers for the integration tests.
#![allow(dead_code)]

use iksph::Elastic;

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).unwrap()
}

/// The seed every property test starts from unless `PROPTEST_RNG_SEED` is set: a test run is
/// reproducible (CI, a newcomer and a bisect all see the same cases); a longer exploratory run
/// sets `PROPTEST_RNG_SEED=<n>` and `PROPTEST_CASES=<m>`.
pub const FUZZ_SEED: u64 = 0x1457_2021;

/// Proptest configuration for a property: `PROPTEST_CASES` cases when set, else `cases` (the
/// bounded run CI does), from [`FUZZ_SEED`] unless `PROPTEST_RNG_SEED` is set. Every other field
/// as proptest's default (which reads the remaining `PROPTEST_*` variables).
pub fn fuzz_config(cases: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, RngSeed};
    let set = |name: &str| std::env::var_os(name).is_some();
    let mut c = Config::default();
    if !set("PROPTEST_CASES") {
        c.cases = cases;
    }
    if !set("PROPTEST_RNG_SEED") {
        c.rng_seed = RngSeed::Fixed(FUZZ_SEED);
    }
    c
}

/// Two free elastic discs (6 and 4 mm, Δx 1 mm) colliding at +40 and −60 m/s with viscosity
/// α = β = 1, run for 60 µs (long enough to meet: the gap ≈ 2.5 mm closes at 100 m/s in 25 µs),
/// with or without the corrected momentum, with hourglass coefficient `hourglass`: (relative
/// momentum change, final over initial kinetic energy).
pub fn two_disc_collision(corrected_momentum: bool, hourglass: f64) -> (f64, f64) {
    use iksph::prelude::*;
    let dx = 1e-3;
    let a = Specimen::disc(Vector::new(0.0, 0.0), 6e-3, dx)
        .unwrap()
        .with_velocity(|_| Vector::new(40.0, 5.0));
    let b = Specimen::disc(Vector::new(12.5e-3, 2e-3), 4e-3, dx)
        .unwrap()
        .with_velocity(|_| Vector::new(-60.0, 0.0));
    let mut sim = Simulation::builder(a.merge(b).unwrap())
        .material(Material::elastic(rock()))
        .corrected_momentum(corrected_momentum)
        .hourglass_control(hourglass)
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()
        .unwrap();
    let p0 = sim.linear_momentum();
    let scale = momentum_scale(sim.velocities(), sim.masses());
    let ke0 = sim.kinetic_energy();
    sim.run_until(60e-6).unwrap();
    (
        (sim.linear_momentum() - p0).length() / scale,
        sim.kinetic_energy() / ke0,
    )
}

/// Σ m |v| \[kg m/s per m\]: the scale against which a momentum error is round-off.
pub fn momentum_scale(velocities: &[iksph::Vector], masses: &[f64]) -> f64 {
    velocities
        .iter()
        .zip(masses)
        .map(|(v, m)| m * v.length())
        .sum()
}
