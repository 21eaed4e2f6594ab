//! Strength heterogeneity: a seeded Weibull strength per particle (issue 16; Weibull 1951,
//! Benz & Asphaug 1995), so a homogeneous specimen under a uniform load has weakest points, and
//! failure localises where rock would.
//!
//! Each particle i of area A_i (per unit thickness) gets a **strength scale** s_i, drawn once at
//! build from the weakest-link distribution
//!
//! ```text
//! P(s_i ≤ s) = 1 − exp(−ln 2 · (A_i/A_0) · s^m),    s_i = (A_0/A_i)^{1/m} (−ln(1 − U_i) / ln 2)^{1/m}
//! ```
//!
//! (m the Weibull modulus, dimensionless; A_0 the reference area \[m²\]; U_i uniform in
//! \[0, 1) from the SplitMix64 stream of the seed, in particle order). A particle of area A_0
//! has the median scale 1: the material's strengths (c, σ_t, …) are the **median** strengths of
//! a volume A_0. The failure check sees the particle's stress divided by s_i, `σ_i / s_i` —
//! for Mohr–Coulomb with a tension cut-off (homogeneous of degree one in the stress and its
//! strengths together) exactly the check with c and σ_t multiplied by s_i; the same holds for
//! any criterion whose strengths are all stresses (Hoek–Brown's σ_ci, say). The crack band's
//! onset stress and softening use the particle's true stress, so a weaker particle opens over
//! a longer fracture strain and still dissipates G_f.
//!
//! **Resolution.** The (A_0/A_i)^{1/m} factor is the weakest-link size effect: halving Δx
//! makes each particle 2^{2/m} stronger in the median while giving four times as many, so a
//! uniformly stressed region of area A keeps the failure probability
//! `1 − exp(−ln 2 (A/A_0) (σ/σ_0)^m)` at any spacing. Keep A_0 fixed (not Δx²) across a
//! resolution study.

use crate::error::{Result, positive};
use crate::math::SplitMix;
use serde::{Deserialize, Serialize};

/// Weibull strength heterogeneity (see the [module docs](self)).
///
/// ```
/// use iksph::heterogeneity::Weibull;
/// let w = Weibull::new(10.0, 1e-6, 7).unwrap();
/// let s = w.scales(&vec![1e-6; 10_001]);
/// let mut sorted = s.clone();
/// sorted.sort_by(f64::total_cmp);
/// assert!((sorted[5_000] - 1.0).abs() < 0.01); // median 1 at A = A_0
/// assert_eq!(s, w.scales(&vec![1e-6; 10_001])); // seeded
/// // Four times smaller particles are 2^(2/m) stronger in the median.
/// let mut fine = w.scales(&vec![0.25e-6; 10_001]);
/// fine.sort_by(f64::total_cmp);
/// assert!((fine[5_000] / 2f64.powf(0.2) - 1.0).abs() < 0.01);
/// assert!(Weibull::new(0.0, 1e-6, 1).is_err());
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weibull {
    modulus: f64,
    reference_area: f64,
    seed: u64,
}

impl Weibull {
    /// Weibull modulus m > 0 (rock: 5–20; larger is more uniform), reference area A_0 > 0
    /// \[m²\] whose median strength the material's strengths are, and the seed.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `weibull_modulus` or
    /// `weibull_reference_area` when either is not finite and positive.
    pub fn new(modulus: f64, reference_area: f64, seed: u64) -> Result<Self> {
        Ok(Self {
            modulus: positive("weibull_modulus", modulus)?,
            reference_area: positive("weibull_reference_area", reference_area)?,
            seed,
        })
    }
    /// m.
    pub fn modulus(&self) -> f64 {
        self.modulus
    }
    /// A_0 \[m²\].
    pub fn reference_area(&self) -> f64 {
        self.reference_area
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The strength scales s_i of particles with areas `areas` \[m²\], in order.
    pub fn scales(&self, areas: &[f64]) -> Vec<f64> {
        let mut rng = SplitMix(self.seed);
        let inv_m = 1.0 / self.modulus;
        areas
            .iter()
            .map(|&a| {
                let u = rng.next_f64();
                let e = (-(-u).ln_1p() / std::f64::consts::LN_2).max(f64::MIN_POSITIVE);
                (self.reference_area / a).powf(inv_m) * e.powf(inv_m)
            })
            .collect()
    }
}
