//! The scene parser never panics: arbitrary bytes, and a valid scene (each shipped scene in
//! turn) with random values put in random fields or random lines removed, give a scene or a
//! typed, located error (proptest, from a fixed seed: `tests/common::fuzz_config`).

mod common;
use iksph::scene::Scene;
use proptest::prelude::*;

const GOOD: &str = include_str!("../scenes/single_flaw.toml");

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
        let good = coarse(BASES[base]);
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let keyed: Vec<usize> = (0..lines.len())
            .filter(|&i| lines[i].contains(" = ") && !lines[i].starts_with('#'))
            .collect();
        for (at, v) in &picks {
            let i = keyed[at.index(keyed.len())];
            let key = lines[i].split(" = ").next().unwrap().to_string();
            lines[i] = format!("{key} = {v}");
        }
        for d in &drop {
            let i = d.index(lines.len());
            lines.remove(i);
        }
        check(&lines.join("\n"));
    }
}

/// Every shipped scene (rectangles, a disc, a polygon slope with a fissure set; platens,
/// gravity, PDSM modes), the base the value fuzzer perturbs.
const BASES: [&str; 7] = [
    GOOD,
    include_str!("../scenes/two_flaws.toml"),
    include_str!("../scenes/flaw_array.toml"),
    include_str!("../scenes/intact_ucs.toml"),
    include_str!("../scenes/brazilian_disc.toml"),
    include_str!("../scenes/jointed_slope.toml"),
    include_str!("../scenes/elastic_compression.toml"),
];

/// `scene` with its lattice spacing `dx_m` four times coarser, so the perturbed scenes that do
/// parse build quickly.
fn coarse(scene: &str) -> String {
    scene
        .lines()
        .map(|l| match l.strip_prefix("dx_m = ") {
            Some(v) => format!("dx_m = {:e}", 4.0 * v.parse::<f64>().unwrap()),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The fuzzer starts from valid scenes: each coarsened base parses and plans.
#[test]
fn every_coarsened_base_parses() {
    for b in BASES {
        let text = coarse(b);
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
