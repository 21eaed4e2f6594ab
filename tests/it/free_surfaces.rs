//! Free surfaces (issue 15): the hoop stress at a hole's wall against Kirsch, the corrected
//! momentum's conservation and its plane-strain modulus, at coarse resolution (the full study:
//! `cargo run --release --example free_surfaces -- --study`, docs/validation.md).

use crate::common;
use iksph::accuracy::{
    Hole, HolePacking, Knobs, first_failures, plane_strain_modulus, plane_strain_modulus_rotated,
    rotated_lattice,
};
use iksph::prelude::*;

fn hole(corrected_momentum: bool, correction: bool, k0: f64) -> iksph::accuracy::HoleOutcome {
    let mut h = Hole::new(10.0, k0, HolePacking::Rings);
    h.knobs.correction = correction;
    h.knobs.corrected_momentum = corrected_momentum;
    let o = h.run().unwrap();
    println!(
        "hole a/dx 10, K0 {k0}, correction {correction}, corrected momentum {corrected_momentum}: {o:?}"
    );
    // Settled to the static solution.
    assert!(o.kinetic_ratio < 1e-6, "not static: {}", o.kinetic_ratio);
    o
}

/// With the gradient correction the wall of a ring-packed hole reads Kirsch's hoop stress
/// within 5 % at 10 particles across the radius, in a uniaxial and a biaxial far field;
/// without it the wall is soft by more than 10 % (the zeroth-order error of the truncated
/// kernel sum, which does not shrink with Δx).
#[test]
fn hole_wall_reads_kirsch_with_the_correction() {
    for k0 in [0.0, 0.5] {
        let o = hole(false, true, k0);
        assert!(o.wall_error.abs() < 0.05, "wall {:+.3}", o.wall_error);
        assert!(o.crown_error.abs() < 0.05, "crown {:+.3}", o.crown_error);
        assert!(
            o.profile_error.abs() < 0.06,
            "profile {:+.3}",
            o.profile_error
        );
    }
    let plain = hole(false, false, 0.0);
    assert!(
        plain.wall_error < -0.10,
        "plain wall {:+.3}",
        plain.wall_error
    );
    assert!(plain.operator_wall_error < -0.10);
}

#[test]
fn hole_wall_reads_kirsch_with_the_corrected_momentum() {
    let o = hole(true, true, 0.0);
    assert!(o.wall_error.abs() < 0.05, "wall {:+.3}", o.wall_error);
    assert!(o.crown_error.abs() < 0.08, "crown {:+.3}", o.crown_error);
    assert!(
        o.profile_error.abs() < 0.05,
        "profile {:+.3}",
        o.profile_error
    );
}

/// The corrected momentum keeps the pair force antisymmetric: momentum is conserved to
/// round-off in a collision of two free discs (all free surface) …
#[test]
fn corrected_momentum_conserves_momentum() {
    let (dp, ke) = common::two_disc_collision(true, 0.0);
    println!("corrected momentum collision: relative momentum change {dp:.2e}, KE {ke:.3}");
    assert!(dp < 1e-12, "relative momentum change {dp:e}");
    assert!(ke < 0.95, "no collision happened");
}

/// … and with the energy equation the total energy of a vibrating free block drifts by less
/// than 1 % over 2000 steps.
#[test]
fn corrected_momentum_conserves_energy() {
    let (dx, l) = (1e-3, 0.02);
    let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(l, l), dx)
        .unwrap()
        .with_velocity(|x| {
            let k = std::f64::consts::PI / l;
            Vector::new(2.0 * (k * x.x).sin() * (k * x.y).cos(), -(k * x.y).sin())
        });
    let mut sim = Simulation::builder(specimen)
        .material(Material::elastic(common::rock()))
        .corrected_momentum(true)
        .effects((EnergyEquation,))
        .build()
        .unwrap();
    let e0 = sim.kinetic_energy() + sim.internal_energy().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        sim.run_steps(20).unwrap();
        let e = sim.kinetic_energy() + sim.internal_energy().unwrap();
        worst = worst.max((e / e0 - 1.0).abs());
    }
    println!("corrected momentum: energy drift over 2000 steps {worst:.2e}");
    assert!(worst < 0.01, "energy drift {worst:e}");
}

