//! Every scene in scenes/ is what `iksph new` writes, and runs (at coarse resolution) to the
//! same result, sample for sample and bit for bit, as the example's library set-up; the
//! ParaView files it writes parse and hold the state.

use iksph::loading::{Record, Sample};
use iksph::paper::{Brazilian, Compression, Slope};
use iksph::scene::{RunOptions, Scene};
use iksph::vtk::{Array, Collection, Frame};
use std::path::Path;

fn scene(name: &str) -> (Scene, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.toml"));
    Scene::read(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Run a scene through the scene runner (as `iksph run` does) into a temporary folder.
fn run_scene(s: &Scene, text: &str, out: &Path) -> iksph::scene::RunOutcome {
    iksph::scene::run(s, text, "test.toml", &RunOptions::new(out), &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The scene at spacing `dx`, stopped after `max_steps` (and with the text re-serialised so
/// the copy in the output folder is what ran).
fn coarse(name: &str, dx: f64, max_steps: u64) -> (Scene, String) {
    let (mut s, _) = scene(name);
    s.specimen.dx_m = dx;
    s.time.max_steps = max_steps;
    let text = s.to_toml();
    (s, text)
}

fn same_samples(a: &[Sample], b: &[Sample]) {
    assert_eq!(a.len(), b.len(), "sample count");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x, y, "sample {k} differs");
    }
}

#[test]
fn scene_files_are_what_iksph_new_writes() {
    for name in Scene::EXAMPLES {
        let (s, _) = scene(name);
        assert_eq!(
            Some(s.clone()),
            Scene::example(name),
            "scenes/{name}.toml differs from `iksph new {name}`"
        );
        // And the TOML round trip is exact.
        assert_eq!(Scene::parse(&s.to_toml(), "x").unwrap(), s);
    }
}

fn compression_matches(name: &str, lib: Compression, max_steps: u64) -> Record {
    let (s, text) = coarse(name, lib.dx, max_steps);
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&s, &text, dir.path());
    let built = s.build().unwrap();
    let (mut sim, _) = lib.build().unwrap();
    let rec = lib.run(&mut sim, &built.options, &mut |_| {}).unwrap();
    same_samples(&outcome.record.samples, &rec.samples);
    assert_eq!(outcome.state_digest, sim.state_digest());
    assert_eq!(outcome.record.first_failure, rec.first_failure);
    outcome.record
}

#[test]
fn single_flaw_scene_equals_the_library_set_up_and_writes_valid_paraview_files() {
    let dx = 2.5e-3;
    let (s, text) = coarse("single_flaw", dx, 20_000);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let outcome = run_scene(&s, &text, &out);
    // The library set-up of examples/single_flaw.rs at the same spacing.
    let lib = Compression::single_flaw(dx);
    let (mut sim, _) = lib.build().unwrap();
    let built = s.build().unwrap();
    let rec = lib.run(&mut sim, &built.options, &mut |_| {}).unwrap();
    same_samples(&outcome.record.samples, &rec.samples);
    assert_eq!(outcome.state_digest, sim.state_digest());
    assert!(
        rec.peak_sample().tensile > 0,
        "the coarse run must reach fracture"
    );

    // Every output exists; the copy of the scene is the exact text.
    for f in [
        "scene.toml",
        "series.pvd",
        "history.csv",
        "curve.png",
        "failed.png",
        "sigma_max.png",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("scene.toml")).unwrap(),
        text
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["state_digest"],
        format!("{:016x}", sim.state_digest())
    );
    assert_eq!(summary["peak_stress"], rec.peak_sample().stress);
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(history.starts_with(
        "step,time_s,dt_s,strain,stress,lateral_strain,tensile,shear,kinetic_energy_j_per_m,strain_energy_j_per_m"
    ));
    assert_eq!(history.lines().count(), rec.samples.len() + 1);

    // The .pvd is well-formed XML listing every frame in time order.
    let pvd_text = std::fs::read_to_string(out.join("series.pvd")).unwrap();
    let doc = roxmltree::Document::parse(&pvd_text).unwrap();
    let sets: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .collect();
    let pvd = Collection::read(&out.join("series.pvd")).unwrap();
    assert_eq!(sets.len(), pvd.frames.len());
    assert!(pvd.frames.len() >= 2);
    assert!(pvd.frames.windows(2).all(|w| w[0].0 < w[1].0));
    // Each frame: the XML header is well-formed, the arrays decode with the right sizes.
    for (_, file) in &pvd.frames {
        let bytes = std::fs::read(out.join(file)).unwrap();
        let at = bytes
            .windows(13)
            .position(|w| w == b"<AppendedData")
            .unwrap();
        let head = std::str::from_utf8(&bytes[..at]).unwrap().to_string() + "</VTKFile>";
        let xml = roxmltree::Document::parse(&head).unwrap();
        let piece = xml.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
        assert_eq!(
            piece.attribute("NumberOfPoints").unwrap(),
            sim.len().to_string()
        );
        let frame = Frame::read(&out.join(file)).unwrap();
        assert_eq!(frame.len(), sim.len());
        for name in [
            "displacement",
            "velocity",
            "density",
            "pressure",
            "stress",
            "sigma_1",
            "sigma_2",
            "sigma_3",
            "failure_mode",
            "failure_time",
            "damage",
        ] {
            assert!(frame.array(name).is_some(), "{name} missing in {file}");
        }
    }
    // The last frame is the final state, bit for bit.
    let last = Frame::read(&out.join(&pvd.frames.last().unwrap().1)).unwrap();
    assert_eq!(last, Frame::of(&sim));
    let Some(Array::I32 { values, .. }) = last.array("failure_mode") else {
        panic!("failure_mode is Int32")
    };
    let end = rec.samples.last().unwrap();
    assert_eq!(
        values.iter().filter(|&&m| m == 1).count(),
        end.tensile,
        "tensile count in the last frame"
    );
    // The scene's crack band: damage 1 exactly where a particle has failed in tension.
    let Some(Array::F64 { values: d, .. }) = last.array("damage") else {
        panic!("damage is Float64")
    };
    for (m, d) in values.iter().zip(d) {
        assert!((0.0..=1.0).contains(d));
        if *m == 1 {
            assert_eq!(*d, 1.0);
        }
    }
}

#[test]
fn two_flaws_and_flaw_array_scenes_equal_the_library() {
    compression_matches("two_flaws", Compression::two_flaws(3.81e-3), 3000);
    compression_matches("flaw_array", Compression::flaw_array(6e-3), 3000);
}

#[test]
fn intact_ucs_scene_equals_the_library() {
    compression_matches("intact_ucs", Compression::intact(3.125e-3), 3000);
}

#[test]
fn brazilian_scene_equals_the_library() {
    let dx = 2e-3;
    let (s, text) = coarse("brazilian_disc", dx, 3000);
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&s, &text, dir.path());
    let lib = Brazilian::new(dx);
    let mut sim = lib.build().unwrap();
    let rec = lib
        .run(&mut sim, &s.build().unwrap().options, &mut |_| {})
        .unwrap();
    same_samples(&outcome.record.samples, &rec.samples);
    assert_eq!(outcome.state_digest, sim.state_digest());
}

