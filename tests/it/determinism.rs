//! Results do not depend on the thread count (gather passes, fixed neighbour order).

use crate::common;
use iksph::loading::compression_platens;
use iksph::prelude::*;

fn run(threads: usize, model: WallModel) -> (Vec<Vector>, Vec<Vector>, Vec<Stress>, Vector) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        // 70 × 70 = 4900 particles: above the serial threshold, so the passes really split.
        let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.07, 0.07), 1e-3)
            .unwrap()
            .with_velocity(|x| Vector::new((x.y * 300.0).sin(), (x.x * 200.0).cos()));
        let [b, t] = compression_platens(&s, 1.0, 0.0).unwrap();
        let mut sim = Simulation::builder(s)
            .material(Material::elastic(common::rock()))
            .wall(b.with_model(model))
            .wall(t.with_model(model))
            // The dummy-wall run has the hourglass control on too.
            .hourglass_control(if model == WallModel::Dummy { 5.0 } else { 0.0 })
            .gradient_correction(true)
            .effects((
                ArtificialViscosity::new(1.0, 1.0).unwrap(),
                ArtificialStress::default(),
                Xsph::default(),
            ))
            .build()
            .unwrap();
        sim.run_steps(60).unwrap();
        (
            sim.positions().to_vec(),
            sim.velocities().to_vec(),
            sim.deviatoric_stresses().to_vec(),
            sim.walls()[1].reaction(),
        )
    })
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    for model in [WallModel::Mirror, WallModel::Dummy] {
        same_bits(run(1, model), run(2, model));
    }
}

fn same_bits(
    a: (Vec<Vector>, Vec<Vector>, Vec<Stress>, Vector),
    b: (Vec<Vector>, Vec<Vector>, Vec<Stress>, Vector),
) {
    let bits = |v: &[Vector]| {
        v.iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a.0), bits(&b.0));
    assert_eq!(bits(&a.1), bits(&b.1));
    assert!(
        a.2.iter()
            .zip(&b.2)
            .all(|(s, t)| s.xx.to_bits() == t.xx.to_bits() && s.xy.to_bits() == t.xy.to_bits())
    );
    assert_eq!(a.3.y.to_bits(), b.3.y.to_bits());
}

/// A one-bit change anywhere in the state changes the digest; equal runs give equal digests.
#[test]
fn state_digest_tells_runs_apart() {
    let make = |v: f64| {
        let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.02, 0.02), 1e-3)
            .unwrap()
            .with_velocity(move |x| Vector::new(v * x.y, 0.0));
        let mut sim = Simulation::builder(s)
            .material(Material::elastic(common::rock()))
            .build()
            .unwrap();
        sim.run_steps(10).unwrap();
        sim.state_digest()
    };
    assert_eq!(make(1.0), make(1.0));
    assert_ne!(make(1.0), make(f64::from_bits(1.0f64.to_bits() + 1)));
}

/// Reordering the particles (Morton order) changes only the summation order: the same
/// particles end within round-off of the same places.
#[test]
fn morton_order_changes_results_only_by_round_off() {
    let base = Specimen::rectangle(Vector::ZERO, Vector::new(0.06, 0.04), 1e-3)
        .unwrap()
        .with_velocity(|x| Vector::new((x.y * 300.0).sin(), (x.x * 200.0).cos()));
    let mut sorted = base.clone();
    let order = sorted.sort_spatially();
    assert_ne!(order, (0..base.len()).collect::<Vec<_>>());
    let run = |s: Specimen| {
        let mut sim = Simulation::builder(s)
            .material(Material::elastic(common::rock()))
            .effects((ArtificialViscosity::new(1.0, 1.0).unwrap(),))
            .build()
            .unwrap();
        sim.run_steps(100).unwrap();
        sim.positions().to_vec()
    };
    let (a, b) = (run(base), run(sorted));
    for (k, &i) in order.iter().enumerate() {
        assert!((a[i] - b[k]).length() < 1e-15, "particle {i}");
    }
    let mut bad = Specimen::rectangle(Vector::ZERO, Vector::new(0.002, 0.002), 1e-3).unwrap();
    assert!(matches!(
        bad.permute(&[0, 0, 1, 2]),
        Err(Error::InvalidParameter { name: "order", .. })
    ));
    assert!(bad.permute(&[0, 1]).is_err());
    assert!(bad.permute(&[3, 2, 1, 0]).is_ok());
}

/// A fracturing, energy-conserving simulation with a moving platen (every kind of state a
/// checkpoint must carry: failure modes and times, crack-band softening, specific energy, wall
/// displacement).
fn fracturing(
    model: WallModel,
) -> Simulation<
    CubicSpline,
    MieGruneisen,
    MohrCoulomb,
    CellList,
    PairMask,
    (ArtificialViscosity, EnergyEquation, CrackContact),
