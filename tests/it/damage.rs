//! The crack band (issue 16, `iksph::damage`): a notched bar pulled apart dissipates the
//! fracture energy G_f per unit ligament at every resolution, softens instead of failing at
//! once, and its softening state is deterministic and restorable.

use iksph::accuracy::{BarOutcome, NotchedBar};
use iksph::prelude::*;

/// The notched bar (`accuracy::NotchedBar`) at `dx` with `band`, on `threads` threads.
fn pulled_bar(dx: f64, band: Option<CrackBand>, threads: usize) -> BarOutcome {
    pulled_bar_with(dx, band, threads, false)
}

/// [`pulled_bar`], with the nonlocal failure check where `nonlocal`.
fn pulled_bar_with(dx: f64, band: Option<CrackBand>, threads: usize, nonlocal: bool) -> BarOutcome {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        NotchedBar {
            dx,
            band,
            shielding: false,
            nonlocal,
        }
        .run()
        .unwrap()
    })
}

fn band(g_f: f64) -> CrackBand {
    CrackBand::new(g_f, iksph::paper::paper_rock().youngs_modulus(), 2.0).unwrap()
}

/// Mesh objectivity of the dissipated energy: at Δx = 1, 0.5 and 0.25 mm the separated bar has
/// dissipated G_f per unit ligament within 20 % (with the default band of 2 Δx), the three
/// within 5 % of each other; and four times G_f dissipates four times the energy. The crack
/// analytics find one crack across the ligament (its measured length within 20 % of the 8 mm),
/// give it and its fringe more than 95 % of the energy, and read G_f per unit measured crack
/// length within 10 % (1.00 / 1.03 / … at the three spacings).
#[test]
fn the_crack_band_dissipates_g_f_per_ligament_at_every_resolution() {
    let g_f = 5.0;
    let runs: Vec<BarOutcome> = [1e-3, 0.5e-3, 0.25e-3]
        .into_iter()
        .map(|dx| pulled_bar(dx, Some(band(g_f)), 2))
        .collect();
    for (r, dx) in runs.iter().zip([1e-3, 0.5e-3, 0.25e-3]) {
        assert!(
            r.sigma_mid.abs() < 0.02 * 2e6,
            "Δx {dx}: the bar has separated, σ_mid = {:e}",
            r.sigma_mid
        );
        assert!(
            (r.energy_per_ligament / g_f - 1.0).abs() < 0.2,
            "Δx {dx}: {} J/m² against G_f = {g_f}",
            r.energy_per_ligament
        );
        assert!(
            r.failed > 0 && r.softening > 0,
            "Δx {dx}: it softened and failed"
        );
        assert!(
            (r.crack_length / 8e-3 - 1.0).abs() < 0.2,
            "Δx {dx}: a crack of {} m across the 8 mm ligament",
            r.crack_length
        );
        let per_length = r.energy_per_crack_length.expect("a crack with a band");
        assert!(
            (per_length / g_f - 1.0).abs() < 0.1 && r.diffuse_share < 0.05,
            "Δx {dx}: {per_length} J/m² per unit crack length against G_f = {g_f}, {} diffuse",
            r.diffuse_share
        );
    }
    let e: Vec<f64> = runs.iter().map(|r| r.energy_per_ligament).collect();
    let (lo, hi) = e
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo - 1.0 < 0.05, "energies per ligament {e:?}");
    let four = pulled_bar(1e-3, Some(band(4.0 * g_f)), 2);
    let ratio = four.energy_per_ligament / runs[0].energy_per_ligament;
    assert!(
        (ratio / 4.0 - 1.0).abs() < 0.1,
        "4 G_f dissipates {ratio} ×"
    );
}

