//! Elastic constants and materials.

use crate::eos::{EquationOfState, MieGruneisen};
use crate::error::{Error, Result, positive};
use crate::failure::{FailureCriterion, NoFailure};
use serde::{Deserialize, Serialize};

/// Validated isotropic linear-elastic constants and the wave speeds derived from them.
///
/// Units: density ρ0 \[kg/m³\], Young's modulus E \[Pa\], Poisson's ratio ν \[-\].
/// Derived (PHYSICS.md A.8, A.12): `G = E/(2(1+ν))`, `K = E/(3(1−2ν))`,
/// `λ = Eν/((1+ν)(1−2ν))`, plane-strain modulus `E' = E/(1−ν²)`,
/// `c_P = √((λ+2G)/ρ0)`, `c_S = √(G/ρ0)`, bulk sound speed `C0 = √(K/ρ0)`.
///
/// ```
/// use iksph::Elastic;
/// let rock = Elastic::new(2600.0, 17e9, 0.14).unwrap();       // the paper's rock
/// assert!((rock.p_wave_speed() - 2617.4).abs() < 0.1);
/// assert!((rock.plane_strain_modulus() - 17.34e9).abs() < 0.01e9);
/// assert!(Elastic::new(2600.0, 17e9, 0.5).is_err());           // ν must be < 0.5
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elastic {
    density: f64,
    youngs_modulus: f64,
    poisson_ratio: f64,
}

impl Elastic {
    /// Validate and store ρ0 \[kg/m³\] > 0, E \[Pa\] > 0 and −1 < ν < 0.5.
    pub fn new(density: f64, youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        positive("density", density)?;
        positive("youngs_modulus", youngs_modulus)?;
        if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(Error::InvalidParameter {
                name: "poisson_ratio",
                value: poisson_ratio,
                reason: "must lie in the open interval (-1, 0.5)",
            });
        }
        Ok(Self {
            density,
            youngs_modulus,
            poisson_ratio,
        })
    }
    /// Reference density ρ0 \[kg/m³\].
    pub fn density(&self) -> f64 {
        self.density
    }
    /// Young's modulus E \[Pa\].
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }
    /// Poisson's ratio ν.
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }
    /// Shear modulus G = E/(2(1+ν)) \[Pa\].
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
    /// 3-D bulk modulus K = E/(3(1−2ν)) \[Pa\] (the EOS slope a0, PHYSICS.md A.9).
    pub fn bulk_modulus(&self) -> f64 {
        self.youngs_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))
    }
    /// Lamé's first parameter λ \[Pa\].
    pub fn lame_lambda(&self) -> f64 {
        let nu = self.poisson_ratio;
        self.youngs_modulus * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }
    /// Plane-strain uniaxial modulus E/(1−ν²) \[Pa\].
    pub fn plane_strain_modulus(&self) -> f64 {
        self.youngs_modulus / (1.0 - self.poisson_ratio * self.poisson_ratio)
    }
    /// P-wave speed c_P = √((λ+2G)/ρ0) \[m/s\].
    pub fn p_wave_speed(&self) -> f64 {
        ((self.lame_lambda() + 2.0 * self.shear_modulus()) / self.density).sqrt()
    }
    /// Shear-wave speed c_S = √(G/ρ0) \[m/s\].
    pub fn s_wave_speed(&self) -> f64 {
        (self.shear_modulus() / self.density).sqrt()
    }
    /// Bulk sound speed C0 = √(K/ρ0) \[m/s\].
    pub fn bulk_sound_speed(&self) -> f64 {
        (self.bulk_modulus() / self.density).sqrt()
    }
}

/// One material: an equation of state for the pressure, a shear modulus for the deviatoric
/// stress, and a failure criterion.
///
/// The per-particle signal speed used by the time step and the artificial viscosity is the
/// longitudinal speed `c = √(c_eos² + 4G/(3ρ))`, i.e. c_P for a linear EOS (PHYSICS.md A.12).
#[derive(Clone, Debug)]
pub struct Material<E = MieGruneisen, F = NoFailure> {
    /// Pressure from density and specific internal energy.
    pub eos: E,
    /// Shear modulus G \[Pa\] of the Jaumann-rate Hooke law (PHYSICS.md A.8).
    pub shear_modulus: f64,
    /// When and how a particle of this material fails.
    pub failure: F,
}

impl Material<MieGruneisen, NoFailure> {
    /// The default material for elastic constants: Mie–Grüneisen EOS with C0 = √(K/ρ0),
    /// Γ = 1.5 and s = 1.5 (PHYSICS.md A.9; both barely matter at quasi-static strains), G from
    /// E and ν, and no failure.
    pub fn elastic(constants: Elastic) -> Self {
        Self {
            eos: MieGruneisen::from_elastic(&constants, 1.5, 1.5)
                .expect("Γ = 1.5 and s = 1.5 are valid"),
            shear_modulus: constants.shear_modulus(),
            failure: NoFailure,
        }
    }
}

impl<E: EquationOfState, F: FailureCriterion> Material<E, F> {
    /// Validate the parts and build a material.
    pub fn new(eos: E, shear_modulus: f64, failure: F) -> Result<Self> {
        crate::error::non_negative("shear_modulus", shear_modulus)?;
        Ok(Self {
            eos,
            shear_modulus,
            failure,
        })
    }
    /// The same material with another equation of state.
    pub fn with_eos<E2: EquationOfState>(self, eos: E2) -> Material<E2, F> {
        Material {
            eos,
            shear_modulus: self.shear_modulus,
            failure: self.failure,
        }
    }
    /// The same material with another failure criterion.
    pub fn with_failure<F2: FailureCriterion>(self, failure: F2) -> Material<E, F2> {
        Material {
            eos: self.eos,
            shear_modulus: self.shear_modulus,
            failure,
        }
    }
    /// Longitudinal signal speed `√(c_eos² + 4G/(3ρ))` \[m/s\] at density ρ.
    #[inline]
    pub fn signal_speed(&self, eos_sound_speed: f64, density: f64) -> f64 {
        (eos_sound_speed * eos_sound_speed + 4.0 * self.shear_modulus / (3.0 * density)).sqrt()
    }
}
