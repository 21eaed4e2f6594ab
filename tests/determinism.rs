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