/// With the nonlocal failure check the kernel average decides when a particle starts to soften,
/// its own stress how far it softens (`Builder::nonlocal_failure`), so the band still dissipates
/// G_f per unit crack: at Δx = 1 and 0.5 mm one crack across the ligament, under 5 % of the
/// energy diffuse, G_f per unit measured crack length within 10 % (measured 1.01 / 1.04 G_f,
/// 0.4 / 1.5 % diffuse; when the average drove the softening too, specimen (1)'s damage spread
/// as a cloud: docs/fracture.md, "The relaxed packing's strength").
#[test]
fn the_crack_band_keeps_g_f_with_the_nonlocal_check() {
    let g_f = 5.0;
    for dx in [1e-3, 0.5e-3] {
        let r = pulled_bar_with(dx, Some(band(g_f)), 2, true);
        let per_length = r.energy_per_crack_length.expect("a crack with a band");
        println!(
            "Δx {dx}: {per_length:.3} J/m² per unit crack length, {:.1} % diffuse, crack {:.2} mm",
            100.0 * r.diffuse_share,
            r.crack_length * 1e3
        );
        assert!(r.sigma_mid.abs() < 0.02 * 2e6, "Δx {dx}: separated");
        assert!(
            (r.crack_length / 8e-3 - 1.0).abs() < 0.2,
            "Δx {dx}: crack of {} m",
            r.crack_length
        );
        assert!(
            (per_length / g_f - 1.0).abs() < 0.1 && r.diffuse_share < 0.05,
            "Δx {dx}: {per_length} J/m² against G_f = {g_f}, {} diffuse",
            r.diffuse_share
        );
    }
}

/// Without a crack band failure is instantaneous: nothing softens, nothing is dissipated by
/// the band, and the bar still separates.
#[test]
fn without_a_band_failure_is_instantaneous() {
    let r = pulled_bar(1e-3, None, 2);
    assert_eq!(r.energy_per_ligament, 0.0);
    assert_eq!(r.softening, 0);
    assert!(r.failed > 0 && r.sigma_mid.abs() < 0.02 * 2e6);
}

/// The notched bar of `accuracy::NotchedBar` at Δx 1 mm, with the 6 mm strip around its
/// ligament made material 1 (the same rock), pulled apart under `bands` (one per material) or,
/// with `one`, the single band of `Builder::crack_band`: (energy per unit ligament [J/m²], mean
/// σ_xx across the ligament [Pa], state digest).
fn two_material_bar(bands: Vec<Option<CrackBand>>, one: Option<CrackBand>) -> (f64, f64, u64) {
    use iksph::accuracy::grips;
    let (l, w, dx, notch) = (
        NotchedBar::LENGTH,
        NotchedBar::HEIGHT,
        1e-3,
        NotchedBar::NOTCH,
    );
    let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(l, w), dx).unwrap();
    let cut = Fissure::new(Vector::new(0.5 * l, -0.001), Vector::new(0.5 * l, notch)).unwrap();
    s.seed_fissures(&[cut], &Pdsm::new(dx).with_action(PdsmAction::Cut))
        .unwrap();
    let strip = s.set_material_where(1, |x| (x.x - 0.5 * l).abs() < 3e-3);
    assert_eq!(strip, 60);
    let m =
        Material::elastic(iksph::paper::paper_rock()).with_failure(iksph::paper::paper_strength());
    let b = Simulation::builder(s)
        .materials(vec![m.clone(), m])
        .effects((grips(l, 0.05), ArtificialViscosity::new(0.3, 0.3).unwrap()));
    let b = match one {
        Some(band) => b.crack_band(band),
        None => b.crack_bands(bands),
    };
    let mut sim = b.build().unwrap();
    sim.run_until(20e-6 / 0.05).unwrap();
    let mid: Vec<usize> = (0..sim.len())
        .filter(|&i| (sim.initial_positions()[i].x - 0.5 * l).abs() < 2.0 * dx)
        .collect();
    let sigma = mid.iter().map(|&i| sim.stress(i).xx).sum::<f64>() / mid.len() as f64;
    (
        sim.fracture_dissipation() / (w - notch),
        sigma,
        sim.state_digest(),
    )
}

