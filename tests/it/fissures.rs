//! PDSM fissure seeding (paper Sec. 3.2) and zero-thickness cuts.

use crate::common;
use iksph::fissure::{Fissure, Pdsm, PdsmAction, PdsmSearch};
use iksph::prelude::*;

fn plate() -> Specimen {
    Specimen::rectangle(Vector::ZERO, Vector::new(0.05, 0.1), 1e-3).unwrap()
}

#[test]
fn exact_search_deletes_exactly_the_capsule() {
    let f = Fissure::centred(Vector::new(0.025, 0.05), 0.015, 45f64.to_radians()).unwrap();
    let r = 1.2e-3;
    let before = plate();
    let expect: Vec<Vector> = before
        .positions()
        .iter()
        .copied()
        .filter(|p| f.distance(*p) > r)
        .collect();
    let mut s = before.clone();
    let rep = s.seed_fissures(&[f], &Pdsm::new(r)).unwrap();
    assert_eq!(s.positions(), &expect[..]);
    assert_eq!(rep.marked, before.len() - expect.len());
    assert_eq!(rep.per_fissure, vec![rep.marked]);
    // Area of the capsule (2 r L + π r²) over dx² ≈ marked.
    let area = 2.0 * r * 0.015 + std::f64::consts::PI * r * r;
    // (Lattice aliasing of a 45° band of half-width 1.2 Δx: 34 points against an area of 40.5.)
    assert!(
        (rep.marked as f64 / (area / 1e-6) - 1.0).abs() < 0.25,
        "{}",
        rep.marked
    );
}

#[test]
fn search_points_mark_a_subset_of_the_capsule() {
    let f = Fissure::centred(Vector::new(0.025, 0.05), 0.015, 30f64.to_radians()).unwrap();
    let r = 1.2e-3;
    let (mut a, mut b) = (plate(), plate());
    let exact = a.seed_fissures(&[f], &Pdsm::new(r)).unwrap().marked;
    let pts = b
        .seed_fissures(
            &[f],
            &Pdsm::new(r).with_search(PdsmSearch::SearchPoints { spacing: 0.5 * r }),
        )
        .unwrap()
        .marked;
    // Scallops of depth ≤ 0.032 r_d miss only a few particles (PHYSICS.md C7).
    assert!(
        pts <= exact && pts as f64 >= 0.9 * exact as f64,
        "{pts} vs {exact}"
    );
}

/// Search points: a base particle is deleted exactly when one of the m + 1 points
/// `a + (b − a) s/m` lies within r_d, whichever spacing and direction (the search only tries the
/// points near each particle's projection; this checks it against trying all of them).
#[test]
fn search_points_delete_exactly_the_particles_near_a_point() {
    let r = 1.2e-3;
    for (spacing, angle) in [
        (0.5, 30.0),
        (0.37, 91.0),
        (1.3, 200.0),
        (3.1, 0.0),
        (0.01, 45.0),
    ] {
        let f = Fissure::centred(Vector::new(0.025, 0.05), 0.015, f64::to_radians(angle)).unwrap();
        let spacing = spacing * r;
        let m = (f.length() / spacing).ceil().max(1.0);
        let near =
            |p: Vector| (0..=m as u64).any(|s| (p - f.a.lerp(f.b, s as f64 / m)).length() <= r);
        let before = plate();
        let expect: Vec<Vector> = before
            .positions()
            .iter()
            .copied()
            .filter(|&p| !near(p))
            .collect();
        let mut s = before.clone();
        let pdsm = Pdsm::new(r).with_search(PdsmSearch::SearchPoints { spacing });
        let rep = s.seed_fissures(&[f], &pdsm).unwrap();
        assert_eq!(
            s.positions(),
            &expect[..],
            "spacing {spacing}, angle {angle}"
        );
        assert!(rep.marked > 30);
    }
}

