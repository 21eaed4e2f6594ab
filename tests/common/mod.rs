//! Shared helpers for the integration tests.
#![allow(dead_code)]

use iksph::Elastic;

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).unwrap()
}

/// Least-squares slope of y against x.
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx).powi(2))
    });
    num / den
}
