//! Effects: only what a scene asks for runs; each effect does what it documents.

use crate::common;
use iksph::effects::Effect;
use iksph::prelude::*;

fn block(v: Vector) -> Specimen {
    Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3)
        .unwrap()
        .with_velocity(move |x| v * (x.x / 0.01))
}

#[test]
fn without_energy_effect_the_energy_field_is_never_written() {
    let mut sim = Simulation::builder(block(Vector::new(1.0, 0.0)))
        .material(Material::elastic(common::rock()))
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()
        .unwrap();
    assert!(sim.energies().is_none() && sim.internal_energy().is_none());
    sim.run_steps(50).unwrap();
    assert!(
        sim.energies().is_none(),
        "no energy storage without EnergyEquation"
    );
    // With it, viscous heating shows up in e.
    let mut sim = Simulation::builder(block(Vector::new(1.0, 0.0)))
        .material(Material::elastic(common::rock()))
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(), EnergyEquation))
        .build()
        .unwrap();
    sim.run_steps(50).unwrap();
    assert!(sim.energies().unwrap().iter().any(|&e| e != 0.0));
}

#[test]
fn hook_flags_are_compile_time_constants() {
    type Elastic = ();
    type All = (
        ArtificialViscosity,
        ArtificialStress,
        Xsph,
        Gravity,
        EnergyEquation,
    );
    const { assert!(!<Elastic as Effect>::PAIR && !<Elastic as Effect>::ENERGY) };
    const { assert!(<All as Effect>::PAIR && <All as Effect>::ENERGY && <All as Effect>::PREPARE) };
    const { assert!(!<(Gravity,) as Effect>::PAIR && !<(Gravity,) as Effect>::NEEDS_W) };
}

#[test]
fn gravity_accelerates_a_free_body_with_overload_ramp() {
    let g = Vector::new(0.0, -9.81);
    let lambda = 100.0;
    let mut sim = Simulation::builder(block(Vector::ZERO))
        .material(Material::elastic(common::rock()))
        .effects((Gravity::new(g).unwrap().with_overload_rate(lambda).unwrap(),))
        .build()
        .unwrap();
    sim.run_until(1e-4).unwrap();
    let t = sim.time();
    let m: f64 = sim.masses().iter().sum();
    let vy = sim.linear_momentum().y / m;
    // v(t) = g (t + λ t²/2) for the ramp g(1 + λ t); the leapfrog velocity lives at t − dt/2.
    let th = t - 0.5 * sim.last_time_step();
    let expect = g.y * (th + 0.5 * lambda * th * th);
    assert!((vy / expect - 1.0).abs() < 1e-6, "{vy} vs {expect}");
}

#[test]
fn type_one_boundary_repels_approaching_particles() {
    let dx = 1e-3;
    let s = Specimen::rectangle(Vector::new(0.0, 0.001), Vector::new(0.01, 0.005), dx)
        .unwrap()
        .with_velocity(|_| Vector::new(0.0, -5.0));
    let wall = RepulsiveBoundary::new(
        vec![(Vector::new(-0.005, 0.0), Vector::new(0.015, 0.0))],
        dx,
        dx,
        25.0 * 25.0,
    )
    .unwrap();
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .effects((wall, ArtificialViscosity::new(1.0, 1.0).unwrap()))
        .build()
        .unwrap();
    let mut ymin = f64::INFINITY;
    while sim.time() < 2e-4 {
        sim.run_steps(10).unwrap();
        ymin = ymin.min(
            sim.positions()
                .iter()
                .map(|p| p.y)
                .fold(f64::INFINITY, f64::min),
        );
    }
    assert!(ymin > 0.0, "a particle crossed the boundary line: {ymin}");
    assert!(sim.linear_momentum().y > 0.0, "the body did not bounce");
}

#[test]
fn artificial_stress_and_xsph_run_and_conserve_momentum() {
    let s = block(Vector::new(3.0, -1.0)).with_stress(|_| Stress::new(1e6, 2e6, 0.0, 0.0));
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .effects((
            ArtificialStress::default(),
            Xsph::default(),
            ArtificialViscosity::new(1.0, 1.0).unwrap(),
        ))
        .build()
        .unwrap();
    let p0 = sim.linear_momentum();
    let scale = common::momentum_scale(sim.velocities(), sim.masses());
    sim.run_steps(200).unwrap();
    assert!((sim.linear_momentum() - p0).length() < 1e-12 * scale);
}

#[test]
fn xsph_pulls_a_fast_particle_towards_its_neighbours_velocity() {
    // One particle moving at u through a block at rest. XSPH advects it with
    // u + ε Σ_j (m_j/ρ̄)(0 − u) W_ij = u (1 − ε Σ_{j≠i} V_j W_ij) ≈ u (1 − 0.5 (1 − V W(0))),
    // i.e. 0.66 u for h = 1.2 Δx (V W(0) = 10/(7π·1.44) = 0.316); a sign error would give 1.34 u.
    let dx = 1e-3;
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.011, 0.011), dx).unwrap();
    let centre = s
        .positions()
        .iter()
        .position(|p| (*p - Vector::splat(0.0055)).length() < 1e-6)
        .unwrap();
    let u = 1e-3;
    let s = s.with_velocity(|p| {
        if (p - Vector::splat(0.0055)).length() < 1e-6 {
            Vector::new(u, 0.0)
        } else {
            Vector::ZERO
        }
    });
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .time_step(TimeStep::Fixed(1e-9))
        .effects((Xsph::default(),))
        .build()
        .unwrap();
    let x0 = sim.positions()[centre];
    sim.step().unwrap();
    let moved = (sim.positions()[centre] - x0).x / (u * 1e-9);
    let vw0 = 10.0 / (7.0 * std::f64::consts::PI * 1.44);
    let expect = 1.0 - 0.5 * (1.0 - vw0);
    assert!(
        (moved / expect - 1.0).abs() < 0.02,
        "moved {moved} u dt, expected {expect}"
    );
}
