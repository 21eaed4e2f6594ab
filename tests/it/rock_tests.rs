//! Issue 17: the confining pressure, the in-situ stress and the biaxial strength envelope.

use iksph::Stress;
use iksph::boundary::{Slip, Wall};
use iksph::confinement::{Confinement, Face};
use iksph::effects::{Damping, Gravity};
use iksph::in_situ::InSitu;
use iksph::loading::LoadingOptions;
use iksph::paper::{Compression, paper_rock};
use iksph::prelude::*;
use iksph::scene::Scene;

const P: f64 = 5e6;

/// A 50 × 100 mm elastic block at Δx 2.5 mm starting in the isotropic in-plane stress −p.
fn hydrostatic_block() -> Specimen {
    let rock = paper_rock();
    let field = InSitu::uniform(-P, -P, 0.0).unwrap();
    Specimen::rectangle(Vector::ZERO, Vector::new(0.05, 0.1), 2.5e-3)
        .unwrap()
        .with_in_situ(&field, rock.poisson_ratio())
}

/// Run `scene` as `iksph run` does, into a temporary folder.
fn run_scene(scene: &Scene) -> iksph::scene::RunOutcome {
    let dir = tempfile::tempdir().unwrap();
    let text = scene.to_toml();
    let opts = iksph::scene::RunOptions::new(dir.path());
    iksph::scene::run(scene, &text, "scene.toml", &opts, &mut |_| {}).unwrap()
}

/// Largest E_kin/E_strain while stepping to `t_end`, sampled every 20 steps.
fn worst_kinetic_ratio(sim: &mut dyn SimulationView, t_end: f64) -> f64 {
    let mut worst = 0.0f64;
    while sim.time() < t_end {
        sim.run_steps(20).unwrap();
        worst = worst.max(sim.kinetic_energy() / sim.strain_energy());
    }
    worst
}

#[test]
fn confinement_holds_a_block_in_its_in_situ_stress() {
    let rock = paper_rock();
    let (lo, hi) = (Vector::ZERO, Vector::new(0.05, 0.1));
    let mut sim = Simulation::builder(hydrostatic_block())
        .material(Material::elastic(rock))
        .wall(Wall::new(lo, Vector::Y, Slip::Free))
        .wall(Wall::new(hi, -Vector::Y, Slip::Free))
        .confinement(Confinement::new(P, &[Face::Left, Face::Right]).unwrap())
        .effects((ArtificialViscosity::new(0.3, 0.3).unwrap(),))
        .build()
        .unwrap();
    sim.step().unwrap();
    // Each side carries p times its length (40 particles of 2.5 mm), normal to the face.
    for (face, f) in sim.confining_forces() {
        let expect = match face {
            Face::Left => Vector::new(P * 0.1, 0.0),
            Face::Right => Vector::new(-P * 0.1, 0.0),
            _ => unreachable!("only the sides are confined"),
        };
        assert!((f - expect).length() < 1e-9 * P * 0.1, "{face:?}: {f}");
    }
    // Issue 17: before any loading, E_kin stays below 1e-3 of the strain energy.
    let transit = 0.1 / rock.p_wave_speed();
    let worst = worst_kinetic_ratio(&mut sim, 20.0 * transit);
    assert!(worst < 1e-3, "E_kin/E_strain reached {worst:.2e}");
    // The interior holds −p; the outer column carries the boundary layer of a load on one row.
    let (mut interior, mut outer) = (0.0f64, 0.0f64);
    for (i, x) in SimulationView::positions(&sim).iter().enumerate() {
        let s = sim.stress(i);
        let err = (s.xx / -P - 1.0).abs().max((s.yy / -P - 1.0).abs());
        if x.x > 0.01 && x.x < 0.04 && x.y > 0.01 && x.y < 0.09 {
            interior = interior.max(err);
        } else if x.x < 2e-3 || x.x > 0.048 {
            outer = outer.max(err);
        }
    }
    assert!(
        interior < 0.02,
        "interior stress off by {:.2} %",
        interior * 100.0
    );
    assert!(outer < 0.2, "outer column off by {:.2} %", outer * 100.0);
}

#[test]
fn the_confining_pressure_follows_a_rotating_surface() {
    // A block in −p I, confined on all four faces, spinning as a rigid body at ω: the pressure
    // keeps it in −p I and stays normal to the faces, so the force on the left face turns by
    // ω t. With the gradient correction: the plain velocity gradient is not exact for a
    // rotation at a free surface, and a plain block spinning at 100 rad/s turns its rotation
    // into strain (ω falls to 14 rad/s in 2 ms, with or without the pressure).
    let rock = paper_rock();
    let omega = 100.0;
    let c = Vector::new(0.025, 0.05);
    let sp = hydrostatic_block().with_velocity(|x| {
        let r = x - c;
        Vector::new(-r.y, r.x) * omega
    });
    let all = [Face::Bottom, Face::Right, Face::Top, Face::Left];
    let mut sim = Simulation::builder(sp)
        .material(Material::elastic(rock))
        .gradient_correction(true)
        .confinement(Confinement::new(P, &all).unwrap())
        .effects((ArtificialViscosity::new(0.3, 0.3).unwrap(),))
        .build()
        .unwrap();
    sim.run_until(2e-3).unwrap();
    let theta = omega * sim.time();
    let forces = sim.confining_forces();
    let left = forces.iter().find(|f| f.0 == Face::Left).unwrap().1;
    let turned = left.y.atan2(left.x);
    assert!(
        (turned - theta).abs() < 0.01,
        "left-face force at {turned:.4} rad, the body turned {theta:.4} rad"
    );
    assert!((left.length() / (P * 0.1) - 1.0).abs() < 0.01, "{left}");
    let net = forces.iter().fold(Vector::ZERO, |a, f| a + f.1);
    assert!(net.length() < 1e-3 * P * 0.1, "net confining force {net}");
    // The interior still carries −p in both directions.
    let mid = (0..sim.len())
        .min_by(|&a, &b| {
            let pa = (SimulationView::positions(&sim)[a] - c).length();
            let pb = (SimulationView::positions(&sim)[b] - c).length();
            pa.total_cmp(&pb)
        })
        .unwrap();
    let s = sim.stress(mid);
    assert!(
        (s.xx / -P - 1.0).abs() < 0.05 && (s.yy / -P - 1.0).abs() < 0.05,
        "{s:?}"
    );
}

