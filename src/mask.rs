//! Kernel masks: how the fracture flag ξ cuts the "communication bridge" ∇W between particles
//! (paper Sec. 3.1, Eq. 10; PHYSICS.md B.3).
//!
//! The solver multiplies every core pair gradient (continuity, velocity gradient, momentum,
//! energy, and the pair effects) by `factor(..)` before use. A mask with `ACTIVE = false`
//! removes the mask pass and the per-pair mask array at compile time.

use crate::failure::FailureMode;

/// What a mask sees of one pair (i is the particle whose row is being summed).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct PairState {
    /// Failure mode of the row particle i.
    pub mode_i: FailureMode,
    /// Failure mode of the neighbour j.
    pub mode_j: FailureMode,
}

impl PairState {
    /// A pair state from the two modes.
    pub fn new(mode_i: FailureMode, mode_j: FailureMode) -> Self {
        Self { mode_i, mode_j }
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
    /// `false` removes the mask pass (and the per-pair mask array) at compile time.
    const ACTIVE: bool = true;
    /// The factor for one pair.
    fn factor(&self, pair: PairState) -> f64;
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
        p.mode_i.xi() * p.mode_j.xi()
    }
}

/// The paper's literal row mask `∂D_ij/∂x_i = ξ_i ∂W_ij/∂x_i` (Eq. 10). Breaks Newton's third law
/// at every intact–failed pair (PHYSICS.md B.3 (a)); for reproduction studies.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct RowMask;

impl KernelMask for RowMask {
    #[inline]
    fn factor(&self, p: PairState) -> f64 {
        p.mode_i.xi()
    }
}
