//! Shared helpers for the integration tests.
#![allow(dead_code)]

use iksph::Elastic;

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).unwrap()
}

/// Cases per proptest property: `PROPTEST_CASES` when set (a longer local fuzz run), else
/// `default` (the bounded run CI does).
pub fn fuzz_cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