#[test]
fn a_lithostatic_field_under_gravity_and_rollers_starts_in_equilibrium() {
    // 40 particles across the height: the start-up transient (the discrete equilibrium at the
    // free top surface and the corners is not the continuum's) peaks at 0.26 transits with
    // E_kin/E_strain = 1.2e-3 at 20 particles and 2.6e-4 at 40 (K0 = 0.5).
    let rock = paper_rock();
    let (w, h, g) = (20.0, 10.0, 9.81);
    for k0 in [0.5, 2.0] {
        let field = InSitu::lithostatic(rock.density(), g, h, k0).unwrap();
        let sp = Specimen::rectangle(Vector::ZERO, Vector::new(w, h), 0.25)
            .unwrap()
            .with_in_situ(&field, rock.poisson_ratio());
        let mut sim = Simulation::builder(sp)
            .material(Material::elastic(rock))
            .wall(Wall::new(Vector::ZERO, Vector::Y, Slip::Free))
            .wall(Wall::new(Vector::ZERO, Vector::X, Slip::Free))
            .wall(Wall::new(Vector::new(w, 0.0), -Vector::X, Slip::Free))
            .effects((
                ArtificialViscosity::new(0.3, 0.3).unwrap(),
                Gravity::new(Vector::new(0.0, -g)).unwrap(),
            ))
            .build()
            .unwrap();
        let worst = worst_kinetic_ratio(&mut sim, 20.0 * h / rock.p_wave_speed());
        assert!(
            worst < 1e-3,
            "K0 = {k0}: E_kin/E_strain reached {worst:.2e}"
        );
        // Rows 2.5–7.5 m deep in the middle 10 m: each particle against −ρ g (h − y), then
        // the mean and the largest row-to-row spread.
        let (mut sum_yy, mut sum_xx, mut n, mut worst) = (0.0, 0.0, 0.0, 0.0f64);
        for (k, x) in SimulationView::positions(&sim).iter().enumerate() {
            if (x.x - 10.0).abs() < 5.0 && (x.y - 5.0).abs() < 2.5 {
                let expect = -rock.density() * g * (h - x.y);
                let s: Stress = sim.stress(k);
                sum_yy += s.yy / expect;
                sum_xx += s.xx / (k0 * expect);
                n += 1.0;
                worst = worst.max((s.yy / expect - 1.0).abs());
            }
        }
        // Measured: means within 0.16 %; single particles ±6 % (an alternation from row to
        // row, SPH's zero-energy mode, excited by the start-up transient).
        assert!(
            worst < 0.1,
            "K0 = {k0}: a particle off by {:.1} %",
            worst * 100.0
        );
        assert!(
            (sum_yy / n - 1.0).abs() < 0.01,
            "K0 = {k0}: mean σ_yy/ρgd {}",
            sum_yy / n
        );
        assert!(
            (sum_xx / n - 1.0).abs() < 0.01,
            "K0 = {k0}: mean σ_xx/K0ρgd {}",
            sum_xx / n
        );
    }
}

#[test]
fn biaxial_peaks_follow_the_mohr_coulomb_line() {
    // Coarse (Δx 2.5 mm, 800 particles): the envelope's intercept and slope. At the default
    // 1.25 mm the four peaks lie within 2.8 % of the line (docs/rock-tests.md).
    let opts = LoadingOptions {
        snapshots: false,
        max_strain: 1e-2,
        ..LoadingOptions::default()
    };
    let mut peaks = Vec::new();
    for s3 in [0.0, 10e6] {
        let test = Compression::biaxial(2.5e-3, s3);
        let (mut sim, _) = test.build().unwrap();
        let rec = test.run(&mut sim, &opts, &mut |_| {}).unwrap();
        let peak = rec.peak_sample().stress;
        let mc = test.strength.confined_strength(s3);
        assert!(
            (peak / mc - 1.0).abs() < 0.06,
            "σ3 = {s3}: peak {peak} against {mc}"
        );
        // Homogeneous and confined: it fails in shear, and only at the peak.
        let first = rec.first_failure.expect("it fails");
        assert_eq!(first.mode, FailureMode::Shear);
        peaks.push(peak);
    }
    let slope = (peaks[1] - peaks[0]) / 10e6;
    let n = Compression::intact(2.5e-3).strength.confined_strength(1.0)
        - Compression::intact(2.5e-3)
            .strength
            .uniaxial_compressive_strength();
    assert!(
        (slope / n - 1.0).abs() < 0.05,
        "slope {slope:.3} against tan²(45° + φ/2) = {n:.3}"
    );
}

#[test]
fn the_biaxial_scene_starts_in_its_in_situ_stress() {
    // `Scene::biaxial` is the shipped scene at its defaults, and the uniaxial test at σ3 = 0.
    assert_eq!(Some(Scene::biaxial(1.25e-3, P)), Scene::example("biaxial"));
    let uniaxial = Scene::biaxial(1.25e-3, 0.0);
    assert!(uniaxial.confinement.is_none() && uniaxial.in_situ.is_none());
    assert_eq!(uniaxial.stop.max_strain, Some(2e-3));
    assert!(
        Scene::biaxial(1.25e-3, 10e6)
            .description
            .contains("10 MPa confinement")
    );
    let mut s = Scene::example("biaxial").unwrap();
    s.specimen.dx_m = 2.5e-3;
    // Every particle starts at −σ3 in plane, ν(σ_xx + σ_yy) out of plane.
    let st = Scene::example("biaxial")
        .unwrap()
        .confinement
        .unwrap()
        .pressure_pa;
    assert_eq!(st, Some(P));
    let nu = paper_rock().poisson_ratio();
    let sim = s.simulation().unwrap();
    for i in 0..sim.len() {
        let s = sim.stress(i);
        assert!(
            (s.xx + P).abs() < 1e-6 * P && (s.yy + P).abs() < 1e-6 * P,
            "{s:?}"
        );
        assert!((s.zz + 2.0 * nu * P).abs() < 1e-6 * P, "{s:?}");
    }
}

/// A change to a scene.
type Edit<'a> = &'a dyn Fn(&mut Scene);

#[test]
fn confinement_and_in_situ_fields_are_checked_by_name() {
    let base = Scene::example("biaxial").unwrap();
    let err = |f: &dyn Fn(&mut Scene)| {
        let mut s = base.clone();
        s.specimen.dx_m = 2.5e-3;
        f(&mut s);
        s.build().err().map(|e| e.to_string()).unwrap_or_default()
    };
    let cases: [(Edit, &str); 8] = [
        (
            &|s| s.confinement.as_mut().unwrap().pressure_pa = Some(-1.0),
            "confinement.pressure_pa",
        ),
        (
            &|s| s.confinement.as_mut().unwrap().ramp_s = Some(f64::NAN),
            "confinement.ramp_s",
        ),
        (
            &|s| s.confinement.as_mut().unwrap().faces = vec![],
            "confinement.faces",
        ),
        (
            &|s| s.confinement.as_mut().unwrap().faces = vec![Face::Left, Face::Left],
            "confinement.faces[1]",
        ),
        (
            &|s| s.confinement.as_mut().unwrap().faces = vec![Face::Top],
            "confinement.faces[0]",
        ),
        (
            &|s| s.in_situ.as_mut().unwrap().k0 = Some(0.5),
            "in_situ.stress_xx_pa",
        ),
        (
            &|s| {
                s.in_situ = Some(iksph::scene::InSituSpec {
                    k0: Some(0.5),
                    ..Default::default()
                })
            },
            "in_situ.k0",
        ),
        (
            &|s| s.in_situ.as_mut().unwrap().stress_xy_pa = Some(f64::INFINITY),
            "in_situ.stress_xy_pa",
        ),
    ];
    for (k, (f, field)) in cases.iter().enumerate() {
        let e = err(f);
        assert!(e.contains(field), "case {k}: expected {field} in {e:?}");
    }
    // The messages say what is wrong.
    assert!(err(&|s| s.confinement.as_mut().unwrap().faces = vec![Face::Top]).contains("platen"));
    let mut s = base.clone();
    s.in_situ = Some(Default::default());
    assert!(s.build().unwrap_err().to_string().contains("stress_xx_pa"));
}

