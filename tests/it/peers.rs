//! The cases iksph's speed is compared with other codes on (`iksph::peers`): they must be the
//! physics their docs say, or the comparison compares nothing.

use iksph::Error;
use iksph::peers::{lammps_plate, pysph_rings};

#[test]
fn lammps_plate_is_an_n_by_n_plate_compressing_with_its_momentum_conserved() {
    assert!(matches!(
        lammps_plate(3),
        Err(Error::InvalidParameter { name: "n", .. })
    ));
    let mut sim = lammps_plate(24).unwrap();
    assert_eq!(sim.len(), 24 * 24);
    let p0 = sim.linear_momentum();
    // v_y = −0.01 y/H: the mean is −0.005 m/s, so Σ m v_y = −0.005 Σ m.
    let mass: f64 = sim.masses().iter().sum();
    assert!((p0.y / mass + 0.005).abs() < 1e-4 * 0.005, "{p0}");
    sim.run_steps(200).unwrap();
    // No walls, no body forces, antisymmetric pair terms: momentum to round-off.
    let p = sim.linear_momentum();
    assert!((p - p0).length() < 1e-12 * p0.length(), "{p0} → {p}");
    // The velocity field compresses the plate vertically: the mean σ_yy is compressive.
    let syy: f64 = (0..sim.len()).map(|i| sim.stress(i).yy).sum::<f64>() / sim.len() as f64;
    assert!(syy < 0.0, "mean σ_yy = {syy} Pa");
}

#[test]
fn pysph_rings_are_two_rings_meeting_head_on_with_energy_conserved() {
    assert!(matches!(
        pysph_rings(0.0),
        Err(Error::InvalidParameter { name: "dx", .. })
    ));
    let mut sim = pysph_rings(2e-3).unwrap();
    let n = sim.len();
    assert_eq!(n % 2, 0, "two equal rings");
    let left = sim.positions()[..n / 2].iter().all(|x| x.x < 0.0);
    let right = sim.positions()[n / 2..].iter().all(|x| x.x > 0.0);
    assert!(left && right);
    // Head on at ±237.9 m/s: no net momentum.
    let mass: f64 = sim.masses().iter().sum();
    assert!(sim.linear_momentum().length() < 1e-12 * mass * 237.9);
    let energy = |s: &iksph::peers::RingsSim| s.kinetic_energy() + s.internal_energy().unwrap();
    let e0 = energy(&sim);
    sim.run_steps(300).unwrap();
    // The energy equation balances the kinetic-energy change pair by pair.
    let e = energy(&sim);
    assert!((e - e0).abs() < 1e-10 * e0, "{e0} → {e}");
}
