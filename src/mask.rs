//! Kernel masks: how the fracture flag ξ cuts the "communication bridge" ∇W between particles
//! (paper Sec. 3.1, Eq. 10; PHYSICS.md B.3).
//!
//! The solver multiplies every core pair gradient (continuity, velocity gradient, momentum,
//! energy, and the pair effects) by `factor(..)` before use. A mask with `ACTIVE = false`
//! removes the mask pass and the per-pair mask array at compile time.

use crate::failure::FailureMode;
use crate::math::Stress;

/// What a mask sees of one pair (i is the particle whose row is being summed).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct PairState {
    /// Failure mode of the row particle i.
    pub mode_i: FailureMode,
    /// Failure mode of the neighbour j.
    pub mode_j: FailureMode,
    /// `true` if the bond crosses a zero-thickness fissure in the reference configuration
    /// ([`PdsmAction::Cut`](crate::fissure::PdsmAction::Cut)).
    pub cut: bool,
}

impl PairState {
    /// A pair state from the two modes (bond not cut).
    pub fn new(mode_i: FailureMode, mode_j: FailureMode) -> Self {
        Self {
            mode_i,
            mode_j,
            cut: false,
        }
    }
    /// The same pair with its bond cut or not.
    pub fn with_cut(mut self, cut: bool) -> Self {
        self.cut = cut;
        self
    }
}

/// Factor in \[0, 1\] that multiplies `∇_i W_ij` of a pair.
///
/// ```
/// use iksph::mask::{KernelMask, PairMask, PairState, RowMask};
/// use iksph::failure::FailureMode::{Intact, Tensile};
/// let intact_failed = PairState::new(Intact, Tensile);
/// assert_eq!(PairMask.factor(intact_failed), 0.0);   // ξ_i ξ_j: the bond is cut both ways
/// assert_eq!(RowMask.factor(intact_failed), 1.0);    // ξ_i: the paper's literal Eq. (10)
/// ```
pub trait KernelMask: Copy + Send + Sync + 'static {
    /// `false` removes the pair factor from every pair loop at compile time.
    const ACTIVE: bool = true;
    /// `true` if failed particles carry a degraded stress (see [`StressDegradation`]).
    const DEGRADES: bool = false;
    /// The factor for one pair.
    fn factor(&self, pair: PairState) -> f64;
    /// Pressure and deviatoric stress a particle in `mode` carries into the pair sums.
    #[inline]
    fn degrade(&self, _mode: FailureMode, pressure: f64, deviatoric: Stress) -> (f64, Stress) {
        (pressure, deviatoric)
    }
}

/// No mask: every pair interacts. For elastic runs.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct NoMask;

impl KernelMask for NoMask {
    const ACTIVE: bool = false;
    #[inline]
    fn factor(&self, _pair: PairState) -> f64 {
        1.0
    }
}

/// Symmetric pair mask `ξ_i ξ_j` (the default for fracture runs): a pair with a failed particle
/// carries nothing, in both directions, so every pair term stays antisymmetric and linear momentum
/// is conserved exactly (PHYSICS.md B.3 (b)).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct PairMask;

impl KernelMask for PairMask {
    #[inline]
    fn factor(&self, p: PairState) -> f64 {
        if p.cut {
            0.0
        } else {
            p.mode_i.xi() * p.mode_j.xi()
        }
    }
}

/// The paper's literal row mask `∂D_ij/∂x_i = ξ_i ∂W_ij/∂x_i` (Eq. 10). Breaks Newton's third law
/// at every intact–failed pair (PHYSICS.md B.3 (a)); for reproduction studies.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct RowMask;

impl KernelMask for RowMask {
    #[inline]
    fn factor(&self, p: PairState) -> f64 {
        if p.cut { 0.0 } else { p.mode_i.xi() }
    }
}

/// Benz–Asphaug-style stress degradation of failed particles, with no kernel masking (PHYSICS.md
/// B.3 (c); Benz & Asphaug 1995, fully damaged D = 1): a failed particle keeps its compressive
/// pressure but carries neither tension nor shear,
/// `p → max(p, 0)`, `S → 0`.
/// Crack faces and crushed zones therefore still transmit compression, and every pair term stays
/// antisymmetric (momentum is conserved). Zero-thickness cuts still cut their bonds.
///
/// ```
/// use iksph::mask::{KernelMask, StressDegradation};
/// use iksph::failure::FailureMode;
/// use iksph::Stress;
/// let s = Stress::new(1e6, -1e6, 5e5, 0.0);
/// assert_eq!(StressDegradation.degrade(FailureMode::Tensile, -2e6, s), (0.0, Stress::ZERO));
/// assert_eq!(StressDegradation.degrade(FailureMode::Shear, 3e6, s), (3e6, Stress::ZERO));
/// assert_eq!(StressDegradation.degrade(FailureMode::Intact, -2e6, s), (-2e6, s));
/// ```
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct StressDegradation;

impl KernelMask for StressDegradation {
    const DEGRADES: bool = true;
    #[inline]
    fn factor(&self, p: PairState) -> f64 {
        if p.cut { 0.0 } else { 1.0 }
    }
    #[inline]
    fn degrade(&self, mode: FailureMode, pressure: f64, deviatoric: Stress) -> (f64, Stress) {
        if mode.is_failed() {
            (pressure.max(0.0), Stress::ZERO)
        } else {
            (pressure, deviatoric)
        }
    }
}