#[test]
fn openings_remove_what_lies_inside_them() {
    use iksph::opening::Opening;
    let dx = 0.05;
    let block =
        || Specimen::rectangle(Vector::new(-5.0, -5.0), Vector::new(10.0, 10.0), dx).unwrap();
    let (r, hw) = (2.0, 1.5);
    let pi = std::f64::consts::PI;
    for (opening, area) in [
        (Opening::circle(Vector::ZERO, r).unwrap(), pi * r * r),
        (
            Opening::ellipse(Vector::ZERO, 3.0, 1.0, 0.3).unwrap(),
            pi * 3.0,
        ),
        (
            Opening::polygon(&[
                Vector::new(-1.0, -1.0),
                Vector::new(2.0, -1.0),
                Vector::new(2.0, 1.0),
                Vector::new(-1.0, 1.0),
            ])
            .unwrap(),
            6.0,
        ),
        // Half a disc over a 2r × wall_height box.
        (
            Opening::horseshoe(Vector::ZERO, r, hw).unwrap(),
            0.5 * pi * r * r + 2.0 * r * hw,
        ),
    ] {
        let mut s = block();
        let removed = s.excavate(&opening).unwrap() as f64 * dx * dx;
        assert!(
            (removed / area - 1.0).abs() < 0.02,
            "{opening:?}: {removed} against {area}"
        );
        assert!(s.positions().iter().all(|&x| !opening.contains(x)));
    }
    // Bad shapes and an opening that takes everything are refused by name.
    assert!(
        Opening::circle(Vector::ZERO, 0.0)
            .unwrap_err()
            .to_string()
            .contains("radius")
    );
    assert!(
        Opening::ellipse(Vector::ZERO, 1.0, -1.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("semi_axis")
    );
    assert!(
        Opening::horseshoe(Vector::ZERO, 1.0, -1.0)
            .unwrap_err()
            .to_string()
            .contains("wall_height")
    );
    assert!(Opening::polygon(&[Vector::ZERO, Vector::X]).is_err());
    let e = block()
        .excavate(&Opening::circle(Vector::ZERO, 100.0).unwrap())
        .unwrap_err();
    assert!(e.to_string().contains("opening"), "{e}");
}

#[test]
fn scene_openings_and_damping_are_checked_by_name() {
    use iksph::scene::{OpeningShape, OpeningSpec};
    let mut base = Scene::example("biaxial").unwrap();
    base.specimen.dx_m = 2.5e-3;
    let circle = OpeningSpec {
        shape: OpeningShape::Circle,
        centre_m: Some([0.025, 0.05]),
        radius_m: Some(0.01),
        semi_axes_m: None,
        angle_deg: None,
        vertices_m: None,
        wall_height_m: None,
        excavate_at_s: None,
        relaxation_s: None,
    };
    let mut s = base.clone();
    s.openings = vec![circle.clone()];
    let whole = base.build().unwrap().specimen.len();
    let cut = s.build().unwrap().specimen.len();
    let removed = (whole - cut) as f64 * 2.5e-3 * 2.5e-3;
    let area = std::f64::consts::PI * 1e-4;
    assert!(
        (removed / area - 1.0).abs() < 0.1,
        "{removed} against {area}"
    );
    // The TOML round trip is exact.
    assert_eq!(Scene::parse(&s.to_toml(), "x").unwrap(), s);
    let err = |o: OpeningSpec| {
        let mut s = base.clone();
        s.openings = vec![circle.clone(), o];
        s.build().unwrap_err().to_string()
    };
    let e = err(OpeningSpec {
        radius_m: None,
        ..circle.clone()
    });
    assert!(
        e.contains("openings[1].radius_m") && e.contains("required"),
        "{e}"
    );
    let e = err(OpeningSpec {
        vertices_m: Some(vec![[0.0, 0.0]]),
        ..circle.clone()
    });
    assert!(
        e.contains("openings[1].vertices_m") && e.contains("not used"),
        "{e}"
    );
    let e = err(OpeningSpec {
        radius_m: Some(1.0),
        ..circle.clone()
    });
    assert!(
        e.contains("openings[1]") && e.contains("every particle"),
        "{e}"
    );
    let e = err(OpeningSpec {
        shape: OpeningShape::Ellipse,
        radius_m: None,
        semi_axes_m: Some([0.01, 0.0]),
        ..circle.clone()
    });
    assert!(e.contains("openings[1]") && e.contains("semi_axis"), "{e}");
    let mut s = base.clone();
    s.effects.damping_per_s = Some(-1.0);
    assert!(
        s.build()
            .unwrap_err()
            .to_string()
            .contains("effects.damping_per_s")
    );
    // `iksph check` says when the run is damped (a damped run is not a dynamic one).
    let listed = |s: &Scene| s.plan().unwrap().effects.contains(&"velocity damping");
    s.effects.damping_per_s = Some(1e4);
    assert!(listed(&s));
    s.effects.damping_per_s = None;
    assert!(!listed(&s));
}

#[test]
fn hold_in_situ_keeps_an_anisotropic_field() {
    // K0 = 0.5 on all four faces: the traction of the in-situ stress holds it.
    let mut s = Scene::example("biaxial").unwrap();
    s.specimen.dx_m = 2.5e-3;
    s.platens = None;
    s.failure = Default::default();
    s.effects.crack_contact = None;
    let f = s.in_situ.as_mut().unwrap();
    f.stress_xx_pa = Some(-0.5 * P);
    f.stress_yy_pa = Some(-P);
    s.confinement = Some(iksph::scene::ConfinementSpec {
        pressure_pa: None,
        hold_in_situ: true,
        faces: vec![Face::Bottom, Face::Right, Face::Top, Face::Left],
        ramp_s: None,
    });
    s.stop = Default::default();
    s.time.end_time_s = Some(20.0 * 0.1 / paper_rock().p_wave_speed());
    let mut sim = s.simulation().unwrap();
    let worst = worst_kinetic_ratio(sim.as_mut(), 20.0 * 0.1 / paper_rock().p_wave_speed());
    assert!(worst < 1e-3, "E_kin/E_strain reached {worst:.2e}");
    let forces = sim.confining_forces();
    let get = |face: Face| forces.iter().find(|f| f.0 == face).unwrap().1;
    assert!(
        (get(Face::Left).x / (0.5 * P * 0.1) - 1.0).abs() < 1e-3,
        "{forces:?}"
    );
    assert!(
        (get(Face::Bottom).y / (P * 0.05) - 1.0).abs() < 1e-3,
        "{forces:?}"
    );
    // Both together are refused, and holding needs a uniform field.
    s.confinement.as_mut().unwrap().pressure_pa = Some(P);
    assert!(s.build().unwrap_err().to_string().contains("not both"));
    s.confinement.as_mut().unwrap().pressure_pa = None;
    s.in_situ = None;
    assert!(
        s.build()
            .unwrap_err()
            .to_string()
            .contains("confinement.hold_in_situ")
    );
}

#[test]
fn an_opening_cut_in_an_in_situ_field_settles_near_kirsch() {
    // The parts together (in-situ stress, its traction on the faces, an opening, damping): a
    // hole of 10 particles across the radius in a block 6 radii wide on each side. Measured:
    // K0 = 0.5 wall −9.45 %, crown −30.7 %; at 20 particles across the radius +0.54 % and
    // −17.1 % (docs/rock-tests.md). K0 = 2 is the same problem turned by 90° and doubled, so
    // its wall and crown errors are K0 = 0.5's crown and wall.
    use iksph::accuracy::{Hole, HolePacking};
    let half = Hole::new(10.0, 0.5, HolePacking::Lattice)
        .run_in_situ(6.0)
        .unwrap();
    let two = Hole::new(10.0, 2.0, HolePacking::Lattice)
        .run_in_situ(6.0)
        .unwrap();
    for o in [&half, &two] {
        assert!(
            o.kinetic_ratio < 1e-8,
            "not static: {:.1e}",
            o.kinetic_ratio
        );
    }
    // The largest concentration, −2.5 S at the side wall for K0 = 0.5.
    assert!(half.wall_error.abs() < 0.15, "{half:?}");
    assert!(
        (half.wall_error - two.crown_error).abs() < 2e-3,
        "{half:?} {two:?}"
    );
    assert!(
        (half.crown_error - two.wall_error).abs() < 2e-3,
        "{half:?} {two:?}"
    );
}

/// The plane-strain modulus the elastic_compression scene measures at Δx 1.25 mm with
/// `regions` (the slope of σ against ε over the run).
fn layered_modulus(regions: Vec<iksph::scene::RegionSpec>) -> f64 {
    let mut s = Scene::example("elastic_compression").unwrap();
    s.specimen.dx_m = 1.25e-3;
    s.regions = regions;
    s.output.vtk = false;
    s.output.png = false;
    s.output.frame_every_steps = 0;
    let out = run_scene(&s);
    let pts: Vec<(f64, f64)> = out
        .record
        .samples
        .iter()
        .filter(|p| p.strain > 1e-4)
        .map(|p| (p.strain, p.stress))
        .collect();
    iksph::loading::least_squares_slope(&pts)
}

#[test]
fn layers_give_the_series_and_parallel_stiffness() {
    // A 25 × 50 mm block whose upper half (series: stacked across the load) or right half
    // (parallel: side by side along it) has twice the Young's modulus, same ν. Against the
    // homogeneous block's measured modulus E1': series 1/(½/E1' + ½/(2E1')) = 4/3 E1',
    // parallel ½E1' + ½·2E1' = 3/2 E1'.
    use iksph::scene::RegionSpec;
    let e2 = 2.0 * paper_rock().youngs_modulus();
    let homogeneous = layered_modulus(vec![]);
    let series = layered_modulus(vec![RegionSpec {
        layer_y_m: Some([0.025, 1.0]),
        youngs_modulus_pa: Some(e2),
        ..Default::default()
    }]);
    let parallel = layered_modulus(vec![RegionSpec {
        vertices_m: Some(vec![[0.0125, -1.0], [1.0, -1.0], [1.0, 1.0], [0.0125, 1.0]]),
        youngs_modulus_pa: Some(e2),
        ..Default::default()
    }]);
    let (rs, rp) = (series / homogeneous, parallel / homogeneous);
    assert!(
        (rs / (4.0 / 3.0) - 1.0).abs() < 0.03,
        "series {rs:.4} against 4/3"
    );
    assert!(
        (rp / 1.5 - 1.0).abs() < 0.03,
        "parallel {rp:.4} against 3/2"
    );
}

#[test]
fn region_fields_are_checked_by_name() {
    use iksph::scene::RegionSpec;
    let mut base = Scene::example("single_flaw").unwrap();
    base.specimen.dx_m = 2.5e-3;
    let err = |r: RegionSpec| {
        let mut s = base.clone();
        s.regions = vec![r];
        s.build().unwrap_err().to_string()
    };
    let layer = Some([0.0, 0.01]);
    let e = err(RegionSpec {
        layer_y_m: layer,
        poisson_ratio: Some(0.7),
        ..Default::default()
    });
    assert!(e.contains("regions[0].poisson_ratio"), "{e}");
    let e = err(RegionSpec {
        layer_y_m: layer,
        friction_angle_deg: Some(95.0),
        ..Default::default()
    });
    assert!(e.contains("regions[0].friction_angle_deg"), "{e}");
    // A softer region has its own crack band, with its own E: the scene's G_f of 5 J/m² would
    // snap back there (σ_t² h_b / (2E) = 4e12 · 5e-3 / 2e9 = 10 J/m² at Δx 2.5 mm), so it is
    // refused at the region's G_f, which then builds.
    let soft = RegionSpec {
        layer_y_m: layer,
        youngs_modulus_pa: Some(1e9),
        ..Default::default()
    };
    let e = err(soft.clone());
    assert!(
        e.contains("regions[0].fracture_energy_j_m2") && e.contains("snap back"),
        "{e}"
    );
    let mut s = base.clone();
    s.regions = vec![RegionSpec {
        fracture_energy_j_m2: Some(50.0),
        ..soft.clone()
    }];
    let bands = s.build().unwrap().crack_bands;
    assert_eq!(bands.len(), 2);
    let (rock, seam) = (bands[0].unwrap(), bands[1].unwrap());
    assert_eq!((rock.fracture_energy(), rock.youngs_modulus()), (5.0, 17e9));
    assert_eq!((seam.fracture_energy(), seam.youngs_modulus()), (50.0, 1e9));
    assert!(
        s.plan().unwrap().effects.contains(&"crack band"),
        "a region's band is listed"
    );
    // Without a failure criterion a region's G_f has nothing to soften.
    let mut s = Scene::example("elastic_compression").unwrap();
    s.regions = vec![RegionSpec {
        layer_y_m: Some([0.0, 0.01]),
        fracture_energy_j_m2: Some(5.0),
        ..Default::default()
    }];
    let e = s.build().unwrap_err().to_string();
    assert!(
        e.contains("regions[0].fracture_energy_j_m2") && e.contains("criterion"),
        "{e}"
    );
    let e = err(RegionSpec {
        layer_y_m: Some([0.02, 0.01]),
        ..Default::default()
    });
    assert!(e.contains("regions[0].layer_y_m"), "{e}");
    let e = err(RegionSpec::default());
    assert!(e.contains("regions[0]") && e.contains("exactly one"), "{e}");
    let e = err(RegionSpec {
        layer_y_m: Some([5.0, 6.0]),
        ..Default::default()
    });
    assert!(e.contains("no particle"), "{e}");
    // A weak layer: its particles get material 1 with their own strength, in every output.
    let mut s = base.clone();
    s.regions = vec![RegionSpec {
        layer_y_m: Some([0.04, 0.06]),
        cohesion_pa: Some(1e6),
        tensile_strength_pa: Some(0.5e6),
        ..Default::default()
    }];
    let built = s.build().unwrap();
    assert_eq!(built.materials.len(), 1);
    assert!((built.materials[0].2.unwrap().tensile_strength() - 0.5e6).abs() < 1e-9);
    let sim = s.simulation().unwrap();
    for (x, &m) in SimulationView::positions(sim.as_ref())
        .iter()
        .zip(sim.material_ids())
    {
        assert_eq!(m == 1, x.y >= 0.04 && x.y < 0.06, "{x}");
    }
    assert_eq!(Scene::parse(&s.to_toml(), "x").unwrap(), s);
}

#[test]
fn stacked_bodies_are_the_layered_block() {
    // The elastic block of the series test, its stiff upper half once a layer region and once
    // a second body on top: the same particles (to the rounding of 0.025 + 0.5 Δx against
    // 10.5 Δx), material ids, nominal size and curve.
    use iksph::scene::{BodySpec, RegionSpec, Shape};
    let e2 = 2.0 * paper_rock().youngs_modulus();
    let mut layered = Scene::example("elastic_compression").unwrap();
    layered.specimen.dx_m = 2.5e-3;
    layered.time.max_steps = 400;
    let mut stacked = layered.clone();
    layered.regions = vec![RegionSpec {
        layer_y_m: Some([0.025, 1.0]),
        youngs_modulus_pa: Some(e2),
        ..Default::default()
    }];
    stacked.specimen.height_m = Some(0.025);
    stacked.bodies = vec![BodySpec {
        shape: Shape::Rectangle,
        width_m: Some(0.025),
        height_m: Some(0.025),
        offset_m: Some([0.0, 0.025]),
        youngs_modulus_pa: Some(e2),
        ..Default::default()
    }];
    let (a, b) = (layered.build().unwrap(), stacked.build().unwrap());
    assert_eq!(a.specimen.len(), b.specimen.len());
    for (p, q) in a.specimen.positions().iter().zip(b.specimen.positions()) {
        assert!((*p - *q).length() < 1e-15, "{p} against {q}");
    }
    assert_eq!(a.specimen.material_ids(), b.specimen.material_ids());
    assert_eq!(
        b.specimen
            .material_ids()
            .iter()
            .filter(|&&m| m == 1)
            .count(),
        100
    );
    assert_eq!(a.size, b.size);
    assert_eq!(b.materials.len(), 1);
    assert_eq!(b.materials[0].0.youngs_modulus(), e2);
    let (ra, rb) = (run_scene(&layered), run_scene(&stacked));
    assert_eq!(ra.record.samples.len(), rb.record.samples.len());
    for (x, y) in ra.record.samples.iter().zip(&rb.record.samples) {
        assert!((x.strain - y.strain).abs() <= 1e-12 * x.strain.abs().max(1e-12));
        assert!((x.stress - y.stress).abs() <= 1e-9 * x.stress.abs().max(1.0));
    }
    assert!(rb.record.samples.last().unwrap().stress > 0.0);
    let plan = stacked.plan().unwrap();
    assert_eq!(plan.bodies, 2);
    assert!(plan.to_string().contains("in 2 bodies"), "{plan}");
}

#[test]
fn the_rubber_rings_scene_is_the_library_case() {
    // `iksph new rubber_rings` at Δx 2 mm against `peers::colliding_rings` with the same
    // numerics: the same particles and velocities, one material per ring, and the same
    // energies after 300 steps of the impact (to the rounding of another summation order).
    use iksph::effects::{ArtificialStress, ArtificialViscosity, Xsph};
    let dx = 2e-3;
    let mut scene = Scene::example("rubber_rings").unwrap();
    scene.specimen.dx_m = dx;
    let built = scene.build().unwrap();
    let lib = iksph::peers::colliding_rings(dx).unwrap();
    assert_eq!(built.specimen.len(), lib.len());
    let key = |p: &Vector| {
        (
            (p.x / dx * 2.0).round() as i64,
            (p.y / dx * 2.0).round() as i64,
        )
    };
    let mut a: Vec<_> = built.specimen.positions().iter().map(key).collect();
    let mut b: Vec<_> = lib.positions().iter().map(key).collect();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "the same lattice points");
    let sp = &built.specimen;
    for ((p, v), &m) in sp
        .positions()
        .iter()
        .zip(sp.velocities())
        .zip(sp.material_ids())
    {
        assert_eq!(m, u16::from(p.x > 0.0), "the right ring is material 1");
        assert_eq!(v.x, if p.x > 0.0 { -237.9 } else { 237.9 });
    }
    let rubber = iksph::peers::ring_rubber();
    let mut lib_sim = Simulation::builder(lib)
        .material(Material::elastic(rubber).with_eos(iksph::eos::Linear::from_elastic(&rubber)))
        .smoothing_ratio(1.5)
        .effects((
            ArtificialViscosity::new(1.0, 1.0).unwrap(),
            ArtificialStress::new(0.3, 4).unwrap(),
            Xsph::new(0.5).unwrap(),
        ))
        .build()
        .unwrap();
    let mut sim = Scene::simulation_of(&built).unwrap();
    let ke0 = sim.kinetic_energy();
    assert!((ke0 / lib_sim.kinetic_energy() - 1.0).abs() < 1e-12);
    sim.run_steps(300).unwrap();
    lib_sim.run_steps(300).unwrap();
    assert!((sim.time() / lib_sim.time() - 1.0).abs() < 1e-9);
    let (ke, se) = (sim.kinetic_energy(), sim.strain_energy());
    assert!(
        ke < 0.9 * ke0,
        "the rings have met: E_kin {ke:e} of {ke0:e}"
    );
    assert!((ke / lib_sim.kinetic_energy() - 1.0).abs() < 1e-6);
    assert!((se / lib_sim.strain_energy() - 1.0).abs() < 1e-6);
}

