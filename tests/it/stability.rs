//! Hard cases stay numerically stable, or stop early with a typed error before anything
//! non-finite is produced (docs/stability.md has the measured margins).

use crate::common;
use iksph::loading::{axial_stress_strain, compression_platens};
use iksph::prelude::*;
use proptest::prelude::*;

// ---------------------------------------------------------------- colliding rubber rings (C4)

fn rubber() -> Elastic {
    iksph::peers::ring_rubber()
}

/// Two rings (inner 0.03 m, outer 0.04 m, centres 0.082 m apart) at ±237.9 m/s, Δx = 1 mm
/// (coarser than Gray et al.'s 0.5 mm), h = 1.5 Δx, α = β = 1, XSPH 0.5, energy equation.
fn rings(
    artificial_stress: bool,
) -> (
    Specimen,
    impl Fn(Specimen) -> Result<Box<dyn SimulationView>, Error>,
) {
    let s = iksph::peers::colliding_rings(1e-3).unwrap();
    let build = move |s: Specimen| -> Result<Box<dyn SimulationView>, Error> {
        let base = Simulation::builder(s)
            .material(Material::elastic(rubber()))
            .smoothing_ratio(1.5)
            .domain(Vector::new(-0.5, -0.5), Vector::new(0.5, 0.5));
        let av = ArtificialViscosity::new(1.0, 1.0)?;
        Ok(if artificial_stress {
            Box::new(
                base.effects((
                    av,
                    ArtificialStress::new(0.3, 4)?,
                    Xsph::new(0.5)?,
                    EnergyEquation,
                ))
                .build()?,
            )
        } else {
            Box::new(
                base.clumping_limit(0.5)
                    .effects((av, Xsph::new(0.5)?, EnergyEquation))
                    .build()?,
            )
        })
    };
    (s, build)
}

/// The two ring simulations behind one interface (set-up only; stepping is monomorphised).
fn energy(sim: &dyn SimulationView) -> f64 {
    sim.kinetic_energy() + sim.internal_energy().unwrap()
}

fn mean_vx_left(sim: &dyn SimulationView, half: usize) -> f64 {
    sim.velocities()[..half].iter().map(|v| v.x).sum::<f64>() / half as f64
}

#[test]
fn rubber_rings_bounce_apart_with_artificial_stress() {
    let (s, build) = rings(true);
    let half = s.len() / 2;
    let mut sim = build(s).unwrap();
    let dx = 1e-3;
    let e0 = energy(sim.as_ref());
    let (mut min_d, mut min_ratio, mut worst_drift) = (f64::INFINITY, f64::INFINITY, 0.0f64);
    let mut min_early = f64::INFINITY;
    while sim.time() < 2e-4 && (sim.time() < 5e-5 || mean_vx_left(sim.as_ref(), half) > 0.0) {
        sim.run_steps(10).unwrap();
        let st = sim.pair_statistics();
        min_d = min_d.min(st.min_distance);
        min_ratio = min_ratio.min(st.min_neighbour_ratio);
        if sim.time() < 5.5e-5 {
            min_early = min_early.min(st.min_distance);
        }
        worst_drift = worst_drift.max((energy(sim.as_ref()) / e0 - 1.0).abs());
    }
    println!(
        "rings with AS: min distance to 5.5e-5 s {:.3} dx; t {:.3e} s, min distance {:.3} dx, min neighbour ratio {min_ratio:.3}, energy drift {worst_drift:.2e}, left ring vx {:.1} m/s",
        min_early / dx,
        sim.time(),
        min_d / dx,
        mean_vx_left(sim.as_ref(), half)
    );
    // Through the impact (to 5.5e-5 s, where the run without artificial stress clumps to
    // 0.5 Δx) the criterion of Gray et al. holds with margin; over the whole slow rebound at
    // this coarse spacing the closest pair reaches 0.47 Δx (docs/stability.md).
    assert!(
        min_early >= 0.5 * dx,
        "pairs closed to {:.3} dx",
        min_early / dx
    );
    assert!(min_d >= 0.45 * dx, "pairs closed to {:.3} dx", min_d / dx);
    assert!(
        min_ratio >= 0.5,
        "a particle kept {min_ratio:.2} of its neighbours"
    );
    assert!(worst_drift < 0.05, "energy drifted {worst_drift:.3}");
    // Bounced: the left ring now moves left.
    assert!(mean_vx_left(sim.as_ref(), half) < 0.0);
}