/// Between mirror-wall platens (corners included) the corrected momentum is stable and gives
/// the plane-strain modulus within 1 % at 2.5 mm (the plain form: −5 % at 1.25 mm).
#[test]
fn corrected_momentum_gives_the_block_modulus() {
    let k = Knobs {
        corrected_momentum: true,
        ..Knobs::at(2.5e-3)
    };
    let o = plane_strain_modulus(&k).unwrap();
    println!("block modulus with the corrected momentum at 2.5 mm: {o:?}");
    assert!(
        o.error < 0.01,
        "modulus error {:+.4}",
        o.value / o.reference - 1.0
    );
}

/// Dummy-wall platens on an aligned block (where the mirror wall is exact) read the mirror
/// wall's modulus within 2 % at 2.5 mm (measured −0.7 %): the dummy lattice sits where the
/// ghosts would, and the interpolated state is the mirrored one to the interpolation's error.
#[test]
fn dummy_walls_match_mirror_walls_on_an_aligned_block() {
    let mirror = plane_strain_modulus(&Knobs::at(2.5e-3)).unwrap();
    let dummy = plane_strain_modulus(&Knobs {
        wall_model: WallModel::Dummy,
        ..Knobs::at(2.5e-3)
    })
    .unwrap();
    let d = dummy.value / mirror.value - 1.0;
    println!("aligned block at 2.5 mm: mirror {mirror:?}, dummy {dummy:?} ({d:+.4})");
    assert!(d.abs() < 0.02, "dummy vs mirror {d:+.4}");
}

/// A block whose faces are not lattice rows (a square lattice rotated by 15°, 30° and 45°,
/// Voronoi areas, platens on the block's faces) between dummy-wall platens reads the aligned
/// block's modulus within 20 % at 1.25 mm (measured −14.3 / −12.3 / −8.5 %; the target
/// is 3 %, missed: docs/validation.md), less than half the mirror walls' error (−50.7 % at 30°).
#[test]
fn dummy_walls_carry_a_rotated_block() {
    let k = |wall_model| Knobs {
        wall_model,
        ..Knobs::at(1.25e-3)
    };
    let e0 = plane_strain_modulus(&k(WallModel::Dummy)).unwrap().value;
    let mut d30 = 0.0;
    for angle in [15.0, 30.0, 45.0] {
        let e = plane_strain_modulus_rotated(&k(WallModel::Dummy), angle)
            .unwrap()
            .value;
        let d = e / e0 - 1.0;
        println!("rotated {angle}° at 1.25 mm, dummy walls: {d:+.4}");
        assert!(d.abs() < 0.2, "{angle}°: {d:+.4}");
        if angle == 30.0 {
            d30 = d;
        }
    }
    let m0 = plane_strain_modulus(&k(WallModel::Mirror)).unwrap().value;
    let m = plane_strain_modulus_rotated(&k(WallModel::Mirror), 30.0)
        .unwrap()
        .value;
    let m30 = m / m0 - 1.0;
    println!("rotated 30° at 1.25 mm, mirror walls: {m30:+.4}");
    assert!(
        d30.abs() < 0.5 * m30.abs(),
        "dummy {d30:+.4} vs mirror {m30:+.4}"
    );
}

/// The Voronoi areas of a rotated lattice tile the box (total = box area to round-off, every
/// cell positive and at most a few Δx²); on the aligned lattice every cell is Δx²; a particle
/// outside the box is refused by name.
#[test]
fn voronoi_areas_tile_the_box() {
    let (w, h, dx) = (0.025, 0.02, 1.25e-3);
    for angle in [0.0, 17.0, 30.0, 45.0] {
        let s = Specimen::from_positions(rotated_lattice(w, h, dx, angle), dx)
            .unwrap()
            .with_voronoi_areas(Vector::ZERO, Vector::new(w, h))
            .unwrap();
        let a = s.areas();
        let total: f64 = a.iter().sum();
        println!("{angle}°: {} particles, area {total:.6e}", a.len());
        assert!((total / (w * h) - 1.0).abs() < 1e-9, "{angle}°: {total:e}");
        assert!(a.iter().all(|&c| c > 0.0 && c < 4.0 * dx * dx), "{angle}°");
        if angle == 0.0 {
            assert!(a.iter().all(|&c| (c / (dx * dx) - 1.0).abs() < 1e-9));
        }
    }
    let err = Specimen::from_positions(vec![Vector::new(0.01, 0.01), Vector::new(0.03, 0.01)], dx)
        .unwrap()
        .with_voronoi_areas(Vector::ZERO, Vector::new(w, h))
        .unwrap_err();
    assert!(err.to_string().contains("position"), "{err}");
    assert!(err.to_string().contains("= 1"), "{err}");
}