#[test]
fn body_fields_are_checked_by_name() {
    use iksph::scene::{BodySpec, Shape};
    let mut base = Scene::example("rubber_rings").unwrap();
    base.specimen.dx_m = 2e-3;
    let ring = base.bodies[0].clone();
    let err = |b: BodySpec| {
        let mut s = base.clone();
        s.bodies = vec![b];
        s.build().unwrap_err().to_string()
    };
    let cases = [
        (
            BodySpec {
                offset_m: Some([0.02, 0.0]),
                ..ring.clone()
            },
            "bodies[0]",
            "overlaps specimen",
        ),
        (
            BodySpec {
                inner_diameter_m: Some(0.09),
                ..ring.clone()
            },
            "bodies[0].inner_diameter_m",
            "below diameter_m",
        ),
        (
            BodySpec {
                shape: Shape::Rectangle,
                width_m: Some(0.01),
                height_m: Some(0.01),
                diameter_m: None,
                ..ring.clone()
            },
            "bodies[0].inner_diameter_m",
            "not used",
        ),
        (
            BodySpec {
                velocity_m_s: Some([f64::NAN, 0.0]),
                ..ring.clone()
            },
            "bodies[0].velocity_m_s",
            "finite",
        ),
        (
            BodySpec {
                poisson_ratio: Some(0.7),
                ..ring.clone()
            },
            "bodies[0].poisson_ratio",
            "",
        ),
        (
            BodySpec {
                tensile_strength_pa: Some(1e6),
                ..ring.clone()
            },
            "bodies[0].tensile_strength_pa",
            "without a failure criterion",
        ),
        (
            BodySpec {
                fracture_energy_j_m2: Some(5.0),
                ..ring.clone()
            },
            "bodies[0].fracture_energy_j_m2",
            "criterion",
        ),
    ];
    for (body, field, why) in cases {
        let e = err(body);
        assert!(e.contains(field) && e.contains(why), "{field}: {e}");
    }
    // The memory check counts every body: at 80 MB one ring of the default 0.5 mm fits
    // (2.56e4 lattice points, ≈ 51 MB estimated against 80 % of 80 MB), two do not.
    let rings = Scene::example("rubber_rings").unwrap();
    let e = Scene::parse_within(&rings.to_toml(), "rings.toml", 80e6)
        .unwrap_err()
        .to_string();
    assert!(e.contains("specimen.dx_m") && e.contains("5.12e4"), "{e}");
    let mut one = rings.clone();
    one.bodies.clear();
    Scene::parse_within(&one.to_toml(), "ring.toml", 80e6).unwrap();
    // The specimen's own ring fields are named there.
    let mut s = base.clone();
    s.specimen.inner_diameter_m = Some(0.0);
    let e = s.build().unwrap_err().to_string();
    assert!(e.contains("specimen.inner_diameter_m"), "{e}");
    // A body with its own strength in a scene with a criterion builds, as material 1.
    let mut s = Scene::example("single_flaw").unwrap();
    s.specimen.dx_m = 2.5e-3;
    s.bodies = vec![BodySpec {
        shape: Shape::Disc,
        diameter_m: Some(0.02),
        offset_m: Some([0.1, 0.05]),
        tensile_strength_pa: Some(1e6),
        ..Default::default()
    }];
    let built = s.build().unwrap();
    assert_eq!(built.materials[0].2.unwrap().tensile_strength(), 1e6);
    assert_eq!(built.crack_bands.len(), 2, "the body has its own band");
    // A body four times as stiff sets the time step: c_P twice the rock's, half the step.
    let plain = s.plan().unwrap();
    s.bodies[0].youngs_modulus_pa = Some(4.0 * paper_rock().youngs_modulus());
    let stiff = s.plan().unwrap();
    assert!((stiff.p_wave_speed_m_s / plain.p_wave_speed_m_s - 2.0).abs() < 1e-12);
    assert!((plain.time_step_s / stiff.time_step_s - 2.0).abs() < 1e-12);
}