#[test]
fn rubber_rings_without_artificial_stress_are_caught_by_the_clumping_monitor() {
    let (s, build) = rings(false);
    let mut sim = build(s).unwrap();
    let mut min_d = f64::INFINITY;
    let result = loop {
        min_d = min_d.min(sim.pair_statistics().min_distance);
        if let Err(e) = sim.run_steps(10) {
            break Err(e);
        }
        if sim.time() > 2e-4 {
            break Ok(());
        }
    };
    println!(
        "rings without AS: {result:?} at t = {:.3e} s, min distance {:.3} dx",
        sim.time(),
        min_d / 1e-3
    );
    match result {
        Err(Error::Clumping {
            distance, limit, ..
        }) => assert!(distance < limit),
        other => panic!("expected the clumping monitor to stop the run, got {other:?}"),
    }
}

// ---------------------------------------------------------------- tension bar

#[test]
fn bar_in_tension_does_not_clump_before_it_fails() {
    let dx = 1e-3;
    let (l, w) = (0.06, 0.01);
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(l, w), dx).unwrap();
    let strength = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
    // Grips pulled apart at 2 × 0.05 m/s, ramped over 30 µs (a sudden pull fails the grips).
    let pull = PrescribedVelocity::new(move |t: f64, x: Vector| {
        let v = 0.05 * (t / 3e-5).min(1.0);
        if x.x < 2.0 * dx {
            Some(Vector::new(-v, 0.0))
        } else if x.x > l - 2.0 * dx {
            Some(Vector::new(v, 0.0))
        } else {
            None
        }
    });
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()).with_failure(strength))
        .coupling(StressDegradation)
        .clumping_limit(0.5)
        .domain(Vector::new(-0.05, -0.05), Vector::new(0.11, 0.06))
        .effects((ArtificialViscosity::new(0.3, 0.3).unwrap(), pull))
        .build()
        .unwrap();
    let mut peak_sigma = 0.0f64;
    while sim.failure_modes().unwrap().iter().all(|m| !m.is_failed()) {
        sim.run_steps(20)
            .expect("no clumping and no blow-up before failure");
        assert!(sim.time() < 2e-3, "the bar never failed");
        let mid = (0..sim.len())
            .filter(|&i| (sim.initial_positions()[i].x - 0.5 * l).abs() < 2.0 * dx)
            .map(|i| sim.stress(i).xx)
            .sum::<f64>()
            / (2.0 * 2.0 * w / dx);
        peak_sigma = peak_sigma.max(mid);
    }
    let st = sim.pair_statistics();
    println!(
        "tension bar: first failure at t = {:.3e} s, mid-bar σ_xx up to {:.2} MPa, min distance {:.3} dx",
        sim.time(),
        peak_sigma / 1e6,
        st.min_distance / dx
    );
    assert!(st.min_distance > 0.8 * dx);
    // The bar carried tension of the order of σ_t = 2 MPa before its first failure.
    assert!(peak_sigma > 1e6, "peak mid-bar stress {peak_sigma} Pa");
}

// ---------------------------------------------------------------- high-velocity impact

#[test]
fn projectile_impact_at_300_m_s_stays_finite_and_conserves_momentum() {
    let dx = 1e-3;
    let v0 = 300.0;
    let plate = Specimen::rectangle(Vector::ZERO, Vector::new(0.06, 0.02), dx).unwrap();
    let shot = Specimen::disc(Vector::new(0.03, 0.0265), 0.005, dx)
        .unwrap()
        .with_velocity(|_| Vector::new(0.0, -v0));
    let s = plate.merge(shot).unwrap();
    let strength = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()).with_failure(strength))
        .coupling(PairMask)
        .domain(Vector::new(-0.2, -0.2), Vector::new(0.26, 0.25))
        .effects((
            ArtificialViscosity::new(1.0, 1.0).unwrap(),
            CrackContact::default(),
        ))
        .build()
        .unwrap();
    let p0 = sim.linear_momentum();
    let scale = v0 * sim.masses().iter().sum::<f64>();
    let dt0 = sim.stable_time_step();
    let mut min_dt = f64::INFINITY;
    for _ in 0..60 {
        sim.run_steps(10).unwrap();
        min_dt = min_dt.min(sim.last_time_step());
    }
    let drift = (sim.linear_momentum() - p0).length() / scale;
    let (t, sh) = iksph::loading::failure_counts(sim.failure_modes());
    println!(
        "impact: {} tensile, {} shear, momentum drift {drift:.2e}, min dt {:.3} of the initial stable step",
        t,
        sh,
        min_dt / dt0
    );
    assert!(t + sh > 20, "the impact must fracture the plate");
    assert!(drift < 1e-9, "momentum drift {drift:e}");
    assert!(min_dt > 0.1 * dt0, "time step collapsed to {min_dt:e}");
}