#[test]
fn jointed_slope_scene_equals_the_library() {
    let dx = 1.0;
    let (mut s, _) = coarse("jointed_slope", dx, 2000);
    // The example stops at a displacement of 3 Δx: the same at this spacing.
    s.stop.max_measure = Some(3.0 * dx);
    let text = s.to_toml();
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&s, &text, dir.path());
    let lib = Slope::new(dx);
    let (mut sim, _) = lib.build().unwrap();
    let rec = lib
        .run(&mut sim, &s.build().unwrap().options, &mut |_| {})
        .unwrap();
    same_samples(&outcome.record.samples, &rec.samples);
    assert_eq!(outcome.state_digest, sim.state_digest());
}

/// Run an elastic scene; the modulus from its curve after the first 20 % of its time.
fn scene_modulus(s: &Scene, text: &str) -> (f64, iksph::scene::RunOutcome) {
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(s, text, dir.path());
    let t_end = s.time.end_time_s.unwrap();
    let pts: Vec<(f64, f64)> = outcome
        .record
        .samples
        .iter()
        .filter(|p| p.time > 0.2 * t_end)
        .map(|p| (p.strain, p.stress))
        .collect();
    (iksph::loading::least_squares_slope(&pts), outcome)
}

#[test]
fn elastic_compression_scene_measures_the_plane_strain_modulus() {
    // The elastic example's set-up; at 2 mm spacing (the gradient correction on) the modulus
    // from the curve after the ramp is within 6 % of 17.34 GPa.
    let (s, text) = coarse("elastic_compression", 1.25e-3, u64::MAX);
    let (e, outcome) = scene_modulus(&s, &text);
    let reference = iksph::paper::paper_rock().plane_strain_modulus();
    assert!(
        (e / reference - 1.0).abs() < 0.06,
        "modulus {e:.4e} vs {reference:.4e}"
    );
    assert!(outcome.record.samples.last().unwrap().time >= s.time.end_time_s.unwrap());
}

