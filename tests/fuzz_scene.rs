//! The scene parser never panics: arbitrary bytes, and a valid scene with random values put in
//! random fields or random lines removed, give a scene or a typed, located error (proptest).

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

fn check(text: &str) {
    match Scene::parse(text, "fuzz.toml") {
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
    #![proptest_config(ProptestConfig { cases: common::fuzz_cases(256), ..ProptestConfig::default() })]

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
        picks in proptest::collection::vec((any::<prop::sample::Index>(), value()), 1..4),
        drop in proptest::collection::vec(any::<prop::sample::Index>(), 0..3),
    ) {
        let mut lines: Vec<String> = GOOD.lines().map(str::to_string).collect();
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
        // Coarsen the lattice so the scenes that do parse build quickly.
        let text = lines.join("\n").replace("dx_m = 0.000625", "dx_m = 0.005");
        check(&text);
    }
}
