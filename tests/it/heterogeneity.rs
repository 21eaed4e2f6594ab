//! Weibull strength heterogeneity (issue 16; `iksph::heterogeneity`, scene
//! `[failure] weibull_modulus`): the scale multiplies the strengths, the seed decides where
//! the weak particles are, and the scene fields are checked by name.

use iksph::scene::Scene;

/// Run a scene; its `summary.json`.
fn summary(s: &Scene) -> serde_json::Value {
    let text = s.to_toml();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    iksph::scene::run(
        s,
        &text,
        "weibull.toml",
        &iksph::scene::RunOptions::new(&out),
        &mut |_| {},
    )
    .unwrap();
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

fn intact(dx: f64) -> Scene {
    let mut s = Scene::example("intact_ucs").unwrap();
    s.specimen.dx_m = dx;
    s.output.png = false;
    s.output.vtk = false;
    s.output.frame_every_steps = 0;
    s
}

/// With m = 1000 and A_0 = 2^m Δx² every particle's scale is 2 (within 0.5 %): the intact
/// specimen is twice as strong, as Mohr–Coulomb with c and σ_t doubled is. A criterion that
/// ignored the scale would fail this by a factor of two.
#[test]
fn the_strength_scale_multiplies_the_strengths() {
    let dx = 2.5e-3;
    let base = summary(&intact(dx))["peak_stress"].as_f64().unwrap();
    let mut s = intact(dx);
    s.failure.weibull_modulus = Some(1000.0);
    s.failure.weibull_reference_area_m2 = Some(dx * dx * 2f64.powi(1000));
    s.stop.max_strain = Some(8e-3);
    let strong = summary(&s)["peak_stress"].as_f64().unwrap();
    println!("intact UCS at 2.5 mm: {base:.4e} Pa; with every scale 2: {strong:.4e} Pa");
    assert!(
        (strong / base - 2.0).abs() < 0.05,
        "{strong} against {base}"
    );
}

/// Heterogeneous strength breaks the homogeneous specimen's symmetry: the first failure of
/// the intact specimen moves with the seed, comes below the homogeneous specimen's (the weakest
/// particles go first) and the same seed gives the same run bit for bit.
#[test]
fn the_seed_places_the_weak_particles() {
    let dx = 2.5e-3;
    let base = summary(&intact(dx));
    let run = |seed| {
        let mut s = intact(dx);
        s.failure.weibull_modulus = Some(10.0);
        s.failure.weibull_seed = Some(seed);
        summary(&s)
    };
    let (a, b, a2) = (run(1), run(2), run(1));
    assert_eq!(a["state_digest"], a2["state_digest"]);
    assert_ne!(a["state_digest"], b["state_digest"]);
    let first = |v: &serde_json::Value| v["first_failure"]["sample"]["stress"].as_f64().unwrap();
    let at = |v: &serde_json::Value| v["first_failure"]["particle"].as_u64().unwrap();
    println!(
        "first failure: homogeneous {:.3e} Pa, seed 1 {:.3e} Pa (particle {}), seed 2 {:.3e} Pa (particle {})",
        first(&base),
        first(&a),
        at(&a),
        first(&b),
        at(&b)
    );
    assert_ne!(at(&a), at(&b));
    assert!(first(&a) < first(&base) && first(&b) < first(&base));
}

#[test]
fn weibull_fields_are_checked_by_name() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/single_flaw.toml"
    ))
    .unwrap();
    let refused = |from: &str, to: &str, field: &str| {
        let t = text.replacen(from, to, 1);
        let e = Scene::parse(&t, "w.toml")
            .and_then(|s| s.check(&t, "w.toml").map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{e}");
    };
    refused(
        "[failure]\n",
        "[failure]\nweibull_seed = 3\n",
        "failure.weibull_seed",
    );
    refused(
        "[failure]\n",
        "[failure]\nweibull_modulus = 0.0\n",
        "failure.weibull_modulus",
    );
    refused(
        "[failure]\n",
        "[failure]\nweibull_modulus = 10.0\nweibull_reference_area_m2 = -1.0\n",
        "failure.weibull_reference_area_m2",
    );
    let ok = text.replacen("[failure]\n", "[failure]\nweibull_modulus = 10.0\n", 1);
    Scene::parse(&ok, "w.toml")
        .unwrap()
        .check(&ok, "w.toml")
        .unwrap();
    // Without a criterion.
    let elastic = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/elastic_compression.toml"
    ))
    .unwrap();
    let t = if elastic.contains("[failure]\n") {
        elastic.replacen("[failure]\n", "[failure]\nweibull_modulus = 10.0\n", 1)
    } else {
        format!("{elastic}\n[failure]\nweibull_modulus = 10.0\n")
    };
    let e = Scene::parse(&t, "w.toml")
        .and_then(|s| s.check(&t, "w.toml").map(|_| ()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("failure.weibull_modulus"), "{e}");
}