/// `[platens] wall = "dummy"` reaches the library's dummy walls: the elastic scene at 2.5 mm
/// reads the modulus of the mirror-wall run within 2 % (the aligned block, where both are
/// right), and the scene file round-trips the field.
#[test]
fn dummy_wall_platens_from_a_scene() {
    let modulus = |s: &Scene, text: &str| scene_modulus(s, text).0;
    let (s, text) = coarse("elastic_compression", 2.5e-3, u64::MAX);
    let mirror = modulus(&s, &text);
    let mut d = s.clone();
    d.platens.as_mut().unwrap().wall = iksph::boundary::WallModel::Dummy;
    let text = d.to_toml();
    assert!(text.contains("wall = \"dummy\""), "{text}");
    assert_eq!(Scene::parse(&text, "dummy.toml").unwrap(), d);
    let dummy = modulus(&d, &text);
    println!("elastic scene at 2.5 mm: mirror {mirror:.4e}, dummy {dummy:.4e}");
    assert!(
        (dummy / mirror - 1.0).abs() < 0.02,
        "{dummy:e} vs {mirror:e}"
    );
}

/// `iksph check`'s step estimate follows the platens' velocity ramp: with a ramp longer than
/// the loading (a 3.2 ms ramp at 0.25 m/s, the strain limit reached inside it) the run ends
/// where the estimate says — without the ramp the estimate was 2.8 × short, and a fuzzed scene
/// with a one-hour ramp planned 4 000 steps and ran for millions.
#[test]
fn step_estimate_follows_the_platen_ramp() {
    let (mut s, _) = scene("intact_ucs");
    s.specimen.dx_m = 2.5e-3;
    let p = s.platens.as_mut().unwrap();
    p.speed_m_s = 0.25;
    p.ramp_s = Some(3.2e-3);
    s.stop.post_peak_fraction = None;
    s.output.frame_every_steps = 0;
    s.output.vtk = false;
    s.output.png = false;
    let text = s.to_toml();
    let plan = s.plan().unwrap();
    assert_eq!(plan.steps_from, "stop.max_strain at the loading rate");
    let dir = tempfile::tempdir().unwrap();
    let out = run_scene(&s, &text, dir.path());
    let last = out.record.samples.last().unwrap();
    let (est, every) = (
        plan.estimated_steps as f64,
        s.output.sample_every_steps as f64,
    );
    assert!(
        (last.step as f64 - est).abs() <= every + 0.01 * est,
        "ran {} steps (strain {}), estimated {est}",
        last.step,
        last.strain
    );
    // Inside the ramp: t = √(2 d T / v) for each platen's travel d = ε H / 2 at v / 2.
    let t = (2.0 * 0.001 * 0.1 * 3.2e-3 / 0.125f64).sqrt();
    assert!((est * plan.time_step_s / t - 1.0).abs() < 1e-3);
}

#[test]
fn check_warns_of_dynamic_loading_near_incompressibility_and_long_runs() {
    // Every shipped scene is quasi-static and plain: no warning.
    for name in Scene::EXAMPLES {
        let plan = Scene::example(name).unwrap().plan().unwrap();
        assert!(plan.warnings.is_empty(), "{name}: {:?}", plan.warnings);
    }
    // The slope at its old overload rate, 10 /s: 0.22 per transit.
    let mut s = Scene::example("jointed_slope").unwrap();
    s.gravity.as_mut().unwrap().overload_rate_per_s = Some(10.0);
    let w = s.plan().unwrap().warnings;
    assert!(
        w.len() == 1 && w[0].starts_with("gravity.overload_rate_per_s = 10 "),
        "{w:?}"
    );
    // Platens at 100 m/s (3.8 % of c_P), ν = 0.49, and a run of more than a day.
    let mut s = Scene::example("single_flaw").unwrap();
    s.platens.as_mut().unwrap().speed_m_s = 100.0;
    let w = s.plan().unwrap().warnings;
    assert!(
        w.len() == 1 && w[0].starts_with("platens.speed_m_s = 100 "),
        "{w:?}"
    );
    let mut s = Scene::example("single_flaw").unwrap();
    s.material.poisson_ratio = 0.49;
    s.time.max_steps = 100_000_000;
    s.stop.max_strain = Some(10.0);
    let w = s.plan().unwrap().warnings;
    assert!(
        w.iter()
            .any(|w| w.starts_with("material.poisson_ratio = 0.49 "))
            && w.iter().any(|w| w.ends_with("more than a day")),
        "{w:?}"
    );
    // The plan prints them.
    assert!(format!("{}", s.plan().unwrap()).contains("\nwarning          material.poisson_ratio"));
}