/// A crack band per material (`Builder::crack_bands`, issue 17): the bar's ligament lies in a
/// strip of material 1. The same band on both materials is the single band bit for bit; a
/// strip four times as tough dissipates four times the energy per unit ligament; a strip without
/// a band fails at once and dissipates nothing, while the bar separates in every case; and a
/// list that is not one entry per material is refused by name.
#[test]
fn a_crack_band_per_material_dissipates_each_materials_g_f() {
    let g_f = 5.0;
    let (e_one, _, d_one) = two_material_bar(Vec::new(), Some(band(g_f)));
    let (e_same, s_same, d_same) = two_material_bar(vec![Some(band(g_f)), Some(band(g_f))], None);
    assert_eq!(
        d_same, d_one,
        "the same band per material is the single band"
    );
    assert_eq!(e_same, e_one);
    assert!(
        (e_same / g_f - 1.0).abs() < 0.2,
        "{e_same} J/m² against {g_f}"
    );
    let (e_tough, s_tough, _) =
        two_material_bar(vec![Some(band(g_f)), Some(band(4.0 * g_f))], None);
    assert!(
        (e_tough / e_same / 4.0 - 1.0).abs() < 0.1,
        "a strip of 4 G_f: {e_tough} against {e_same} J/m²"
    );
    let (e_brittle, s_brittle, _) = two_material_bar(vec![Some(band(g_f)), None], None);
    assert!(
        e_brittle < 0.05 * e_same,
        "a strip without a band: {e_brittle} J/m²"
    );
    // Separated: the ligament carries no tension (the tough strip lets go later, with more
    // elastic energy stored, and its halves still ring in compression, σ_mid ≈ −0.2 MPa).
    for (case, s) in [("same", s_same), ("tough", s_tough), ("brittle", s_brittle)] {
        assert!(s < 0.02 * 2e6, "{case}: separated, σ_mid = {s:e}");
    }
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    let m =
        Material::elastic(iksph::paper::paper_rock()).with_failure(iksph::paper::paper_strength());
    let e = Simulation::builder(s)
        .materials(vec![m.clone(), m])
        .crack_bands(vec![Some(band(g_f))])
        .build()
        .err()
        .expect("one band for two materials is refused");
    assert!(
        matches!(
            e,
            iksph::Error::InvalidParameter {
                name: "crack_bands",
                ..
            }
        ),
        "{e}"
    );
}

/// The softening pass gives the same bits on one and on two threads (the bar at 0.5 mm holds
/// 1 600 particles, enough to split the passes).
#[test]
fn the_crack_band_is_thread_count_independent() {
    let a = pulled_bar(0.5e-3, Some(band(5.0)), 1);
    let b = pulled_bar(0.5e-3, Some(band(5.0)), 2);
    assert!(a.softening > 0);
    assert_eq!(a.digest, b.digest);
}

fn single_flaw_failure(extra: &str) -> Result<iksph::scene::Scene, iksph::scene::SceneError> {
    let mut s = iksph::scene::Scene::example("single_flaw").unwrap();
    s.specimen.dx_m = 0.0025;
    s.failure.fracture_energy_j_m2 = None;
    s.failure.band_width_dx = None;
    let text = s.to_toml().replace(
        "coupling = \"stress_degradation\"\n",
        &format!("coupling = \"stress_degradation\"\n{extra}"),
    );
    iksph::scene::Scene::parse(&text, "band.toml")
}

/// `[failure] fracture_energy_j_m2` builds a crack band of 2 Δx unless `band_width_dx` says
/// otherwise; bad values, a band that would snap back and a width without an energy are refused
/// at their field.
#[test]
fn scene_fracture_energy_builds_a_crack_band() {
    let b = single_flaw_failure("fracture_energy_j_m2 = 5.0\n")
        .unwrap()
        .build()
        .unwrap();
    let band = b.crack_bands[0].unwrap();
    assert_eq!(band.fracture_energy(), 5.0);
    assert_eq!(band.band_width_over_dx(), 2.0);
    assert_eq!(band.youngs_modulus(), 17e9);
    let b = single_flaw_failure("fracture_energy_j_m2 = 5.0\nband_width_dx = 1.5\n")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(b.crack_bands[0].unwrap().band_width_over_dx(), 1.5);
    assert!(
        single_flaw_failure("")
            .unwrap()
            .build()
            .unwrap()
            .crack_bands
            .is_empty()
    );
    // The paper's specimens carry the paper's band (iksph::paper::paper_crack_band); the slope none.
    let paper = iksph::scene::Scene::example("single_flaw").unwrap();
    assert_eq!(paper.failure.fracture_energy_j_m2, Some(5.0));
    assert_eq!(paper.failure.band_width_dx, Some(2.0));
    let slope = iksph::scene::Scene::example("jointed_slope").unwrap();
    assert_eq!(slope.failure.fracture_energy_j_m2, None);
    for (extra, field, words) in [
        (
            "fracture_energy_j_m2 = -1.0\n",
            "failure.fracture_energy_j_m2",
            "positive",
        ),
        // σ_t² h_b / (2E) = 4e12 · 5e-3 / 3.4e10 = 0.59 J/m² at Δx 2.5 mm.
        (
            "fracture_energy_j_m2 = 0.5\n",
            "failure.fracture_energy_j_m2",
            "snap back",
        ),
        (
            "band_width_dx = 2.0\n",
            "failure.band_width_dx",
            "fracture_energy_j_m2",
        ),
        (
            "fracture_energy_j_m2 = 5.0\nband_width_dx = 0.0\n",
            "failure.band_width_dx",
            "positive",
        ),
    ] {
        let e = single_flaw_failure(extra).unwrap_err();
        assert_eq!(e.field, field, "{extra}: {e}");
        assert!(e.to_string().contains(words), "{extra}: {e}");
    }
    let b = single_flaw_failure("fracture_energy_j_m2 = 5.0\nshear_fracture_energy_j_m2 = 30.0\n")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(
        b.crack_bands[0].unwrap().shear_fracture_energy(),
        Some(30.0)
    );
    let e = single_flaw_failure("shear_fracture_energy_j_m2 = 30.0\n").unwrap_err();
    assert_eq!(e.field, "failure.shear_fracture_energy_j_m2", "{e}");
    let e = single_flaw_failure("fracture_energy_j_m2 = 5.0\nshear_fracture_energy_j_m2 = 0.0\n")
        .unwrap_err();
    assert_eq!(e.field, "failure.shear_fracture_energy_j_m2", "{e}");
    let elastic = iksph::scene::Scene::example("elastic_compression")
        .unwrap()
        .to_toml()
        .replace("[failure]\n", "[failure]\nfracture_energy_j_m2 = 5.0\n");
    let e = iksph::scene::Scene::parse(&elastic, "band.toml").unwrap_err();
    assert_eq!(e.field, "failure.fracture_energy_j_m2", "{e}");
}

