//! Equations of state p(ρ, e).
//!
//! Sign: the pressure is **compression-positive**; the total stress is `σ = −p I + S`.
//! Compression measure `η = ρ/ρ0 − 1` (positive in compression).

use crate::error::{Result, non_negative, positive};
use crate::material::Elastic;
use serde::{Deserialize, Serialize};

/// Pressure and sound speed returned by an [`EquationOfState`] (a named struct, so the two
/// cannot be swapped).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct EosPoint {
    /// Pressure p \[Pa\], compression-positive.
    pub pressure: f64,
    /// Bulk sound speed c = √(∂p/∂ρ) \[m/s\], always > 0.
    pub sound_speed: f64,
}

/// Pressure from density and specific internal energy; one parameter set per material.
///
/// Called once per particle per step inside a parallel pass: it must be cheap and infallible.
///
/// ```
/// use iksph::eos::{EosPoint, EquationOfState};
/// /// A stiffened "Tait-like" EOS written by a user.
/// struct Tait { rho0: f64, k: f64 }
/// impl EquationOfState for Tait {
///     fn evaluate(&self, rho: f64, _e: f64) -> EosPoint {
///         let x = rho / self.rho0;
///         EosPoint { pressure: self.k / 7.0 * (x.powi(7) - 1.0),
///                    sound_speed: (self.k * x.powi(6) / self.rho0).sqrt() }
///     }
///     fn reference_density(&self) -> f64 { self.rho0 }
/// }
/// let t = Tait { rho0: 1000.0, k: 2.2e9 };
/// assert_eq!(t.evaluate(1000.0, 0.0).pressure, 0.0);
/// ```
pub trait EquationOfState: Send + Sync {
    /// p and c at density ρ \[kg/m³\] and specific internal energy e \[J/kg\].
    fn evaluate(&self, rho: f64, e: f64) -> EosPoint;
    /// Reference (zero-pressure) density ρ0 \[kg/m³\].
    fn reference_density(&self) -> f64;
}

/// Linear EOS `p = K (ρ/ρ0 − 1)`, `c = √(K/ρ0)`: the elastic-wave and validation reference.
///
/// ```
/// use iksph::{Elastic, eos::{EquationOfState, Linear}};
/// let eos = Linear::from_elastic(&Elastic::new(2600.0, 17e9, 0.14).unwrap());
/// let p = eos.evaluate(2600.0 * 1.001, 0.0).pressure;
/// assert!((p - 7.870e9 * 1e-3).abs() < 1e4);
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Linear {
    rho0: f64,
    bulk_modulus: f64,
}

impl Linear {
    /// Validated linear EOS with ρ0 \[kg/m³\] and bulk modulus K \[Pa\].
    pub fn new(rho0: f64, bulk_modulus: f64) -> Result<Self> {
        Ok(Self {
            rho0: positive("density", rho0)?,
            bulk_modulus: positive("bulk_modulus", bulk_modulus)?,
        })
    }
    /// K = E/(3(1−2ν)) from validated elastic constants.
    pub fn from_elastic(c: &Elastic) -> Self {
        Self {
            rho0: c.density(),
            bulk_modulus: c.bulk_modulus(),
        }
    }
}

impl EquationOfState for Linear {
    #[inline]
    fn evaluate(&self, rho: f64, _e: f64) -> EosPoint {
        EosPoint {
            pressure: self.bulk_modulus * (rho / self.rho0 - 1.0),
            sound_speed: (self.bulk_modulus / self.rho0).sqrt(),
        }
    }
    fn reference_density(&self) -> f64 {
        self.rho0
    }
}

/// Mie–Grüneisen EOS with the polynomial Hugoniot used by the paper (Eq. 4; PHYSICS.md A.9).
///
/// ```text
/// p   = (1 − Γη/2) p_H + Γ ρ e,          η = ρ/ρ0 − 1
/// p_H = a0 η + b0 η² + c0 η³   (η > 0),   p_H = a0 η   (η ≤ 0)
/// a0 = ρ0 C0²,  b0 = a0 [1 + 2(s−1)],  c0 = a0 [2(s−1) + 3(s−1)²]
/// ```
/// `C0` is the bulk sound speed and `s` the slope of `U_s = C0 + s u_p`. **Pitfall encoded here:**
/// [`MieGruneisen::from_elastic`] takes `a0 = K`, i.e. `C0 = √(K/ρ0)` (1740 m/s for the paper's
/// rock); using c_P would make the bulk response 2.26× too stiff. The sound speed is
/// `c² = ∂p/∂ρ|_e = [(1 − Γη/2) p_H'(η) − (Γ/2) p_H] / ρ0 + Γ e`, floored at 1 % of C0² so that it
/// stays positive in extreme compression.
///
/// ```
/// use iksph::{Elastic, eos::{EquationOfState, MieGruneisen}};
/// let rock = Elastic::new(2600.0, 17e9, 0.14).unwrap();
/// let eos = MieGruneisen::from_elastic(&rock, 1.5, 1.5).unwrap();
/// assert_eq!(eos.evaluate(2600.0, 0.0).pressure, 0.0);
/// assert!((eos.evaluate(2600.0, 0.0).sound_speed - 1739.8).abs() < 0.1);
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MieGruneisen {
    rho0: f64,
    a0: f64,
    b0: f64,
    c0: f64,
    gamma: f64,
}

impl MieGruneisen {
    /// Validated EOS from ρ0 \[kg/m³\], bulk sound speed C0 \[m/s\], Hugoniot slope s ≥ 0 and
    /// Grüneisen parameter Γ ≥ 0.
    pub fn new(rho0: f64, c0: f64, s: f64, gamma: f64) -> Result<Self> {
        positive("density", rho0)?;
        positive("bulk_sound_speed", c0)?;
        non_negative("hugoniot_slope", s)?;
        non_negative("gruneisen", gamma)?;
        let a0 = rho0 * c0 * c0;
        Ok(Self {
            rho0,
            a0,
            b0: a0 * (1.0 + 2.0 * (s - 1.0)),
            c0: a0 * (2.0 * (s - 1.0) + 3.0 * (s - 1.0) * (s - 1.0)),
            gamma,
        })
    }
    /// From elastic constants with `C0 = √(K/ρ0)`, Grüneisen Γ and Hugoniot slope s.
    pub fn from_elastic(c: &Elastic, gamma: f64, s: f64) -> Result<Self> {
        Self::new(c.density(), c.bulk_sound_speed(), s, gamma)
    }
    /// a0 = ρ0 C0² \[Pa\] (equals K when built with [`MieGruneisen::from_elastic`]).
    pub fn a0(&self) -> f64 {
        self.a0
    }
}

impl EquationOfState for MieGruneisen {
    #[inline]
    fn evaluate(&self, rho: f64, e: f64) -> EosPoint {
        let eta = rho / self.rho0 - 1.0;
        let (ph, dph) = if eta > 0.0 {
            (
                eta * (self.a0 + eta * (self.b0 + eta * self.c0)),
                self.a0 + eta * (2.0 * self.b0 + 3.0 * eta * self.c0),
            )
        } else {
            (self.a0 * eta, self.a0)
        };
        let g = self.gamma;
        let pressure = (1.0 - 0.5 * g * eta) * ph + g * rho * e;
        let c2 = ((1.0 - 0.5 * g * eta) * dph - 0.5 * g * ph) / self.rho0 + g * e;
        let floor = 0.01 * self.a0 / self.rho0;
        EosPoint {
            pressure,
            sound_speed: c2.max(floor).sqrt(),
        }
    }
    fn reference_density(&self) -> f64 {
        self.rho0
    }
}