/// Specimen (1) at 2 mm between dummy-wall platens: on the aligned lattice nothing fails at a
/// contact before the peak; with the lattice rotated by 30° the first contact failure comes at
/// more than twice the mirror walls' load (measured 1.40 against 0.50 MPa; the aligned
/// specimen's first failure, at the flaw tip, 1.84 MPa: the 90 % is missed at this
/// resolution, met at 1 mm, docs/validation.md).
#[test]
fn dummy_walls_delay_contact_failure_on_a_rotated_specimen() {
    let k = |wall_model| Knobs {
        wall_model,
        ..Knobs::at(2e-3)
    };
    let aligned = first_failures(&k(WallModel::Dummy), 0.0).unwrap();
    println!("aligned, dummy walls: {aligned:?}");
    assert!(aligned.contact.is_none(), "{aligned:?}");
    let tip = aligned
        .inner
        .expect("the aligned specimen fails at its flaw")
        .1;
    let flaw = iksph::paper::Compression::single_flaw(2e-3).fissures[0];
    let near_tip = (tip - flaw.a).length().min((tip - flaw.b).length());
    assert!(
        near_tip < 3.0 * 2e-3,
        "first failure {tip:?}, {near_tip:e} m from a tip"
    );
    let contact = |wall| {
        let f = first_failures(&k(wall), 30.0).unwrap();
        println!("30°, {wall:?} walls: {f:?}");
        f.contact.expect("a rotated specimen fails at a contact").0
    };
    let (dummy, mirror) = (contact(WallModel::Dummy), contact(WallModel::Mirror));
    assert!(dummy > 2.0 * mirror, "dummy {dummy:e} vs mirror {mirror:e}");
}

/// Hourglass control (α = 5) with dummy-wall platens: the rotated block reads the aligned
/// block's modulus within 3 % at 15°, 30° and 45° at 1.25 mm (the target 3; measured
/// −1.50 / −1.33 / −0.84 %; without it −14.3 / −12.3 / −8.5 %), and the aligned block moves by
/// less than 1 % (an affine field feels no hourglass force; measured +0.25 %).
#[test]
fn hourglass_control_gives_a_rotated_block_the_aligned_modulus() {
    let k = |hourglass| Knobs {
        wall_model: WallModel::Dummy,
        hourglass,
        ..Knobs::at(1.25e-3)
    };
    let plain = plane_strain_modulus(&k(0.0)).unwrap().value;
    let e0 = plane_strain_modulus(&k(5.0)).unwrap().value;
    println!("aligned block, α 5 vs 0: {:+.4}", e0 / plain - 1.0);
    assert!((e0 / plain - 1.0).abs() < 0.01, "{:+.4}", e0 / plain - 1.0);
    for angle in [15.0, 30.0, 45.0] {
        let e = plane_strain_modulus_rotated(&k(5.0), angle).unwrap().value;
        let d = e / e0 - 1.0;
        println!("rotated {angle}°, dummy walls, α 5: {d:+.4}");
        assert!(d.abs() < 0.03, "{angle}°: {d:+.4}");
    }
}

/// The hourglass force is antisymmetric: momentum is conserved to round-off in the collision of
/// two free discs; a negative or non-finite coefficient is refused by name.
#[test]
fn hourglass_control_conserves_momentum() {
    let (dp, ke) = common::two_disc_collision(false, 5.0);
    println!("hourglass α 5 collision: relative momentum change {dp:.2e}, KE {ke:.3}");
    assert!(dp < 1e-12, "relative momentum change {dp:e}");
    assert!(ke < 0.95, "no collision happened");
    for bad in [-1.0, f64::NAN] {
        let err = Simulation::builder(
            Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap(),
        )
        .material(Material::elastic(common::rock()))
        .hourglass_control(bad)
        .build()
        .err()
        .expect("refused");
        assert!(err.to_string().contains("hourglass"), "{err}");
    }
}