// ---------------------------------------------------------------- total fragmentation

fn fragmented<M: iksph::coupling::Coupling>(mask: M) -> (f64, f64) {
    let dx = 1e-3;
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.02, 0.04), dx).unwrap();
    let [b, t] = compression_platens(&s, 2.0, 1e-6).unwrap();
    let strength = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()).with_failure(strength))
        .coupling(mask)
        .wall(b)
        .wall(t)
        .effects((
            ArtificialViscosity::new(1.0, 1.0).unwrap(),
            CrackContact::default(),
        ))
        .build()
        .unwrap();
    for i in 0..sim.len() {
        sim.set_failure_mode(i, FailureMode::Tensile);
    }
    let mut stresses = Vec::new();
    for _ in 0..40 {
        sim.run_steps(25).unwrap();
        stresses.push(axial_stress_strain(sim.walls(), 0.02, 0.04));
    }
    let (s_end, e_end) = *stresses.last().unwrap();
    (s_end, e_end)
}

#[test]
fn fully_failed_specimen_keeps_running_and_resists_compression() {
    for (name, (stress, strain)) in [
        ("stress degradation", fragmented(StressDegradation)),
        ("pair mask + contact", fragmented(PairMask)),
    ] {
        println!(
            "all failed, {name}: {:.2} MPa at {:.3} % strain",
            stress / 1e6,
            100.0 * strain
        );
        assert!(stress.is_finite() && strain > 0.0);
        assert!(
            stress > 0.1e6,
            "{name}: {stress} Pa: no resistance to compression"
        );
    }
}

// ---------------------------------------------------------------- degenerate input