/// A 20 × 20 mm block in a compressive total stress with shear (p = 11.4 MPa, √J2 = 8.94 MPa),
/// with a band of particles flagged failed by PDSM through its centre, built; with residual
/// friction of coefficient `friction`.
fn failed_band_in_compression(
    friction: Option<f64>,
) -> (
    Simulation<CubicSpline, MieGruneisen, MohrCoulomb>,
    Vec<usize>,
) {
    let dx = 1e-3;
    let mut sp = Specimen::rectangle(Vector::ZERO, Vector::new(0.02, 0.02), dx).unwrap();
    let flaw = Fissure::centred(Vector::new(0.01, 0.01), 0.012, 30f64.to_radians()).unwrap();
    sp.seed_fissures(&[flaw], &Pdsm::new(1.2e-3).with_action(PdsmAction::Flag))
        .unwrap();
    let failed: Vec<usize> = (0..sp.len())
        .filter(|&i| sp.failure_modes()[i].is_failed())
        .collect();
    let sp = sp.with_stress(|_| Stress::new(-20e6, -10e6, 4e6, -4.2e6));
    let rock = iksph::paper::paper_rock();
    // Strong enough that nothing else fails in one step.
    let strength = MohrCoulomb::new(100e6, 40f64.to_radians(), 50e6).unwrap();
    let mut b = Simulation::builder(sp).material(Material::elastic(rock).with_failure(strength));
    if let Some(mu) = friction {
        b = b.residual_friction(ResidualFriction::new(mu).unwrap());
    }
    (b.build().unwrap(), failed)
}

/// Residual friction (`Builder::residual_friction`): a failed particle in compression carries
/// a deviatoric stress on the bound √J2 = μ_r p when its stress exceeds it (μ_r 0.6: 6.8
/// against 8.9 MPa), its own stress below it (μ_r 2: 22.8 MPa), and none without friction.
#[test]
fn failed_particles_keep_friction_up_to_the_bound() {
    let q = |s: Stress| s.j2().sqrt();
    let stepped = |friction| {
        let (mut sim, failed) = failed_band_in_compression(friction);
        sim.run_steps(1).unwrap();
        (sim, failed)
    };
    let (none, failed) = stepped(None);
    assert!(failed.len() > 20, "{}", failed.len());
    for &i in &failed {
        let s = none.stress(i);
        assert!(q(s) <= 1e-9 * s.mean().abs(), "particle {i}: √J2 {}", q(s));
    }
    let (low, _) = stepped(Some(0.6));
    for &i in &failed {
        let (s, p) = (low.stress(i), -low.stress(i).mean());
        assert!(p > 11e6 && p < 12e6, "particle {i}: p {p}");
        assert!(
            (q(s) / (0.6 * p) - 1.0).abs() < 1e-9,
            "particle {i}: √J2 {} p {p}",
            q(s)
        );
        assert!(q(low.deviatoric_stresses()[i]) <= 0.6 * p * (1.0 + 1e-9));
    }
    let (high, _) = stepped(Some(2.0));
    for &i in &failed {
        let s = high.stress(i);
        assert!(
            (q(s) / 8.94e6 - 1.0).abs() < 0.01,
            "particle {i}: √J2 {}",
            q(s)
        );
    }
}