/// A search-point spacing a million times finer than r_d is refused (it would only cost time),
/// and a fissure far longer than the specimen costs the search points near the specimen only:
/// a 10 km fissure with 1.2 µm spacing (8·10⁹ points) through a 5 × 10 cm plate finishes.
#[test]
fn search_point_cost_is_bounded() {
    let r = 1.2e-3;
    let f = Fissure::new(Vector::new(-5e3, 0.05), Vector::new(5e3, 0.05)).unwrap();
    let fine = Pdsm::new(r).with_search(PdsmSearch::SearchPoints { spacing: 1e-7 * r });
    match plate().seed_fissures(&[f], &fine).unwrap_err() {
        Error::InvalidParameter { name, value, .. } => {
            assert_eq!(name, "pdsm_spacing");
            assert_eq!(value, 1e-7 * r);
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
    let mut s = plate();
    let long = Pdsm::new(r).with_search(PdsmSearch::SearchPoints { spacing: 1e-3 * r });
    let rep = s.seed_fissures(&[f], &long).unwrap();
    let exact = plate().seed_fissures(&[f], &Pdsm::new(r)).unwrap().marked;
    assert_eq!(rep.marked, exact);
}

#[test]
fn crossing_touching_and_networks_of_hundreds_of_segments() {
    let r = 1.2e-3;
    let mut s = plate();
    let cross = [
        Fissure::centred(Vector::new(0.025, 0.05), 0.02, 0.3).unwrap(),
        Fissure::centred(Vector::new(0.025, 0.05), 0.02, 1.8).unwrap(),
        // Touching and crossing the boundary.
        Fissure::new(Vector::new(-0.005, 0.02), Vector::new(0.01, 0.02)).unwrap(),
    ];
    let rep = s.seed_fissures(&cross, &Pdsm::new(r)).unwrap();
    assert!(rep.per_fissure.iter().all(|&c| c > 10));
    // Overlaps are counted once in `marked`.
    assert!(rep.marked < rep.per_fissure.iter().sum::<usize>());
    // 400 pseudo-random segments.
    let mut net = Vec::new();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..400 {
        let c = Vector::new(0.05 * rnd(), 0.1 * rnd());
        net.push(Fissure::centred(c, 0.002 + 0.004 * rnd(), std::f64::consts::PI * rnd()).unwrap());
    }
    let mut s = plate();
    let before = s.len();
    let rep = s.seed_fissures(&net, &Pdsm::new(0.6e-3)).unwrap();
    assert_eq!(rep.per_fissure.len(), 400);
    assert_eq!(s.len(), before - rep.marked);
}

#[test]
fn fissure_outside_the_specimen_is_an_error() {
    let mut s = plate();
    let far = Fissure::new(Vector::new(1.0, 1.0), Vector::new(1.1, 1.0)).unwrap();
    let inside = Fissure::centred(Vector::new(0.02, 0.05), 0.01, 0.0).unwrap();
    assert_eq!(
        s.seed_fissures(&[inside, far], &Pdsm::new(1e-3))
            .unwrap_err(),
        Error::FissureOutsideSpecimen { fissure: 1 }
    );
    assert!(Fissure::new(Vector::ZERO, Vector::ZERO).is_err());
    assert!(Fissure::new(Vector::ZERO, Vector::new(f64::NAN, 0.0)).is_err());
}

#[test]
fn flagged_particles_are_preexisting_and_need_a_coupling() {
    let f = Fissure::centred(Vector::new(0.025, 0.05), 0.015, 0.8).unwrap();
    let mut s = plate();
    let n = s.len();
    let rep = s
        .seed_fissures(&[f], &Pdsm::new(1.2e-3).with_action(PdsmAction::Flag))
        .unwrap();
    assert_eq!(s.len(), n);
    let flagged = s
        .failure_modes()
        .iter()
        .filter(|m| **m == FailureMode::PreExisting)
        .count();
    assert_eq!(flagged, rep.marked);
    let mat = Material::elastic(common::rock());
    /// A coupling that neither masks nor degrades: flagged particles would change nothing.
    #[derive(Copy, Clone)]
    struct Inert;
    impl iksph::coupling::Coupling for Inert {}
    let err = Simulation::builder(s.clone())
        .material(mat.clone())
        .coupling(Inert)
        .build()
        .err();
    assert_eq!(err, Some(Error::FractureNeedsCoupling { count: flagged }));
    // The default coupling degrades them.
    let default = Simulation::builder(s.clone()).material(mat.clone()).build();
    assert!(default.unwrap().failure_modes().is_some());
    let sim = Simulation::builder(s)
        .material(mat)
        .coupling(PairMask)
        .build()
        .unwrap();
    let modes = sim.failure_modes().unwrap();
    assert_eq!(
        modes
            .iter()
            .filter(|m| **m == FailureMode::PreExisting)
            .count(),
        flagged
    );
}

/// A bar pulled apart at both ends: with a zero-thickness cut across its middle the two halves
/// separate and no tension crosses the cut; without it the bar stretches as one piece.
fn pulled_bar(cut: bool) -> (f64, usize) {
    let dx = 1e-3;
    let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(0.04, 0.01), dx).unwrap();
    if cut {
        let f = Fissure::new(Vector::new(0.02, -0.001), Vector::new(0.02, 0.011)).unwrap();
        let rep = s
            .seed_fissures(&[f], &Pdsm::new(dx).with_action(PdsmAction::Cut))
            .unwrap();
        assert_eq!(rep.marked, 0);
    }
    let n = s.len();
    let pull = PrescribedVelocity::new(|_t, x: Vector| {
        if x.x < 0.003 {
            Some(Vector::new(-0.5, 0.0))
        } else if x.x > 0.037 {
            Some(Vector::new(0.5, 0.0))
        } else {
            None
        }
    });
    let mut sim = Simulation::builder(s)
        .material(Material::elastic(common::rock()))
        .coupling(PairMask)
        .effects((pull, ArtificialViscosity::new(0.5, 0.5).unwrap()))
        .build()
        .unwrap();
    sim.run_until(4e-5).unwrap();
    // Mean σ_xx of the particles near the middle.
    let mid: Vec<usize> = (0..n)
        .filter(|&i| (sim.initial_positions()[i].x - 0.02).abs() < 0.004)
        .collect();
    let sxx = mid.iter().map(|&i| sim.stress(i).xx).sum::<f64>() / mid.len() as f64;
    (sxx, n)
}

#[test]
fn a_cut_carries_no_tension() {
    let (with_cut, n1) = pulled_bar(true);
    let (without, n2) = pulled_bar(false);
    assert_eq!(n1, n2, "a cut removes no particle");
    assert!(without > 5e6, "the intact bar carries tension: {without:e}");
    assert!(
        with_cut.abs() < 0.05 * without,
        "tension across the cut: {with_cut:e} vs {without:e}"
    );
}

/// A PDSM radius so small that the cell count would overflow is handled (found by fuzzing).
#[test]
fn tiny_pdsm_radius_does_not_overflow_the_grid() {
    let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    let f = Fissure::centred(Vector::splat(0.005), 0.004, 0.3).unwrap();
    // No particle lies within 1e-300 m of the fissure: a typed error, not a panic.
    assert!(s.seed_fissures(&[f], &Pdsm::new(1e-300)).is_err());
}

/// The library's specimen builder pairs its flaws with the tip zone a scene gives the same
/// flaws (`Compression::crack_options`, `CrackOptions::for_pdsm`): the default options at the
/// paper's r_d = h, and r_d/h + 1 for a wider slot, as the scene with the same radius.
#[test]
fn a_compression_test_s_tip_zone_follows_its_pdsm_radius() {
    use iksph::{cracks::CrackOptions, paper::Compression, scene::Scene};
    let dx = 1.25e-3;
    let mut test = Compression::single_flaw(dx);
    assert_eq!(test.crack_options(), CrackOptions::default());
    test.pdsm_radius_over_h = 2.4;
    let lib = test.crack_options();
    assert!((lib.tip_over_h - 3.4).abs() < 1e-12, "{lib:?}");
    let mut s = Scene::example("single_flaw").unwrap();
    s.specimen.dx_m = dx;
    s.pdsm.radius_over_h = Some(2.4);
    let scene = s.build().unwrap().crack_options;
    assert!((scene.tip_over_h - lib.tip_over_h).abs() < 1e-12);
    assert_eq!(
        CrackOptions {
            tip_over_h: lib.tip_over_h,
            ..scene
        },
        lib
    );
}

/// `[pdsm] radius_m` fixes PDSM's radius in metres whatever Δx: specimen (1)'s scene with
/// `radius_m = 3 mm` removes the same particles as `radius_over_h = r/h` at Δx 2.5 and 1.25 mm
/// (2h and 4h there), and the crack analytics' tip zone then reaches h past the flaw's surface
/// (`tip_over_h` = r/h + 1; 2 with the default radius h, and 2 for a cut flaw, which has no
/// aperture). Both fields together, or a radius that is not positive, are refused at
/// `pdsm.radius_m`.
#[test]
fn a_pdsm_radius_in_metres_keeps_the_flaw_aperture() {
    use iksph::scene::{PdsmActionKind, Scene};
    let r = 3e-3;
    for dx in [1.25e-3, 0.625e-3] {
        let mut s = Scene::example("single_flaw").unwrap();
        s.specimen.dx_m = dx;
        let h = s.specimen.h_over_dx * dx;
        let default = s.build().unwrap();
        assert_eq!(default.crack_options.tip_over_h, 2.0);
        s.pdsm.radius_over_h = None;
        s.pdsm.radius_m = Some(r);
        let fixed = s.build().unwrap();
        s.pdsm.radius_m = None;
        s.pdsm.radius_over_h = Some(r / h);
        let scaled = s.build().unwrap();
        println!(
            "dx {dx}: {} marked with radius_m (r/h {:.2}), {} with radius_over_h, {} by default",
            fixed.pdsm_marked,
            r / h,
            scaled.pdsm_marked,
            default.pdsm_marked
        );
        assert_eq!(fixed.pdsm_marked, scaled.pdsm_marked);
        assert_eq!(
            fixed.specimen.positions(),
            scaled.specimen.positions(),
            "dx {dx}"
        );
        assert!(fixed.pdsm_marked > default.pdsm_marked);
        assert!((fixed.crack_options.tip_over_h - (r / h + 1.0)).abs() < 1e-12);
        s.pdsm.action = PdsmActionKind::Cut;
        assert_eq!(s.build().unwrap().crack_options.tip_over_h, 2.0);
    }
    for (over_h, metres) in [
        (Some(1.0), Some(r)),
        (None, Some(0.0)),
        (None, Some(f64::NAN)),
    ] {
        let mut s = Scene::example("single_flaw").unwrap();
        s.specimen.dx_m = 2.5e-3;
        s.pdsm.radius_over_h = over_h;
        s.pdsm.radius_m = metres;
        let e = s.build().unwrap_err();
        println!("{e}");
        assert_eq!(e.field, "pdsm.radius_m", "{e}");
    }
    // And from a scene file: the field parses, and the written scene keeps it.
    let mut s = Scene::example("single_flaw").unwrap();
    s.pdsm.radius_over_h = None;
    s.pdsm.radius_m = Some(r);
    let text = s.to_toml();
    assert!(text.contains("radius_m = 0.003"), "{text}");
    assert!(!text.contains("radius_over_h"), "{text}");
    assert_eq!(
        Scene::parse(&text, "pdsm.toml").unwrap().pdsm.radius_m,
        Some(r)
    );
}
