//! The scene parser never panics: arbitrary bytes, and a valid scene (each shipped scene in
//! turn) with random values put in random fields or random lines removed, give a scene or a
//! typed, located error (proptest, from a fixed seed: `tests/common::fuzz_config`).

use crate::common;
use iksph::scene::Scene;
use proptest::prelude::*;

const GOOD: &str = include_str!("../../scenes/single_flaw.toml");

/// Numbers a user (or a fuzzer) might type.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:e}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("-1.0".to_string()),
        Just("1e300".to_string()),
        Just("1e-300".to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        Just("\"text\"".to_string()),
        Just("[1.0, 2.0]".to_string()),
        Just("{}".to_string()),
        Just("true".to_string()),
    ]
}

/// The most one fuzzed scene may build: 256 MB (≈ 170 000 particles). Without a budget a scene
/// the machine could just hold is built in full, slowly, while the other fuzz tests allocate too.
const BUDGET: f64 = 256e6;

fn check(text: &str) {
    match Scene::parse_within(text, "fuzz.toml", BUDGET) {
        Ok(s) => {
            // A scene that parses also plans without panicking.
            let _ = s.plan();
        }
        Err(e) => {
            assert!(!e.field.is_empty() || e.line >= 1, "unlocated error: {e}");
            assert!(!e.message.is_empty());
        }
    }
}

proptest! {
    #![proptest_config(common::fuzz_config(256))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,400}") {
        check(&text);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_values_in_a_valid_scene_never_panic(
        base in 0..BASES.len(),
        picks in proptest::collection::vec((any::<prop::sample::Index>(), value()), 1..4),
        drop in proptest::collection::vec(any::<prop::sample::Index>(), 0..3),
    ) {
        check(&perturbed(&coarse(BASES[base], 4.0), &picks, &drop));
    }
}

/// The most particle-steps one fuzzed run may plan (≈ 1 s on two threads); a perturbed scene
/// whose plan is larger is only parsed.
const RUN_BUDGET: f64 = 3e6;

/// A perturbed scene that parses also runs: to its end, or to a typed blow-up that names the
/// quantity, particle and step — never a panic — and either way leaves a summary. Scenes whose
/// plan exceeds [`RUN_BUDGET`] are only parsed; at least one case in 60 must run.
#[test]
fn a_perturbed_scene_that_parses_runs_or_fails_typed() {
    use std::cell::Cell;
    let (ran, blew_up) = (Cell::new(0), Cell::new(0));
    let cases = (
        0..BASES.len(),
        proptest::collection::vec((any::<prop::sample::Index>(), run_value()), 1..3),
    );
    let config = common::fuzz_config(160);
    let least = config.cases / 60;
    let mut runner = proptest::test_runner::TestRunner::new(config);
    runner
        .run(&cases, |(base, picks)| {
            let text_in = perturbed(&coarse(BASES[base], 8.0), &picks, &[]);
            let Ok(mut scene) = Scene::parse_within(&text_in, "fuzz.toml", BUDGET) else {
                return Ok(());
            };
            let plan = scene.plan().unwrap();
            if plan.particles as f64 * plan.estimated_steps as f64 > RUN_BUDGET {
                return Ok(());
            }
            // The estimate assumes the initial time step; a shrinking Courant step takes more
            // steps, so the run is capped at twice the estimate.
            scene.time.max_steps = scene.time.max_steps.min(2 * plan.estimated_steps + 100);
            let text = scene.to_toml();
            let dir = tempfile::tempdir().unwrap();
            let opts = iksph::scene::RunOptions::new(dir.path().join("out"));
            match iksph::scene::run(&scene, &text, "fuzz.toml", &opts, &mut |_| {}) {
                Ok(_) => {}
                Err(iksph::scene::RunError::Simulation { error, .. }) => {
                    blew_up.set(blew_up.get() + 1);
                    let base_lines: Vec<&str> = BASES[base].lines().collect();
                    let changed: Vec<&str> = text_in
                        .lines()
                        .filter(|l| !base_lines.contains(l))
                        .collect();
                    eprintln!(
                        "{} blew up ({error}) with {changed:?}",
                        Scene::EXAMPLES[base]
                    );
                }
                Err(e) => panic!("{e}"),
            }
            ran.set(ran.get() + 1);
            prop_assert!(dir.path().join("out/summary.json").exists());
            Ok(())
        })
        .unwrap();
    eprintln!(
        "{} of the cases ran, {} of them to a typed blow-up",
        ran.get(),
        blew_up.get()
    );
    // About one case in fifteen parses with a small enough plan to run.
    assert!(ran.get() >= least, "only {} cases ran", ran.get());
}