#[test]
fn a_brazilian_disc_fails_along_a_weak_seam_near_its_loaded_diameter() {
    // Issue 17: a seam 3 mm wide through the centre at 10° from the loaded diameter, with a
    // sixth of the rock's cohesion and a quarter of its tensile strength (Δx 1 mm; the intact
    // disc carries 165.9 kN/m here, its crack on the diameter). Measured: 42.0 kN/m, every
    // failure on the seam (docs/rock-tests.md).
    use iksph::scene::RegionSpec;
    let beta = 10f64.to_radians();
    let (d, n) = (
        Vector::new(beta.sin(), beta.cos()),
        Vector::new(beta.cos(), -beta.sin()),
    );
    let corners: Vec<Vector> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(a, b)| d * (0.03 * a) + n * (1.5e-3 * b))
        .collect();
    let mut s = Scene::example("brazilian_disc").unwrap();
    s.specimen.dx_m = 1e-3;
    s.output.vtk = false;
    s.output.png = false;
    s.output.frame_every_steps = 0;
    s.regions = vec![RegionSpec {
        vertices_m: Some(corners.iter().map(|c| [c.x, c.y]).collect()),
        cohesion_pa: Some(1e6),
        tensile_strength_pa: Some(0.5e6),
        ..Default::default()
    }];
    let out = run_scene(&s);
    let peak = out.record.peak_sample().stress;
    assert!(
        peak < 0.5 * 165.9e3,
        "peak {peak} N/m: the seam does not weaken the disc"
    );
    let f = out.failures.unwrap();
    let failed: Vec<Vector> = f
        .positions
        .iter()
        .zip(&f.modes)
        .filter(|(_, m)| m.is_failed())
        .map(|(x, _)| *x)
        .collect();
    assert!(failed.len() >= 5, "{} failed", failed.len());
    let on_seam = failed
        .iter()
        .filter(|&&x| iksph::specimen::point_in_polygon(x, &corners))
        .count();
    assert!(
        on_seam as f64 >= 0.8 * failed.len() as f64,
        "{on_seam} of {} failures on the seam",
        failed.len()
    );
}

