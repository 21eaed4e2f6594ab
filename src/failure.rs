//! Failure criteria: when a particle fails, and in which mode (PHYSICS.md B.1–B.2).
//!
//! The solver calls the criterion once per intact particle per step, after the stress update, on
//! the total stress `σ = −p I + S` (tension-positive). Failure is irreversible: once a particle
//! reports a mode other than [`FailureMode::Intact`], it is never checked again.

use crate::error::{Error, Result, non_negative, positive};
use crate::math::{Principal, Stress};
use serde::{Deserialize, Serialize};

/// Failure state of a particle.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum FailureMode {
    /// Not failed: ξ = 1.
    #[default]
    Intact = 0,
    /// Failed by the tension cut-off (σ_max ≥ σ_t).
    Tensile = 1,
    /// Failed on the shear envelope.
    Shear = 2,
    /// Seeded as part of a pre-existing fissure (PDSM, paper Sec. 3.2).
    PreExisting = 3,
}

impl FailureMode {
    /// `true` unless [`FailureMode::Intact`].
    #[inline]
    pub fn is_failed(self) -> bool {
        self != FailureMode::Intact
    }
    /// The fracture flag ξ of the paper (Eq. 10): 1 for intact, 0 for failed.
    #[inline]
    pub fn xi(self) -> f64 {
        if self.is_failed() { 0.0 } else { 1.0 }
    }
}

/// What a criterion sees of one particle. `#[non_exhaustive]` so fields (strain rate,
/// temperature…) can be added without breaking user criteria; build it in tests with
/// [`FailureInput::from_stress`].
#[derive(Copy, Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct FailureInput {
    /// Total stress σ = −pI + S, tension-positive \[Pa\].
    pub stress: Stress,
    /// Principal stresses of `stress`.
    pub principal: Principal,
    /// Pressure p (compression-positive) \[Pa\].
    pub pressure: f64,
    /// Time step \[s\].
    pub dt: f64,
    /// Simulation time \[s\].
    pub time: f64,
}

impl FailureInput {
    /// Input for a total stress σ (tension-positive); `pressure = −tr σ / 3`, dt = time = 0.
    pub fn from_stress(stress: Stress) -> Self {
        Self {
            stress,
            principal: stress.principal(),
            pressure: -stress.mean(),
            dt: 0.0,
            time: 0.0,
        }
    }
}

/// Decides, once per intact particle per step, whether and how it fails.
///
/// `History` is per-particle memory (e.g. a consecutive-step counter); use `()` for memoryless
/// criteria, which costs no memory. It goes into checkpoints, so it derives `Serialize` and
/// `Deserialize` (serde). `ACTIVE = false` removes the failure pass at compile time.
///
/// # A user-written criterion
/// ```
/// use iksph::failure::{FailureCriterion, FailureInput, FailureMode};
/// use iksph::Stress;
/// /// Maximum principal stress (Rankine) criterion.
/// struct Rankine { tensile_strength: f64 }
/// impl FailureCriterion for Rankine {
///     type History = ();
///     fn check(&self, input: &FailureInput, _h: &mut ()) -> FailureMode {
///         if input.principal.major >= self.tensile_strength { FailureMode::Tensile }
///         else { FailureMode::Intact }
///     }
/// }
/// let c = Rankine { tensile_strength: 2e6 };
/// let input = FailureInput::from_stress(Stress::new(3e6, 0.0, 0.0, 0.0));
/// assert_eq!(c.check(&input, &mut ()), FailureMode::Tensile);
/// ```
pub trait FailureCriterion: Send + Sync {
    /// Per-particle history, `()` for memoryless criteria; checkpointed with serde.
    type History: Copy + Default + Send + Sync + Serialize + serde::de::DeserializeOwned;
    /// `false` removes the failure pass and the failure fields at compile time.
    const ACTIVE: bool = true;
    /// Returns the mode this particle fails in now, or [`FailureMode::Intact`].
    fn check(&self, input: &FailureInput, history: &mut Self::History) -> FailureMode;
}