> {
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.04, 0.04), 1e-3)
        .unwrap()
        // A spin of 1500 rad/s on top of a straining field: the Verlet list is rebuilt several
        // times, so the restored build positions and rebuild schedule are exercised.
        .with_velocity(|x| {
            let r = x - Vector::splat(0.02);
            Vector::new(2.0 * r.x - 1500.0 * r.y, -3.0 * r.y + 1500.0 * r.x)
        });
    let [b, t] = compression_platens(&s, 2.0, 1e-5).unwrap();
    let strength = MohrCoulomb::new(1e5, 30f64.to_radians(), 2e4).unwrap();
    let builder = Simulation::builder(s);
    // The dummy-wall run has Weibull strengths too (rebuilt from the seed: no new state).
    let builder = match model {
        WallModel::Dummy => builder
            .strength_heterogeneity(iksph::heterogeneity::Weibull::new(10.0, 1e-6, 3).unwrap()),
        _ => builder,
    };
    builder
        .material(Material::elastic(common::rock()).with_failure(strength))
        .coupling(PairMask)
        // A crack band: the softening records and damage are checkpointed too.
        .crack_band(CrackBand::new(1e-3, common::rock().youngs_modulus(), 2.0).unwrap())
        .wall(b.with_model(model))
        .wall(t.with_model(model))
        // The dummy-wall run has the hourglass control on too (F from x and X: no new state).
        .hourglass_control(if model == WallModel::Dummy { 5.0 } else { 0.0 })
        .effects((
            ArtificialViscosity::new(1.0, 1.0).unwrap(),
            EnergyEquation,
            CrackContact::default(),
        ))
        .build()
        .unwrap()
}

/// Save at step 150 of 300, restore into a freshly built simulation, step on: bitwise the same
/// state as the uninterrupted run (and the Verlet list is rebuilt with the same pair order).
#[test]
fn a_restored_simulation_steps_to_the_same_bits() {
    for model in [WallModel::Mirror, WallModel::Dummy] {
        restored_steps_to_the_same_bits(model);
    }
}

fn restored_steps_to_the_same_bits(model: WallModel) {
    let mut a = fracturing(model);
    a.run_steps(150).unwrap();
    let mut e = iksph::checkpoint::Encoder::default();
    a.save_state(&mut e).unwrap();
    a.run_steps(150).unwrap();
    assert!(
        a.failure_modes().unwrap().iter().any(|m| m.is_failed()),
        "the test must cover failure"
    );
    assert!(
        a.damage().unwrap().iter().any(|&d| d > 0.0 && d < 1.0),
        "the test must cover softening"
    );
    let mut b = fracturing(model);
    let mut d = iksph::checkpoint::Decoder::new(e.as_bytes());
    b.restore_state(&mut d).unwrap();
    d.finish().unwrap();
    assert_eq!(b.steps(), 150);
    b.run_steps(150).unwrap();
    assert_eq!(a.state_digest(), b.state_digest());
    assert_eq!(a.neighbour_rebuilds(), b.neighbour_rebuilds());
    assert!(
        a.neighbour_rebuilds() > 3,
        "the list must be rebuilt during the run"
    );
}

/// A state saved from another set-up (other particle count, no platens) is refused and leaves
/// the simulation as it was.
#[test]
fn a_mismatched_state_is_refused_and_changes_nothing() {
    let other = Simulation::builder(
        Specimen::rectangle(Vector::ZERO, Vector::new(0.03, 0.04), 1e-3).unwrap(),
    )
    .material(Material::elastic(common::rock()))
    .build()
    .unwrap();
    let mut e = iksph::checkpoint::Encoder::default();
    other.save_state(&mut e).unwrap();
    let mut b = fracturing(WallModel::Mirror);
    b.run_steps(5).unwrap();
    let before = b.state_digest();
    let err = b
        .restore_state(&mut iksph::checkpoint::Decoder::new(e.as_bytes()))
        .unwrap_err();
    assert!(err.to_string().contains("particle count"), "{err}");
    assert_eq!(b.state_digest(), before);
    // Cut short: refused too.
    let mut e = iksph::checkpoint::Encoder::default();
    b.save_state(&mut e).unwrap();
    let half = &e.as_bytes()[..e.as_bytes().len() / 2];
    assert!(
        b.restore_state(&mut iksph::checkpoint::Decoder::new(half))
            .is_err()
    );
    assert_eq!(b.state_digest(), before);
}