/// Values that keep a scene valid more often than [`value`] does: the field's own order of
/// magnitude is unknown, so powers of ten across the physical range.
fn run_value() -> impl Strategy<Value = String> {
    prop_oneof![
        (-12i32..12).prop_map(|e| format!("1e{e}")),
        (-12i32..12).prop_map(|e| format!("3.7e{e}")),
        (0u64..5000).prop_map(|v| v.to_string()),
        Just("0.0".to_string()),
        Just("true".to_string()),
        Just("false".to_string()),
    ]
}

/// `good` with the values of the keyed lines `picks` select replaced, then the lines `drop`
/// selects removed.
fn perturbed(
    good: &str,
    picks: &[(prop::sample::Index, String)],
    drop: &[prop::sample::Index],
) -> String {
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    let keyed: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains(" = ") && !lines[i].starts_with('#'))
        .collect();
    for (at, v) in picks {
        let i = keyed[at.index(keyed.len())];
        let key = lines[i].split(" = ").next().unwrap().to_string();
        lines[i] = format!("{key} = {v}");
    }
    for d in drop {
        let i = d.index(lines.len());
        lines.remove(i);
    }
    lines.join("\n")
}

/// Every shipped scene (rectangles, a disc, a polygon slope with a fissure set, two rings;
/// platens, gravity, PDSM modes, bodies), the base the value fuzzer perturbs, in the order of
/// [`Scene::EXAMPLES`].
const BASES: [&str; 11] = [
    GOOD,
    include_str!("../../scenes/two_flaws.toml"),
    include_str!("../../scenes/flaw_array.toml"),
    include_str!("../../scenes/intact_ucs.toml"),
    include_str!("../../scenes/brazilian_disc.toml"),
    include_str!("../../scenes/jointed_slope.toml"),
    include_str!("../../scenes/elastic_compression.toml"),
    include_str!("../../scenes/biaxial.toml"),
    include_str!("../../scenes/tunnel_breakout.toml"),
    include_str!("../../scenes/layered_slope.toml"),
    include_str!("../../scenes/rubber_rings.toml"),
];

/// `scene` with its lattice spacing `dx_m` `factor` times coarser, so the perturbed scenes that
/// do parse build (and run) quickly.
fn coarse(scene: &str, factor: f64) -> String {
    scene
        .lines()
        .map(|l| match l.strip_prefix("dx_m = ") {
            Some(v) => format!("dx_m = {:e}", factor * v.parse::<f64>().unwrap()),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The fuzzer starts from valid scenes: each coarsened base parses and plans.
#[test]
fn every_coarsened_base_parses() {
    for (b, name) in BASES.into_iter().zip(Scene::EXAMPLES) {
        assert!(b.contains(&format!("name = \"{name}\"")), "{name}");
        let text = coarse(b, 4.0);
        let s = Scene::parse_within(&text, "base.toml", BUDGET).unwrap_or_else(|e| panic!("{e}"));
        s.plan().unwrap();
    }
}

/// The case that aborted CI (found while shrinking another failure): a rectangle 1e300 m wide
/// and 1e-300 m high passed the memory estimate (≈ 4e4 "particles" from the raw extents) and
/// then overflowed the lattice count.
#[test]
fn huge_and_tiny_extents_are_refused() {
    for (w, h) in [("1e300", "1e-300"), ("1e-300", "1e300"), ("1e300", "1e300")] {
        let text = GOOD
            .lines()
            .map(|l| match l.split(" = ").next() {
                Some("width_m") => format!("width_m = {w}"),
                Some("height_m") => format!("height_m = {h}"),
                _ => l.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        let e = Scene::parse(&text, "s.toml").unwrap_err();
        assert_eq!(e.field, "specimen.dx_m", "{w} × {h}: {e}");
        assert!(e.message.contains("particles"), "{e}");
        check(&text);
    }
}

/// A budget bounds what a scene may build, and the refusal names the estimate.
#[test]
fn a_memory_budget_refuses_a_scene_above_it() {
    let e = Scene::parse_within(GOOD, "s.toml", 10e6).unwrap_err();
    assert_eq!(e.field, "specimen.dx_m");
    assert!(e.message.contains("GB available"), "{e}");
    assert!(Scene::parse_within(GOOD, "s.toml", 1e9).is_ok());
}
