//! Shared helpers for the integration tests.
#![allow(dead_code)]

use iksph::Elastic;

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).unwrap()
}
