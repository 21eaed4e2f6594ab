//! Conservation: linear momentum in an elastic two-body collision, total energy without viscosity.

use crate::common;
use iksph::prelude::*;

#[test]
fn momentum_conserved_in_two_body_collision() {
    let (dp, ke) = common::two_disc_collision(false, 0.0);
    println!("two-body collision: relative momentum change {dp:.2e}, KE {ke:.3} of initial");
    assert!(dp < 1e-12, "relative momentum change {dp:e}");
    // They did collide: kinetic energy went into elastic waves.
    assert!(ke < 0.95, "no collision happened");
}

#[test]
fn total_energy_drift_below_one_percent_over_2000_steps() {
    let dx = 1e-3;
    let l = 0.02;
    let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(l, l), dx)
        .unwrap()
        .with_velocity(|x| {
            let k = std::f64::consts::PI / l;
            Vector::new(2.0 * (k * x.x).sin() * (k * x.y).cos(), -(k * x.y).sin())
        });
    let mut sim = Simulation::builder(specimen)
        .material(Material::elastic(common::rock()))
        .effects((EnergyEquation,))
        .build()
        .unwrap();
    let e0 = sim.kinetic_energy() + sim.internal_energy().unwrap();
    let mut worst: f64 = 0.0;
    let mut min_ke = f64::INFINITY;
    for _ in 0..100 {
        sim.run_steps(20).unwrap();
        let e = sim.kinetic_energy() + sim.internal_energy().unwrap();
        worst = worst.max((e / e0 - 1.0).abs());
        min_ke = min_ke.min(sim.kinetic_energy());
    }
    assert_eq!(sim.steps(), 2000);
    println!("energy drift over 2000 steps: {worst:.2e}");
    assert!(worst < 0.01, "energy drift {worst:e}");
    // Energy really moved between kinetic and internal (the test would be empty otherwise) …
    assert!(min_ke < 0.7 * e0, "min kinetic energy {min_ke:e} of {e0:e}");
    // … and the internal energy is the elastic strain energy stored by the stresses.
    let (ie, se) = (sim.internal_energy().unwrap(), sim.strain_energy());
    assert!(
        (ie - se).abs() < 0.05 * e0,
        "internal {ie:e} vs strain energy {se:e}"
    );
}