/// Residual friction adds no state and no reduction: 300 steps of the block on 1 and 2 threads
/// give the same bits, a run restored at step 150 ends with them too, and without friction
/// they differ.
#[test]
fn residual_friction_is_thread_count_independent_and_restartable() {
    let run = |threads: usize, friction: Option<f64>| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut sim, _) = failed_band_in_compression(friction);
            sim.run_steps(300).unwrap();
            sim.state_digest()
        })
    };
    let one = run(1, Some(0.6));
    assert_eq!(one, run(2, Some(0.6)));
    assert_ne!(one, run(1, None));
    let (mut a, _) = failed_band_in_compression(Some(0.6));
    a.run_steps(150).unwrap();
    let mut e = iksph::checkpoint::Encoder::default();
    a.save_state(&mut e).unwrap();
    let (mut b, _) = failed_band_in_compression(Some(0.6));
    let mut d = iksph::checkpoint::Decoder::new(e.as_bytes());
    b.restore_state(&mut d).unwrap();
    d.finish().unwrap();
    b.run_steps(150).unwrap();
    assert_eq!(b.state_digest(), one);
}

/// Residual friction needs a coupling that degrades: the pair mask is refused by the builder
/// and by the scene, as are a scene without a criterion and a coefficient that is not positive.
#[test]
fn residual_friction_is_refused_where_it_cannot_act() {
    let sp = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    let e = Simulation::builder(sp)
        .material(
            Material::elastic(iksph::paper::paper_rock())
                .with_failure(iksph::paper::paper_strength()),
        )
        .coupling(PairMask)
        .residual_friction(ResidualFriction::new(0.6).unwrap())
        .build()
        .err()
        .unwrap();
    assert!(
        matches!(
            e,
            iksph::Error::InvalidParameter {
                name: "residual_friction",
                ..
            }
        ),
        "{e}"
    );
    assert!(ResidualFriction::new(0.0).is_err());
    let b = single_flaw_failure("residual_friction = 0.6\n")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(b.friction.unwrap().coefficient(), 0.6);
    let base = single_flaw_failure("").unwrap().to_toml();
    for coupling in [
        "coupling = \"stress_degradation\"\nresidual_friction = -0.6\n",
        "coupling = \"pair_mask\"\nresidual_friction = 0.6\n",
    ] {
        let text = base.replace("coupling = \"stress_degradation\"\n", coupling);
        let e = iksph::scene::Scene::parse(&text, "friction.toml").unwrap_err();
        assert_eq!(e.field, "failure.residual_friction", "{coupling}: {e}");
    }
}

/// Specimen (1) at Δx 2.5 mm with `configure` applied, loaded to a far field of 1.5 MPa (below
/// any softening, with or without the nonlocal check): its built scene, the simulation, and the
/// far-field axial stress of a state \[Pa\].
fn flaw_tip_at_1_5_mpa(
    configure: impl FnOnce(&mut iksph::scene::Scene),
) -> (
    iksph::scene::Built,
    Box<dyn iksph::SimulationView>,
    impl Fn(&dyn iksph::SimulationView) -> f64,
) {
    use iksph::loading::Curve;
    use iksph::scene::Scene;
    let mut scene = Scene::example_at("single_flaw", 2.5e-3).expect("specimen (1)");
    configure(&mut scene);
    let built = scene.build().expect("valid scene");
    let mut sim = Scene::simulation_of(&built).expect("builds");
    let size = built.size;
    let far = move |s: &dyn iksph::SimulationView| Curve::AxialStress.measure(s, size, 0.0).stress;
    while far(sim.as_ref()) < 1.5e6 {
        sim.run_steps(10).unwrap();
    }
    (built, sim, far)
}