#[test]
fn coincident_particles_are_refused() {
    let mut pts: Vec<Vector> = (0..10)
        .flat_map(|i| (0..10).map(move |j| Vector::new(i as f64, j as f64) * 1e-3))
        .collect();
    pts.push(pts[42]);
    let s = Specimen::from_positions(pts, 1e-3).unwrap();
    match Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .build()
    {
        Err(Error::CoincidentParticles { i, j, distance }) => {
            assert_eq!((i, j), (42, 100));
            assert_eq!(distance, 0.0);
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("coincident particles accepted"),
    }
}

#[test]
fn isolated_particle_flies_ballistically() {
    let block = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    let lone = Specimen::from_positions(vec![Vector::new(0.05, 0.05)], 1e-3)
        .unwrap()
        .with_velocity(|_| Vector::new(1.0, 0.0));
    let mut sim = Simulation::builder(block.merge(lone).unwrap())
        .material(Material::elastic(common::rock()))
        .domain(Vector::splat(-0.1), Vector::splat(0.2))
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()
        .unwrap();
    let i = sim.len() - 1;
    sim.run_steps(500).unwrap();
    let x = sim.positions()[i];
    assert!((x.x - (0.05 + sim.time())).abs() < 1e-12 && x.y == 0.05);
    assert_eq!(sim.densities()[i], 2600.0);
}

fn block() -> Specimen {
    Specimen::rectangle(Vector::ZERO, Vector::new(0.02, 0.02), 1e-3)
        .unwrap()
        .with_velocity(|x| Vector::new(0.5 * (x.y * 150.0).sin(), 0.5 * (x.x * 150.0).cos()))
}

fn vibrating_block(h_over_dx: f64, time_step: TimeStep) -> Result<f64, Error> {
    let s = block();
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .smoothing_ratio(h_over_dx)
        .time_step(time_step)
        .domain(Vector::splat(-0.01), Vector::splat(0.03))
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()?;
    let k0 = sim.kinetic_energy();
    sim.run_steps(1000)?;
    Ok((sim.kinetic_energy() + sim.strain_energy()) / k0)
}

#[test]
fn smoothing_ratio_at_both_ends_of_its_range() {
    for r in [1.0, 2.0] {
        let e = vibrating_block(r, TimeStep::Courant(0.3)).unwrap();
        println!("h/dx = {r}: energy ratio after 1000 steps {e:.3}");
        assert!(e.is_finite() && e < 1.05, "h/dx {r}: energy grew to {e}");
    }
    for r in [0.999, 2.001] {
        assert!(matches!(
            vibrating_block(r, TimeStep::Courant(0.3)),
            Err(Error::InvalidParameter {
                name: "smoothing_ratio",
                ..
            })
        ));
    }
}

#[test]
fn time_step_exactly_at_the_cfl_limit_runs_and_just_above_is_refused() {
    let e = vibrating_block(1.2, TimeStep::Courant(iksph::MAX_COURANT)).unwrap();
    assert!(e < 1.05, "energy ratio {e}");
    let probe = Simulation::builder(block())
        .material(Material::elastic(common::rock()))
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()
        .unwrap();
    // The limit of the initial state: MAX_COURANT · min h/(c + |v| + 1.2 (α c + β max|μ|)).
    let limit = iksph::MAX_COURANT * probe.stable_time_step();
    let at = vibrating_block(1.2, TimeStep::Fixed(limit * (1.0 - 1e-12)));
    assert!(at.is_ok(), "{at:?}");
    let above = vibrating_block(1.2, TimeStep::Fixed(limit * 1.001));
    assert!(
        matches!(above, Err(Error::TimeStepTooLarge { .. })),
        "{above:?}"
    );
}

#[test]
fn thousand_to_one_stiffness_contrast_stays_finite() {
    let dx = 1e-3;
    let stiff = Specimen::rectangle(Vector::ZERO, Vector::new(0.02, 0.02), dx).unwrap();
    let soft = Specimen::rectangle(Vector::new(0.0, 0.02), Vector::new(0.02, 0.02), dx)
        .unwrap()
        .with_material(1);
    let s = stiff.merge(soft).unwrap();
    let [b, t] = compression_platens(&s, 0.2, 1e-5).unwrap();
    let soft_rock = Elastic::new(2600.0, 17e6, 0.14).unwrap();
    let mut sim = Simulation::builder(s)
        .materials(vec![
            Material::elastic(common::rock()),
            Material::elastic(soft_rock),
        ])
        .wall(b)
        .wall(t)
        .clumping_limit(0.3)
        .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
        .build()
        .unwrap();
    sim.run_steps(3000).unwrap();
    let (stress, strain) = axial_stress_strain(sim.walls(), 0.02, 0.04);
    // Series springs: the soft layer takes nearly all the strain, E_eff ≈ 2 E_soft.
    let e_eff = stress / strain;
    println!(
        "1000:1 contrast: E_eff {:.3e} Pa at strain {strain:.3e}",
        e_eff
    );
    assert!(stress.is_finite() && stress > 0.0);
    assert!(e_eff < 20.0 * soft_rock.plane_strain_modulus());
}

// ---------------------------------------------------------------- random states at the CFL limit

proptest! {
    #![proptest_config(common::fuzz_config(12))]
    #[test]
    fn random_jittered_states_stay_finite_at_the_cfl_limit(
        seed in any::<u64>(),
        jitter in 0.0f64..0.2,
        speed in 0.0f64..20.0,
        prestress in -10e6f64..10e6,
    ) {
        let dx = 1e-3;
        let mut state = seed | 1;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let pts: Vec<Vector> = (0..18)
            .flat_map(|i| (0..18).map(move |j| Vector::new(i as f64 + 0.5, j as f64 + 0.5)))
            .map(|p| (p + Vector::new(rnd(), rnd()) * (2.0 * jitter)) * dx)
            .collect();
        let (a, b, c) = (rnd() * 2000.0, rnd() * 2000.0, rnd() * 6.0);
        let s = Specimen::from_positions(pts, dx)
            .unwrap()
            .with_velocity(move |x| {
                Vector::new((a * x.x + b * x.y + c).sin(), (b * x.x - a * x.y).cos()) * speed
            })
            .with_stress(move |x| Stress {
                xx: prestress,
                yy: -prestress * (x.x * 300.0).cos(),
                xy: 0.3 * prestress,
                zz: 0.0,
            });
        let mut sim = Simulation::builder(s)
            .material(Material::elastic(common::rock()))
            .time_step(TimeStep::Courant(iksph::MAX_COURANT))
            .domain(Vector::splat(-0.05), Vector::splat(0.07))
            .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
            .build()
            .unwrap();
        sim.run_steps(200).unwrap();
        prop_assert!(sim.positions().iter().all(|p| p.is_finite()));
        prop_assert!(sim.deviatoric_stresses().iter().all(|s| s.is_finite()));
    }
}
