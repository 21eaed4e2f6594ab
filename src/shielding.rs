//! Three-point crack shielding (issue 16): a failed particle k that lies between the two
//! particles of a pair (i, j) cuts the tension and shear that pair carries across it.
//!
//! **Why.** With h = 1.2 Δx the kernel reaches 2.4 Δx, so two intact particles on either side of
//! a failed one (2 Δx apart, or √5 Δx diagonally) still interact directly: a crack one particle
//! wide goes on carrying tension through the pairs that jump over it, and the particles on its
//! flanks read its opening as their own stretch. Owen's three-point formalism in Spheral
//! (`ThreePointDamagedNodeCoupling`, LLNL, 2021) cuts such pairs; this is the same idea for
//! iksph's stress degradation.
//!
//! **Factor.** For the pair (i, j) and every failed particle k within the kernel support of both
//! (d_k = 1; intact and softening particles have d_k = 0), let b be the point of the segment
//! x_i x_j nearest to x_k, strictly inside it, and δ = |x_k − b| its distance. Then
//!
//! ```text
//! s_ij = min_k (1 − d_k w(δ)),   w(δ) = clamp((Δx − δ) / (Δx/2), 0, 1)
//! ```
//!
//! (w = 1 within half a spacing of k, falling linearly to 0 at one spacing). A line crossing a
//! row of failed particles Δx apart passes within Δx/2 of one of them, so such a row cuts every
//! pair across it (s = 0), while the pairs running beside the row, one spacing off, keep s = 1.
//! Spheral weights k by W(δ)/W(0) and multiplies the factors; the narrower weight here keeps the
//! flanks' pairs whole, and the minimum is independent of the order of the k, so s_ij = s_ji
//! exactly (the geometry is evaluated from the lower index).
//!
//! **Where it acts.** In the pair sums of a shielded pair:
//!
//! - velocity gradient and continuity: the pair's `∇W` is multiplied by s_ij (the opening of a
//!   crack is not read as stretch through the pairs that jump over it);
//! - momentum (and the energy equation, which reuses the pair accelerations): the part of
//!   `P_i + P_j` (P = σ/ρ²) other than the compressive pressure is multiplied by s_ij,
//!   `(P_i + P_j) → s_ij (P_i + P_j) + (1 − s_ij)(P^c_i + P^c_j)`, `P^c = −max(p, 0)/ρ² I`
//!   (p the carried pressure, compression-positive): compression still crosses a crack, tension
//!   and shear do not (as in Spheral, where the coupling multiplies the deviatoric stress and the
//!   pressure is damaged per particle);
//! - not in the artificial viscosity and the other effects, the mirror ghosts or the dummies.
//!
//! The pairs of a failed particle with its own neighbours are not cut: its neighbours still pull
//! on it with their own stress, so a failed column is not a free surface (a bar cut by one,
//! pulled apart, still carries 43 % of its unshielded tension, `tests/it/shielding.rs`).
//!
//! **Variants measured and not kept** (specimen (1), docs/fracture.md, 2026-12-18): softening
//! particles shielding with their damage D (thin, dotted cracks, but the peak falls by 29–38 % and
//! the packings part: 3.85 against 4.49 MPa at 0.625 mm); the compressive part taken as the
//! negative principal stresses instead of the pressure (square and hexagonal 5.15 against
//! 7.47 MPa at 0.625 mm); the pairs of a failed particle cut too, as Spheral does (a bar cut by a
//! failed column separates, but on specimen (1) cracks run along horizontal lattice rows from the
//! tips).
//!
//! Every pair term stays antisymmetric, so linear momentum is conserved; the factors are formed
//! once per step from x^n and the failure state of the last failure pass, per row in parallel,
//! so the result does not depend on the thread count.
//!
//! Off by default (`Builder::crack_shielding`, scene `[failure] shielding = true`). Costs one
//! f32 per neighbour slot and a matrix per particle, a pass per step in which every row reads its
//! neighbours' failure modes (and the rows near failed particles form their factors), and the
//! masked path of the pair loops in the shielded rows.

use crate::math::Vector;

/// The shielding weight of a failed particle at distance δ from a pair's segment, `w(δ)` of
/// the [module docs](self): 1 within Δx/2, linear to 0 at Δx.
#[inline]
pub fn weight(delta: f64, dx: f64) -> f64 {
    ((dx - delta) / (0.5 * dx)).clamp(0.0, 1.0)
}

/// The factor `1 − d_k w(δ)` by which particle k (at `x_k`, damage `d_k`) shields the pair with
/// ends `x_a`, `x_b`; 1 when the point of the segment nearest to k is not strictly inside it.
///
/// ```
/// use iksph::Vector;
/// use iksph::shielding::pair_factor;
/// let dx = 1e-3;
/// let (a, b) = (Vector::new(-dx, 0.0), Vector::new(dx, 0.0));
/// // A failed particle on the segment cuts the pair; half failed, half of it.
/// assert_eq!(pair_factor(a, b, Vector::ZERO, 1.0, dx), 0.0);
/// assert_eq!(pair_factor(a, b, Vector::ZERO, 0.5, dx), 0.5);
/// // One spacing beside the segment it does not shield; beyond the ends neither.
/// assert_eq!(pair_factor(a, b, Vector::new(0.0, dx), 1.0, dx), 1.0);
/// assert_eq!(pair_factor(a, b, Vector::new(1.5 * dx, 0.0), 1.0, dx), 1.0);
/// // Three quarters of a spacing beside it: w = 0.5.
/// assert!((pair_factor(a, b, Vector::new(0.0, 0.75 * dx), 1.0, dx) - 0.5).abs() < 1e-12);
/// ```
#[inline]
pub fn pair_factor(x_a: Vector, x_b: Vector, x_k: Vector, d_k: f64, dx: f64) -> f64 {
    let d = x_b - x_a;
    let l2 = d.length_squared();
    let r = x_k - x_a;
    let t = r.dot(d);
    if l2 == 0.0 || t <= 0.0 || t >= l2 {
        return 1.0;
    }
    let delta = (r - d * (t / l2)).length();
    1.0 - d_k * weight(delta, dx)
}