/// The factor λ > 0 by which a total stress σ (tension-positive) must be scaled for
/// `criterion` to report failure, and the mode it then reports: the smallest λ with
/// `check(λσ) ≠ Intact` (found by bisection to a relative 10⁻⁹, with a fresh history), or
/// `None` when even 10⁶ σ does not fail (hydrostatic compression under Mohr–Coulomb). For a
/// criterion whose intact region is star-shaped about σ = 0 (every convex one, Mohr–Coulomb
/// with its tension cut-off included) λ = 1/(load fraction of failure): λ σ is the stress at
/// failure when the stress grows in proportion to the load, as in an elastic body; λ < 1: σ
/// already fails. The check sees `FailureInput::from_stress(λσ)`.
///
/// ```
/// use iksph::failure::{FailureMode, MohrCoulomb, load_factor};
/// use iksph::Stress;
/// let mc = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
/// // Uniaxial tension of 0.5 MPa: four times it meets σ_t = 2 MPa.
/// let (k, mode) = load_factor(&mc, Stress::new(0.5e6, 0.0, 0.0, 0.0)).unwrap();
/// assert!((k - 4.0).abs() < 1e-6 && mode == FailureMode::Tensile);
/// // Uniaxial compression of 1 MPa fails in shear at the UCS, 25.52 MPa.
/// let (k, mode) = load_factor(&mc, Stress::new(0.0, -1e6, 0.0, 0.0)).unwrap();
/// assert!((k - 25.52).abs() < 0.01 && mode == FailureMode::Shear);
/// assert_eq!(load_factor(&mc, Stress::isotropic(-1e6)), None);
/// ```
pub fn load_factor<F: FailureCriterion>(
    criterion: &F,
    stress: Stress,
) -> Option<(f64, FailureMode)> {
    let mode_at = |k: f64| {
        let mut history = F::History::default();
        criterion.check(&FailureInput::from_stress(stress * k), &mut history)
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    while mode_at(hi) == FailureMode::Intact {
        (lo, hi) = (hi, 2.0 * hi);
        if hi > 1e6 {
            return None;
        }
    }
    while hi - lo > 1e-9 * hi {
        let mid = 0.5 * (lo + hi);
        if mode_at(mid) == FailureMode::Intact {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((hi, mode_at(hi)))
}

/// No failure: elastic runs. The failure pass and the failure fields compile away.
///
/// ```
/// use iksph::failure::{FailureCriterion, FailureInput, FailureMode, NoFailure};
/// use iksph::Stress;
/// let input = FailureInput::from_stress(Stress::isotropic(1e12));
/// assert_eq!(NoFailure.check(&input, &mut ()), FailureMode::Intact);
/// assert!(!<NoFailure as FailureCriterion>::ACTIVE);
/// ```
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct NoFailure;

impl FailureCriterion for NoFailure {
    type History = ();
    const ACTIVE: bool = false;
    #[inline]
    fn check(&self, _input: &FailureInput, _h: &mut ()) -> FailureMode {
        FailureMode::Intact
    }
}

/// Which principal stresses the Mohr–Coulomb check uses (PHYSICS.md B.1).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PrincipalSet {
    /// The paper's 2-D form: σ_max = σ_a, σ_min = σ_b (in-plane only).
    #[default]
    InPlane,
    /// 3-D consistent: include σ_zz in the max/min.
    Full,
}

/// Mohr–Coulomb shear envelope with a tension cut-off, tension checked first (paper Eqs. 8–9;
/// PHYSICS.md B.2).
///
/// 1. **Tension:** `σ_max ≥ σ_t` → [`FailureMode::Tensile`].
/// 2. **Shear:** with compression-positive `s1 = −σ_min ≥ s3 = −σ_max` and
///    `N = (1 + sin φ)/(1 − sin φ)`: `s1 ≥ N s3 + 2c√N` → [`FailureMode::Shear`]; equivalently
///    `τ ≥ c + σ_n tan φ` on the critical plane.
///
/// Units: cohesion c and tensile strength σ_t in Pa, friction angle φ in rad. The uniaxial
/// compressive strength is `2c cos φ/(1 − sin φ)` = 25.52 MPa for the paper's rock.
/// Reference: Jaeger, Cook & Zimmerman (2007), *Fundamentals of Rock Mechanics*, ch. 4.
///
/// ```
/// use iksph::failure::{FailureCriterion, FailureInput, FailureMode, MohrCoulomb};
/// use iksph::Stress;
/// let mc = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
/// assert!((mc.uniaxial_compressive_strength() - 25.52e6).abs() < 0.01e6);
/// let uniaxial = |s: f64| FailureInput::from_stress(Stress::new(0.0, -s, 0.0, 0.0));
/// assert_eq!(mc.check(&uniaxial(25.0e6), &mut ()), FailureMode::Intact);
/// assert_eq!(mc.check(&uniaxial(25.6e6), &mut ()), FailureMode::Shear);
/// let tension = FailureInput::from_stress(Stress::new(2.1e6, 0.0, 0.0, 0.0));
/// assert_eq!(mc.check(&tension, &mut ()), FailureMode::Tensile);
/// ```
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MohrCoulomb {
    cohesion: f64,
    friction_angle: f64,
    tensile_strength: f64,
    principal_set: PrincipalSet,
    n: f64,
    two_c_sqrt_n: f64,
}

impl MohrCoulomb {
    /// Validated criterion: c ≥ 0 \[Pa\], 0 ≤ φ < π/2 \[rad\], σ_t > 0 \[Pa\].
    pub fn new(cohesion: f64, friction_angle: f64, tensile_strength: f64) -> Result<Self> {
        non_negative("cohesion", cohesion)?;
        if !(friction_angle.is_finite()
            && (0.0..std::f64::consts::FRAC_PI_2).contains(&friction_angle))
        {
            return Err(Error::InvalidParameter {
                name: "friction_angle",
                value: friction_angle,
                reason: "must be in [0, pi/2) rad",
            });
        }
        positive("tensile_strength", tensile_strength)?;
        let sin = friction_angle.sin();
        let n = (1.0 + sin) / (1.0 - sin);
        Ok(Self {
            cohesion,
            friction_angle,
            tensile_strength,
            principal_set: PrincipalSet::InPlane,
            n,
            two_c_sqrt_n: 2.0 * cohesion * n.sqrt(),
        })
    }
    /// Use another principal-stress set (default: the paper's in-plane form).
    pub fn with_principal_set(mut self, set: PrincipalSet) -> Self {
        self.principal_set = set;
        self
    }
    /// Uniaxial compressive strength `2c cos φ/(1 − sin φ) = 2c√N` \[Pa\].
    pub fn uniaxial_compressive_strength(&self) -> f64 {
        self.two_c_sqrt_n
    }
    /// Peak major stress under a confining pressure σ3 ≥ 0 (compression-positive) \[Pa\]:
    /// `σ1 = UCS + N σ3` with `N = tan²(45° + φ/2) = (1 + sin φ)/(1 − sin φ)`, the shear
    /// envelope in principal stresses (Jaeger, Cook & Zimmerman 2007, Eq. 4.4); 4.60 for
    /// φ = 40°.
    ///
    /// ```
    /// use iksph::failure::MohrCoulomb;
    /// let mc = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
    /// assert!((mc.confined_strength(10e6) - (25.52e6 + 4.599e6 * 10.0)).abs() < 0.02e6);
    /// ```
    pub fn confined_strength(&self, sigma3: f64) -> f64 {
        self.two_c_sqrt_n + self.n * sigma3
    }
    /// Cohesion c \[Pa\].
    pub fn cohesion(&self) -> f64 {
        self.cohesion
    }
    /// Friction angle φ \[rad\].
    pub fn friction_angle(&self) -> f64 {
        self.friction_angle
    }
    /// Tensile strength σ_t \[Pa\].
    pub fn tensile_strength(&self) -> f64 {
        self.tensile_strength
    }
}

impl FailureCriterion for MohrCoulomb {
    type History = ();
    #[inline]
    fn check(&self, input: &FailureInput, _h: &mut ()) -> FailureMode {
        let p = &input.principal;
        let (smax, smin) = match self.principal_set {
            PrincipalSet::InPlane => (p.major, p.minor),
            PrincipalSet::Full => (p.max3(), p.min3()),
        };
        if smax >= self.tensile_strength {
            return FailureMode::Tensile;
        }
        let (s1, s3) = (-smin, -smax);
        if s1 >= self.n * s3 + self.two_c_sqrt_n {
            FailureMode::Shear
        } else {
            FailureMode::Intact
        }
    }
}
