//! Results do not depend on the thread count (gather passes, fixed neighbour order).

mod common;
use iksph::prelude::*;
use iksph::scenarios::compression_platens;

fn run(threads: usize) -> (Vec<Vector>, Vec<Vector>, Vec<Stress>, Vector) {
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
            .wall(b)
            .wall(t)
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
    let a = run(1);
    let b = run(2);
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
