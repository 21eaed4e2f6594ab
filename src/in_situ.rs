//! Initial (in-situ) stress fields (issue 17): the stress a rock mass carries before it is
//! excavated or loaded, given to the particles with [`Specimen::with_in_situ`].
//!
//! Tension-positive \[Pa\]; plane strain, so the out-of-plane stress of an elastic body that
//! reached the in-plane field without out-of-plane strain is `σ_zz = ν (σ_xx + σ_yy)`.
//!
//! - [`InSitu::Uniform`]: `(σ_xx, σ_yy, σ_xy)` everywhere (a deep field, or a confined
//!   specimen's isotropic stage);
//! - [`InSitu::Lithostatic`]: the weight of the overburden, `σ_yy = −ρ g d` at depth
//!   `d = y_s − y` below the surface `y_s` (0 above it), `σ_xx = K0 σ_yy`, `σ_xy = 0`
//!   (Terzaghi; K0 = ν/(1 − ν) for laterally confined elastic loading, larger in tectonically
//!   stressed ground: Hoek & Brown 1980's data spread K0 = 0.3–3 at shallow depth).
//!
//! A body given its in-situ stress starts in equilibrium only if its boundaries hold that stress:
//! rollers (mirror walls) on faces with no shear, a [`Confinement`](crate::confinement) with
//! `p = −σ_nn` on free faces, and gravity `g` matching a lithostatic field.

use crate::error::{Error, Result, non_negative};
use crate::math::{Stress, Vector};
use crate::specimen::Specimen;
use serde::{Deserialize, Serialize};

/// An in-situ stress field (see the [module docs](self)).
///
/// ```
/// use iksph::in_situ::InSitu;
/// use iksph::Vector;
/// let field = InSitu::lithostatic(2600.0, 9.81, 100.0, 0.5).unwrap();
/// let s = field.stress_at(Vector::new(0.0, 90.0), 0.25);
/// assert!((s.yy + 2600.0 * 9.81 * 10.0).abs() < 1e-6);
/// assert_eq!(s.xx, 0.5 * s.yy);
/// assert_eq!(s.zz, 0.25 * (s.xx + s.yy));
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum InSitu {
    /// A uniform field (tension-positive) \[Pa\].
    Uniform {
        /// σ_xx \[Pa\].
        xx: f64,
        /// σ_yy \[Pa\].
        yy: f64,
        /// σ_xy \[Pa\].
        xy: f64,
    },
    /// The overburden's weight.
    Lithostatic {
        /// Density of the overburden ρ \[kg/m³\].
        density: f64,
        /// Gravitational acceleration g > 0 \[m/s²\] (acting in −y).
        gravity: f64,
        /// Height of the ground surface y_s \[m\].
        surface_y: f64,
        /// Horizontal-to-vertical stress ratio K0 ≥ 0.
        k0: f64,
    },
}

impl InSitu {
    /// A uniform field σ = (xx, yy, xy) \[Pa\], tension-positive (a compressive field is
    /// negative).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `in_situ_stress` if a component is not finite.
    pub fn uniform(xx: f64, yy: f64, xy: f64) -> Result<Self> {
        crate::error::finite_all("in_situ_stress", &[xx, yy, xy])?;
        Ok(InSitu::Uniform { xx, yy, xy })
    }
    /// The lithostatic field of an overburden of `density` under `gravity` (> 0, acting in −y)
    /// below the surface `surface_y`, with `σ_xx = k0 σ_yy`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `density`, `gravity`, `surface_y` or `k0`.
    pub fn lithostatic(density: f64, gravity: f64, surface_y: f64, k0: f64) -> Result<Self> {
        let density = crate::error::positive("density", density)?;
        let gravity = crate::error::positive("gravity", gravity)?;
        if !surface_y.is_finite() {
            return Err(Error::InvalidParameter {
                name: "surface_y",
                value: surface_y,
                reason: "must be finite",
            });
        }
        let k0 = non_negative("k0", k0)?;
        Ok(InSitu::Lithostatic {
            density,
            gravity,
            surface_y,
            k0,
        })
    }
    /// The stress at x for Poisson's ratio ν (σ_zz = ν(σ_xx + σ_yy)) \[Pa\].
    pub fn stress_at(&self, x: Vector, poisson_ratio: f64) -> Stress {
        let (xx, yy, xy) = match *self {
            InSitu::Uniform { xx, yy, xy } => (xx, yy, xy),
            InSitu::Lithostatic {
                density,
                gravity,
                surface_y,
                k0,
            } => {
                let yy = -density * gravity * (surface_y - x.y).max(0.0);
                (k0 * yy, yy, 0.0)
            }
        };
        Stress::new(xx, yy, xy, poisson_ratio * (xx + yy))
    }
}

impl Specimen {
    /// Give every particle the in-situ stress of `field` at its position (ν: the material's
    /// Poisson ratio, for σ_zz). The solver then starts each particle at the density its
    /// equation of state gives for the field's pressure, and at its deviator.
    pub fn with_in_situ(self, field: &InSitu, poisson_ratio: f64) -> Self {
        self.with_stress(|x| field.stress_at(x, poisson_ratio))
    }
}