/// The stress each check reads predicts the first softening: specimen (1) at Δx 2.5 mm is
/// loaded to 1.5 MPa (nothing softens yet), the far field at which the criterion is first met
/// is predicted from the stress the check reads — the own stress without the nonlocal check,
/// `Simulation::averaged_stresses` with it — scaled in proportion to the load
/// (`failure::load_factor`), and the run goes on to its first softening particle: the same
/// particle, at the predicted far field within 2 % (measured 0.3 % at 2.5 mm, 0.6 % / 0.3 % at
/// 1.25 mm; examples/flaw_tip.rs). The predictions of the two stresses differ by 66 % here, so
/// a wrong average (a different admission or weight than the check's) fails the test.
#[test]
fn the_stress_the_check_reads_predicts_the_first_softening() {
    use iksph::failure::load_factor;
    let mut predicted = Vec::new();
    for nonlocal in [false, true] {
        let (built, mut sim, far) = flaw_tip_at_1_5_mpa(|s| s.failure.nonlocal = nonlocal);
        let mc = built.strength.expect("Mohr-Coulomb");
        let softening = |s: &dyn iksph::SimulationView| {
            s.damage()
                .expect("a crack band")
                .iter()
                .position(|&d| d > 0.0)
        };
        assert_eq!(
            softening(sim.as_ref()),
            None,
            "nonlocal {nonlocal}: already softening"
        );
        let read: Vec<Stress> = if nonlocal {
            sim.averaged_stresses()
        } else {
            (0..sim.len()).map(|i| sim.stress(i)).collect()
        };
        let (i, k) = read
            .iter()
            .enumerate()
            .filter_map(|(i, s)| load_factor(&mc, *s).map(|(k, _)| (i, k)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("something fails");
        let expected = far(sim.as_ref()) * k;
        let first = loop {
            sim.run_steps(10).unwrap();
            if let Some(j) = softening(sim.as_ref()) {
                break (j, far(sim.as_ref()));
            }
        };
        println!(
            "nonlocal {nonlocal}: predicted {:.4} MPa at particle {i}, first softening {:.4} MPa at {}",
            expected * 1e-6,
            first.1 * 1e-6,
            first.0
        );
        assert_eq!(
            first.0, i,
            "nonlocal {nonlocal}: another particle softens first"
        );
        assert!(
            (first.1 / expected - 1.0).abs() < 0.02,
            "nonlocal {nonlocal}: first softening at {} Pa, predicted {expected} Pa",
            first.1
        );
        predicted.push(expected);
    }
    assert!(
        predicted[1] > 1.3 * predicted[0],
        "the average lowers the tip stress: {predicted:?}"
    );
}

/// `[failure] band_onset` reads `own` (the default) or `checked`; it is refused at its field
/// without the nonlocal check or without a crack band (it would change nothing), and an
/// unknown name is refused with the names it takes.
#[test]
fn scene_band_onset_needs_the_nonlocal_check_and_a_band() {
    let band = "fracture_energy_j_m2 = 5.0\n";
    let b = single_flaw_failure(&format!(
        "nonlocal = true\nband_onset = \"checked\"\n{band}"
    ))
    .unwrap()
    .build()
    .unwrap();
    assert_eq!(b.band_onset, BandOnset::Checked);
    let b = single_flaw_failure(&format!("nonlocal = true\n{band}"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(b.band_onset, BandOnset::Own);
    for (extra, words) in [
        (format!("band_onset = \"checked\"\n{band}"), "nonlocal"),
        (
            "nonlocal = true\nband_onset = \"own\"\n".to_string(),
            "fracture_energy_j_m2",
        ),
        (
            format!("nonlocal = true\nband_onset = \"average\"\n{band}"),
            "checked",
        ),
    ] {
        let e = single_flaw_failure(&extra).unwrap_err();
        println!("{extra}: {e}");
        assert!(e.field.contains("band_onset"), "{extra}: {e}");
        assert!(e.to_string().contains(words), "{extra}: {e}");
    }
}

/// `[failure] band_onset` names the stress a softening particle records as its onset σ_0 under
/// the nonlocal check (`BandOnset`): at specimen (1)'s flaw tip at Δx 2.5 mm, the first particle
/// to start softening records, within 1 %, its own major principal stress (`own`) or that of
/// the kernel average the check read (`checked`) one step before; and the two differ there by
/// more than 20 % (the own stress overshoots the average at the tip: σ_0 1.63 σ_t with `own`,
/// docs/fracture.md "What the check reads at the flaw tip"), so recording the wrong one fails.
#[test]
fn the_band_onset_is_the_stress_it_names() {
    let mut recorded = Vec::new();
    for onset in [BandOnset::Own, BandOnset::Checked] {
        let (_, mut sim, _) = flaw_tip_at_1_5_mpa(|s| {
            s.failure.nonlocal = true;
            s.failure.band_onset = Some(onset);
        });
        let started = |s: &dyn iksph::SimulationView| {
            s.softening()
                .expect("a crack band")
                .iter()
                .position(|r| r.onset > 0.0)
        };
        assert_eq!(started(sim.as_ref()), None, "{onset:?}: already softening");
        let (i, own, checked) = loop {
            let own: Vec<f64> = (0..sim.len())
                .map(|i| sim.stress(i).principal().major)
                .collect();
            let checked: Vec<f64> = sim
                .averaged_stresses()
                .iter()
                .map(|s| s.principal().major)
                .collect();
            sim.run_steps(1).unwrap();
            if let Some(i) = started(sim.as_ref()) {
                break (i, own[i], checked[i]);
            }
        };
        let sigma_0 = sim.softening().unwrap()[i].onset;
        let expected = match onset {
            BandOnset::Own => own,
            BandOnset::Checked => checked,
        };
        println!(
            "{onset:?}: particle {i} σ_0 {:.4} MPa; own {:.4}, checked {:.4} MPa the step before",
            sigma_0 * 1e-6,
            own * 1e-6,
            checked * 1e-6
        );
        assert!(
            (sigma_0 / expected - 1.0).abs() < 0.01,
            "{onset:?}: σ_0 {sigma_0} Pa, expected {expected} Pa (own {own}, checked {checked})"
        );
        assert!(
            own > 1.2 * checked,
            "{onset:?}: the own stress does not overshoot the average at the tip: {own} against {checked}"
        );
        recorded.push(sigma_0);
    }
    assert!(
        recorded[0] > 1.2 * recorded[1],
        "own and checked onsets too close: {recorded:?}"
    );
}

/// `[failure] nonlocal_radius_m` (`Builder::nonlocal_radius`) averages over a radius fixed in
/// metres, with weights taken in the reference configuration: at specimen (1)'s flaw at Δx
/// 2.5 mm loaded to 1.5 MPa, `averaged_stresses` equals, to round-off at every particle, the
/// sum written out here — `Σ_j w_ij σ_j / Σ_j w_ij` with `w_ij = W(|X_i − X_j|, ℓ/2) V⁰_j` over
/// i and the intact particles closer than ℓ = 7.5 mm (3 Δx) in the reference positions whose
/// bond crosses no cut. At the particle with the largest own major stress (the tip) it
/// differs from the default 2h average by more than 5 %, so a check that ignored the radius
/// would fail.
#[test]
fn a_fixed_averaging_radius_averages_over_it() {
    use iksph::kernel::{CubicSpline, Kernel};
    let radius = 7.5e-3;
    let (built, sim, _) = flaw_tip_at_1_5_mpa(|s| {
        s.failure.nonlocal = true;
        s.failure.nonlocal_radius_m = Some(radius);
    });
    assert_eq!(built.nonlocal_radius, Some(radius));
    let x0 = sim.initial_positions();
    let volume = built.specimen.areas();
    let modes = sim.failure_modes().expect("failure on");
    let damage = sim.damage().expect("a crack band");
    let admitted = |j: usize| !modes[j].is_failed() && damage[j] == 0.0;
    let h = radius / CubicSpline::SUPPORT;
    // The zero-thickness cuts the run holds (none here: PDSM removes the flaw's particles, so
    // the flaw is a slot 2 r_d wide, and no bond is cut).
    let cuts = built.specimen.cuts();
    let averaged = sim.averaged_stresses();
    let mut worst: f64 = 0.0;
    let mut largest_row = 0;
    for i in 0..sim.len() {
        if modes[i].is_failed() {
            continue;
        }
        let (mut s, mut wsum, mut row) = (sim.stress(i) * 0.0, 0.0, 0);
        for j in 0..sim.len() {
            let r = (x0[i] - x0[j]).length();
            let crosses = cuts.iter().any(|f| f.crosses(x0[i], x0[j]));
            if j == i || (r < radius && admitted(j) && !crosses) {
                let w = CubicSpline.w(r, h) * volume[j];
                s += sim.stress(j) * w;
                wsum += w;
                row += 1;
            }
        }
        let expected = s * (1.0 / wsum);
        let scale = expected.xx.abs().max(expected.yy.abs()).max(1.0);
        let err = [
            averaged[i].xx - expected.xx,
            averaged[i].yy - expected.yy,
            averaged[i].xy - expected.xy,
        ]
        .iter()
        .fold(0.0_f64, |m, e| m.max(e.abs()))
            / scale;
        worst = worst.max(err);
        largest_row = largest_row.max(row);
    }
    println!("largest row {largest_row}, worst relative difference {worst:.2e}");
    assert!(worst < 1e-9, "fixed-radius average off by {worst:.2e}");
    assert!(largest_row >= 25, "rows too short: {largest_row}");
    let (_, default, _) = flaw_tip_at_1_5_mpa(|s| s.failure.nonlocal = true);
    let tip = (0..sim.len())
        .max_by(|&a, &b| {
            let major = |i: usize| sim.stress(i).principal().major;
            major(a).total_cmp(&major(b))
        })
        .unwrap();
    let (fixed, kernel) = (
        averaged[tip].principal().major,
        default.averaged_stresses()[tip].principal().major,
    );
    println!(
        "tip particle {tip}: ℓ = 7.5 mm {:.4} MPa, 2h {:.4} MPa",
        fixed * 1e-6,
        kernel * 1e-6
    );
    assert!(
        (fixed / kernel - 1.0).abs() > 0.05,
        "the fixed radius changes nothing at the tip: {fixed} against {kernel}"
    );
}

/// `nonlocal_radius` needs the nonlocal check and a radius above Δx: refused at its field in a
/// scene and by the builder (naming `nonlocal_radius` and the value), never ignored.
#[test]
fn the_averaging_radius_needs_the_nonlocal_check_and_more_than_dx() {
    for (extra, words) in [
        ("nonlocal_radius_m = 0.005\n", "nonlocal"),
        (
            "nonlocal = true\nnonlocal_radius_m = 0.002\n",
            "larger than dx",
        ),
        (
            "nonlocal = true\nnonlocal_radius_m = -1.0\n",
            "larger than dx",
        ),
    ] {
        let e = single_flaw_failure(extra)
            .and_then(|s| s.build())
            .unwrap_err();
        println!("{extra}: {e}");
        assert!(e.field.contains("nonlocal_radius_m"), "{extra}: {e}");
        assert!(e.to_string().contains(words), "{extra}: {e}");
    }
    let b = single_flaw_failure("nonlocal = true\nnonlocal_radius_m = 0.005\n")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(b.nonlocal_radius, Some(0.005));
    for (nonlocal, radius, reason) in [
        (false, 3e-3, "nonlocal_failure"),
        (true, 1e-3, "larger than dx"),
        (true, f64::NAN, "larger than dx"),
    ] {
        let sp = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
        assert_radius_refused(sp, nonlocal, radius, reason);
    }
}

/// The builder refuses `nonlocal_radius(radius)` on `sp` (with the nonlocal check `nonlocal`)
/// with `Error::InvalidParameter` naming `nonlocal_radius` and the value, its reason holding
/// `reason`.
fn assert_radius_refused(sp: Specimen, nonlocal: bool, radius: f64, reason: &str) {
    let e = Simulation::builder(sp)
        .material(
            Material::elastic(iksph::paper::paper_rock())
                .with_failure(iksph::paper::paper_strength()),
        )
        .nonlocal_failure(nonlocal)
        .nonlocal_radius(radius)
        .build()
        .err()
        .expect("refused");
    println!("{e}");
    match e {
        iksph::Error::InvalidParameter {
            name,
            value,
            reason: why,
        } => {
            assert_eq!(name, "nonlocal_radius");
            assert!(value.to_bits() == radius.to_bits(), "{value}");
            assert!(why.contains(reason), "{why}");
        }
        other => panic!("unexpected error {other}"),
    }
}

/// A fixed averaging radius whose weights would not fit in memory is refused at its field
/// before anything is allocated, with the estimate: specimen (1) at Δx 0.2 mm (≈ 125 000
/// particles) with ℓ = 1 m puts every particle in every row, ≈ 500 GB of weights; and by the
/// builder.
#[test]
fn an_averaging_radius_too_large_for_memory_is_refused() {
    let mut s = single_flaw_failure("nonlocal = true\nnonlocal_radius_m = 1.0\n").unwrap();
    s.specimen.dx_m = 2e-4;
    let e = s.build().unwrap_err();
    println!("{e}");
    assert!(e.field.contains("nonlocal_radius_m"), "{e}");
    assert!(e.to_string().contains("GB"), "{e}");
    s.failure.nonlocal_radius_m = Some(1e-3);
    assert!(s.build().is_ok(), "a radius of 5 Δx fits");
    // The builder refuses it too (naming `nonlocal_radius`), rather than abort the process
    // when the allocation fails: 100 × 50 mm at 0.2 mm, every particle in every row.
    let sp = Specimen::rectangle(Vector::ZERO, Vector::new(0.1, 0.05), 2e-4).unwrap();
    assert_radius_refused(sp, true, 1.0, "memory");
}