/// The builder of the elastic block of the excavation tests, with damping.
type Block =
    iksph::Builder<CubicSpline, MieGruneisen, NoFailure, CellList, DefaultCoupling, (Damping,)>;
/// Its simulation.
type BlockSim =
    Simulation<CubicSpline, MieGruneisen, NoFailure, CellList, DefaultCoupling, (Damping,)>;

/// A 40 × 40 Δx elastic block on four rollers in σ_xx = −4, σ_yy = −2 MPa, Δx 5 cm, with a
/// hole of radius 10 Δx handled by `hole` (identity: intact), damped at c/L, stepped to `t_end`
/// (in transits L/c).
fn block_with(hole: impl FnOnce(Block) -> Block, t_end: f64) -> BlockSim {
    let rock = Elastic::new(2650.0, 60e9, 0.25).unwrap();
    let (dx, l) = (0.05, 1.0);
    let sp = Specimen::rectangle(Vector::splat(-l), Vector::splat(2.0 * l), dx)
        .unwrap()
        .with_in_situ(
            &InSitu::uniform(-4e6, -2e6, 0.0).unwrap(),
            rock.poisson_ratio(),
        );
    let (lo, hi) = sp.bounds();
    let c = rock.p_wave_speed();
    let mut b = Simulation::builder(sp)
        .material(Material::elastic(rock))
        .effects((Damping::new(c / l).unwrap(),));
    for face in [Face::Bottom, Face::Left, Face::Right, Face::Top] {
        b = b.wall(Wall::roller(face, lo, hi));
    }
    let mut sim = hole(b).build().unwrap();
    sim.run_until(t_end * l / c).unwrap();
    sim
}

fn hole() -> iksph::opening::Opening {
    iksph::opening::Opening::circle(Vector::ZERO, 0.5).unwrap()
}

#[test]
fn a_supported_opening_holds_the_in_situ_stress_until_it_is_excavated() {
    use iksph::opening::Excavation;
    let transit = 2.0 / Elastic::new(2650.0, 60e9, 0.25).unwrap().p_wave_speed();
    let worst = |hole: &mut dyn FnMut(Block) -> Block| {
        let mut sim = block_with(hole, 0.0);
        worst_kinetic_ratio(&mut sim, 2.0 * transit)
    };
    let intact = worst(&mut |b| b);
    let supported = worst(&mut |b| b.excavation(Excavation::new(hole(), 1.0).unwrap()));
    let free = worst(&mut |b| b.excavation(Excavation::new(hole(), 0.0).unwrap()));
    // The support is the core's own pair force: the block with a supported hole stays as
    // still as the intact block (the rollers' corners set both), and far below the same hole
    // left free.
    println!("intact {intact:.2e}, supported {supported:.2e}, free {free:.2e}");
    // At the first step the rock around the supported hole moves exactly as in the intact
    // block: the support is the core's pair force in the initial state.
    let first = |hole: Option<f64>| {
        let mut sim = block_with(
            |b| match hole {
                Some(t) => b.excavation(Excavation::new(self::hole(), t).unwrap()),
                None => b,
            },
            0.0,
        );
        sim.run_steps(1).unwrap();
        let x0 = sim.initial_positions().to_vec();
        let v = sim.velocities().to_vec();
        (x0, v)
    };
    let (xi, vi) = first(None);
    let (xs, vs) = first(Some(1.0));
    let (_, vf) = first(Some(0.0));
    let near = |x: Vector| x.length() > 0.5 && x.length() < 0.5 + 0.15;
    let (mut worst_s, mut worst_f, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for (i, &x) in xi.iter().enumerate() {
        if near(x) {
            let k = xs.iter().position(|&y| y == x).unwrap();
            worst_s = worst_s.max((vs[k] - vi[i]).length());
            worst_f = worst_f.max((vf[k] - vi[i]).length());
            scale = scale.max(vi[i].length());
        }
    }
    println!(
        "first step near the hole: supported {worst_s:.2e}, free {worst_f:.2e}, intact scale {scale:.2e} m/s"
    );
    assert!(
        worst_s < 1e-9 * worst_f,
        "supported {worst_s:.2e}, free {worst_f:.2e}"
    );
    assert!(supported < 1e-3, "supported {supported:.2e}");
    assert!(
        supported < 1.5 * intact + 1e-6,
        "supported {supported:.2e}, intact {intact:.2e}"
    );
    assert!(
        free > 30.0 * supported,
        "free {free:.2e}, supported {supported:.2e}"
    );
}

#[test]
fn an_excavation_relaxed_or_delayed_ends_in_the_state_of_a_hole_cut_from_the_start() {
    use iksph::opening::Excavation;
    let hoop = |sim: &Simulation<_, _, _, _, _, _>| -> Vec<(Vector, f64)> {
        let x0 = sim.initial_positions();
        (0..x0.len())
            .filter(|&i| x0[i].length() < 0.5 + 0.06)
            .map(|i| {
                let s = sim.stress(i);
                let t = x0[i].y.atan2(x0[i].x);
                let (c, sn) = (t.cos(), t.sin());
                (x0[i], s.xx * sn * sn + s.yy * c * c - 2.0 * s.xy * sn * c)
            })
            .collect()
    };
    let transit = 2.0 / Elastic::new(2650.0, 60e9, 0.25).unwrap().p_wave_speed();
    let end = 24.0;
    let from_start = block_with(|b| b.excavation(Excavation::new(hole(), 0.0).unwrap()), end);
    let delayed = block_with(
        |b| b.excavation(Excavation::new(hole(), 2.0 * transit).unwrap()),
        end,
    );
    let relaxed = block_with(
        |b| {
            b.excavation(
                Excavation::new(hole(), 2.0 * transit)
                    .unwrap()
                    .with_relaxation(6.0 * transit)
                    .unwrap(),
            )
        },
        end,
    );
    let reference = hoop(&from_start);
    let largest = reference.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    assert!(
        largest > 5e6,
        "the wall carries the concentration: {largest:.3e}"
    );
    for (name, sim) in [("delayed", &delayed), ("relaxed", &relaxed)] {
        assert_eq!(
            sim.excavations().next().unwrap().2,
            Vector::ZERO,
            "{name}: released"
        );
        let other = hoop(sim);
        assert_eq!(other.len(), reference.len());
        let worst = reference
            .iter()
            .zip(&other)
            .map(|(a, b)| (a.1 - b.1).abs() / largest)
            .fold(0.0, f64::max);
        // Elastic and static at the end: the path does not matter.
        assert!(
            worst < 0.01,
            "{name}: wall hoop stresses differ by {:.2} % of the peak",
            100.0 * worst
        );
        let still = sim.kinetic_energy() / sim.strain_energy();
        println!("{name}: worst {:.3} %, KE/SE {still:.2e}", 100.0 * worst);
        assert!(still < 1e-4, "{name}: E_kin/E_strain {still:.2e}");
    }
}

/// A breakout that starts in equilibrium (nothing fails while supported, E_kin/E_strain
/// below 10⁻³ before the excavation) and fails first at the crown and invert (90° from σ_1:
/// the first failures within 20° of them).
fn starts_quiet_at_the_crown(o: &iksph::tunnel::BreakoutOutcome, what: &str) {
    assert_eq!(o.failed_before, 0, "{what}: nothing fails while supported");
    assert!(
        o.kinetic_ratio_before < 1e-3,
        "{what}: {:.2e}",
        o.kinetic_ratio_before
    );
    assert!(
        o.first_failure_angle_deg > 70.0,
        "{what}: first failure at {:.1}°",
        o.first_failure_angle_deg
    );
}

#[test]
fn a_tunnel_breakout_starts_where_the_hoop_stress_peaks() {
    use iksph::tunnel::Breakout;
    let mut support = Vec::new();
    for ratio in [0.6, 0.8] {
        let o = Breakout::granite(ratio, 10.0).unwrap().run().unwrap();
        starts_quiet_at_the_crown(&o, &ratio.to_string());
        assert!(
            o.share_in_notches > 0.9,
            "{ratio}: {:.2} of the failures in the notches",
            o.share_in_notches
        );
        assert!(
            (o.depth_crown - o.depth_invert).abs() < 0.1,
            "{ratio}: symmetric notches"
        );
        println!("{o:?}");
        support.push(o.support_at_first_failure);
    }
    // A larger σ_max/σ_c fails earlier in the relaxation (at a larger remaining support).
    assert!(support[1] > support[0] + 0.1, "{support:?}");
}

/// The relaxed packing (f = 0.2, its skin relaxed against the rollers' mirror images) holds
/// the 64 MPa in-situ field as the square lattice does (measured at a/Δx 10: E_kin/E_strain
/// 6.4·10⁻⁴ before the excavation; the jittered packing 0.21, and the relaxed one with its skin
/// unrelaxed 2.4·10⁻² at a/Δx 20), and its breakout starts at the crown and invert (76.1°).
#[test]
fn a_relaxed_block_holds_the_in_situ_stress() {
    use iksph::tunnel::Breakout;
    let mut run = Breakout::granite(0.8, 10.0).unwrap();
    run.packing = iksph::specimen::Packing::Relaxed {
        fraction: 0.2,
        seed: 1,
        h_over_dx: iksph::paper::H_OVER_DX,
    };
    let o = run.run().unwrap();
    println!("{o:?}");
    starts_quiet_at_the_crown(&o, "relaxed");
}

#[test]
fn the_tunnel_scene_is_the_library_breakout() {
    use iksph::tunnel::Breakout;
    let scene = Scene::tunnel_breakout(0.8, 10.0);
    let mut shipped = Scene::example("tunnel_breakout").unwrap();
    shipped.specimen.dx_m = scene.specimen.dx_m;
    assert_eq!(
        shipped, scene,
        "the shipped scene is the same set-up at a/dx 20"
    );
    assert_eq!(
        Scene::example_at("tunnel_breakout", 0.1),
        Some(scene.clone())
    );
    let flaw = Scene::example_at("single_flaw", 2.5e-3).unwrap();
    assert_eq!(flaw.specimen.dx_m, 2.5e-3);
    let run = run_scene(&scene);
    let failed = run
        .failures
        .unwrap()
        .modes
        .iter()
        .filter(|m| m.is_failed())
        .count();
    let lib = Breakout::granite(0.8, 10.0).unwrap().run().unwrap();
    assert_eq!(run.particles, lib.particles);
    // The same physics in another particle order: the same failures, to a few particles.
    assert!(
        (failed as f64 / lib.failed as f64 - 1.0).abs() < 0.05,
        "scene {failed}, library {}",
        lib.failed
    );
}

#[test]
fn excavations_are_checked_by_name() {
    use iksph::opening::{Excavation, Opening};
    assert!(Excavation::new(hole(), -1.0).is_err());
    assert!(Excavation::new(hole(), f64::NAN).is_err());
    assert!(
        Excavation::new(hole(), 0.0)
            .unwrap()
            .with_relaxation(-1.0)
            .is_err()
    );
    let far = Opening::circle(Vector::splat(10.0), 0.1).unwrap();
    let sp = Specimen::rectangle(Vector::ZERO, Vector::ONE, 0.1).unwrap();
    let e = Simulation::builder(sp)
        .material(Material::elastic(paper_rock()))
        .excavation(Excavation::new(far, 0.0).unwrap())
        .build()
        .err()
        .expect("an opening outside the specimen is refused");
    assert!(e.to_string().contains("opening"), "{e}");
    // In a scene: the fields and their checks.
    let mut scene = Scene::example("elastic_compression").unwrap();
    let size = 0.05;
    let spec = |at: Option<f64>, relax: Option<f64>| iksph::scene::OpeningSpec {
        shape: iksph::scene::OpeningShape::Circle,
        centre_m: Some([0.5 * size, 0.05]),
        radius_m: Some(0.01),
        semi_axes_m: None,
        angle_deg: None,
        vertices_m: None,
        wall_height_m: None,
        excavate_at_s: at,
        relaxation_s: relax,
    };
    scene.openings = vec![spec(Some(-1.0), None)];
    let err = scene
        .plan()
        .expect_err("a negative excavation time is refused");
    assert!(
        err.to_string().contains("openings[0].excavate_at_s"),
        "{err}"
    );
    scene.openings = vec![spec(Some(1e-4), Some(1e-4))];
    let plan = scene.check(&scene.to_toml(), "t.toml").unwrap();
    assert!(
        plan.effects.contains(&"excavation during the run"),
        "{:?}",
        plan.effects
    );
    assert!(
        plan.warnings.iter().any(|w| w.contains("in_situ")),
        "a stress-free body has nothing to relax: {:?}",
        plan.warnings
    );
}

#[test]
fn a_slope_with_a_weak_seam_fails_in_the_seam_first() {
    use iksph::paper::WeakSeam;
    use iksph::specimen::point_in_polygon;
    let dx = 0.7;
    let mut scene = Scene::layered_slope(dx);
    assert_eq!(
        Scene::example("layered_slope"),
        Some(Scene::layered_slope(0.35))
    );
    // `--dx` of the examples rebuilds the seam at 3 Δx.
    assert_eq!(Scene::example_at("layered_slope", dx), Some(scene.clone()));
    // To overload 0.6: past the seam's first failures, before the slope mobilises.
    scene.stop.max_strain = Some(0.6);
    let run = run_scene(&scene);
    let f = run.failures.unwrap();
    let band = WeakSeam::default_for(dx).band();
    let first = |in_seam: bool| {
        (0..f.positions.len())
            .filter(|&i| f.modes[i].is_failed())
            .filter(|&i| point_in_polygon(f.positions[i], &band) == in_seam)
            .map(|i| f.times[i])
            .fold(f64::INFINITY, f64::min)
    };
    let (seam, rock) = (first(true), first(false));
    // λ = 1 /s: the time is the overload factor. Measured: 0.244 and 0.420.
    assert!(seam < 0.35, "the seam first fails at F_o {seam:.3}");
    assert!(
        rock > seam + 0.1,
        "the rock first fails at F_o {rock:.3}, the seam at {seam:.3}"
    );
    let shear_in_seam = (0..f.positions.len())
        .filter(|&i| f.modes[i] == FailureMode::Shear)
        .filter(|&i| point_in_polygon(f.positions[i], &band))
        .count();
    assert!(
        shear_in_seam >= 20,
        "{shear_in_seam} seam particles failed in shear"
    );
}
