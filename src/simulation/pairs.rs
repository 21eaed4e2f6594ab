//! One row's pair sums: the neighbours of particle i, then the mirror ghosts of {i} ∪ N(i)
//! behind each mirror wall, then the dummies of each dummy wall (`dummy.rs`).

use super::Simulation;
use crate::boundary::WallGeometry;
use crate::coupling::Coupling;
use crate::effects::{Effect, PairAcc, PairCtx, ParticleCtx};
use crate::eos::EquationOfState;
use crate::failure::FailureCriterion;
use crate::kernel::Kernel;
use crate::math::{Matrix, Stress, Vector, outer};
use crate::neighbour::NeighbourSearch;

/// Call `f(wall, j, x_ig, r_ig)` for every mirror ghost (of j ∈ {i} ∪ N(i)) within the support
/// of particle i.
#[inline]
fn for_each_ghost<G: FnMut(usize, usize, Vector, f64)>(
    walls: &[WallGeometry],
    x: &[Vector],
    i: usize,
    row: &[u32],
    support: f64,
    mut f: G,
) {
    let xi = x[i];
    for (w, wall) in walls.iter().enumerate() {
        let di = wall.distance(xi);
        if wall.dummy || di >= support {
            continue;
        }
        for j in std::iter::once(i).chain(row.iter().map(|&j| j as usize)) {
            let dj = wall.distance(x[j]);
            if dj >= support {
                continue;
            }
            let xg = x[j] - wall.normal * (2.0 * dj);
            let x_ig = xi - xg;
            let r2 = x_ig.length_squared();
            if r2 < support * support {
                f(w, j, x_ig, r2.sqrt());
            }
        }
    }
}

/// The partner of particle i in a pair.
#[derive(Copy, Clone, Debug)]
pub(super) enum Partner {
    /// Real particle j, the k-th slot of i's row: `Real(j, k)`.
    Real(usize, usize),
    /// The mirror ghost of real particle j behind wall w: `Ghost(w, j)`.
    Ghost(usize, usize),
    /// Dummy d of wall w: `Dummy(w, d)`.
    Dummy(usize, usize),
}

/// The per-particle arrays a pair loop reads, each of the particle count's length (so that one
/// bounds check on a neighbour index covers them all).
pub(super) struct PairArrays<'a> {
    x: &'a [Vector],
    vel: &'a [Vector],
    rho: &'a [f64],
    mass: &'a [f64],
    c: &'a [f64],
    pm: &'a [Matrix],
}

/// `B = M⁻¹` of the Bonet–Lok moment matrix `M = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i)` over `count`
/// non-zero gradients; the identity where fewer than 4 neighbours or det M ≤ 0.05 make the
/// inverse ill-posed (an isolated or nearly isolated particle).
#[inline]
fn correction_of(mom: Matrix, count: usize) -> Matrix {
    if count >= 4 && mom.determinant() > 0.05 {
        mom.inverse()
    } else {
        Matrix::IDENTITY
    }
}

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// `true` when a pair of row i can have a factor other than 1: a masking coupling with
    /// failure state, or a zero-thickness fissure near i.
    #[inline]
    pub(super) fn row_masks(&self, i: usize) -> bool {
        (C::MASKS && self.fracture_on())
            || !self.cuts_near(i).is_empty()
            || (self.shield.on && self.shield.row[i])
    }

    /// The factor of `∇_i W_ij` for the pair (i, j): 0 if the bond crosses a zero-thickness
    /// fissure, else the coupling's factor ([`Coupling::factor`]). Only called when
    /// [`Self::row_masks`] holds.
    #[inline]
    pub(super) fn pair_factor(&self, i: usize, j: usize) -> f64 {
        if self.bond_cut(i, j) {
            0.0
        } else if C::MASKS && self.fracture_on() {
            self.coupling.factor(self.fr.mode[i], self.fr.mode[j])
        } else {
            1.0
        }
    }

    /// [`Self::pair_factor`] of row i's k-th slot times its three-point shielding factor s_ij
    /// (`sh`: [`Self::shield_row`]), for the gradient sums ([`crate::shielding`]).
    #[inline]
    fn slot_factor(&self, i: usize, j: usize, sh: Option<&[f32]>, k: usize) -> f64 {
        let f = self.pair_factor(i, j);
        match sh {
            Some(s) => f * f64::from(s[k]),
            None => f,
        }
    }

    /// Does the bond i–j cross a zero-thickness fissure in the reference configuration? Only the
    /// fissures within 2.5 h of x0_i are tested (a crossing bond is shorter than that).
    #[inline]
    pub(super) fn bond_cut(&self, i: usize, j: usize) -> bool {
        let ids = self.cuts_near(i);
        !ids.is_empty() && self.crosses_any(ids, i, j)
    }

    /// The fissures within 2.5 h of x0_i (indices into the cuts; empty without fissures), for a
    /// row that tests many bonds ([`Self::crosses_any`]).
    #[inline]
    pub(super) fn cuts_near(&self, i: usize) -> &[u32] {
        self.cuts_near.row(i)
    }

    /// Does the bond i–j cross one of the fissures `ids` ([`Self::cuts_near`] of i)?
    #[inline]
    pub(super) fn crosses_any(&self, ids: &[u32], i: usize, j: usize) -> bool {
        let (p, q) = (self.de.initial_position[i], self.de.initial_position[j]);
        ids.iter().any(|&f| self.cuts[f as usize].crosses(p, q))
    }

    /// Row i of pair pass 1: kernel correction, velocity gradient, continuity.
    ///
    /// `M_i = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i)`, `B_i = M_i⁻¹` (Bonet & Lok 1999; identity when the
    /// correction is off, or when fewer than 4 neighbours or det M_i ≤ 0.05 make it ill-posed);
    /// `L_i = −Σ_j V_j v_ij ⊗ B_i∇_iW_ij` (PHYSICS.md A.7);
    /// `dρ_i/dt = Σ_j m_j v_ij · B_i∇_iW_ij` (A.3). `V_j = m_j/ρ_j`; masked gradients; mirror
    /// ghosts included. With the corrected momentum B_i is the correction pass's (at x^n, the
    /// walls at t_n) instead of a second evaluation.
    #[inline]
    pub(super) fn row_gradient(&self, i: usize) -> (Matrix, f64) {
        // Unswitched by hand: a row without masking runs a loop with no factor at all.
        // With the corrected momentum, B_i of the correction pass is reused.
        match (self.row_masks(i), self.corrected_momentum) {
            (true, false) => self.row_gradient_of::<true, false>(i),
            (false, false) => self.row_gradient_of::<false, false>(i),
            (true, true) => self.row_gradient_of::<true, true>(i),
            (false, true) => self.row_gradient_of::<false, true>(i),
        }
    }

    #[inline]
    fn row_gradient_of<const MASKS: bool, const REUSE: bool>(&self, i: usize) -> (Matrix, f64) {
        if self.correction && !REUSE {
            self.row_gradient_with::<MASKS, REUSE, true>(i)
        } else {
            self.row_gradient_with::<MASKS, REUSE, false>(i)
        }
    }

    /// [`Self::row_gradient`] with the moment matrix summed only when `CORRECT` (the
    /// correction on and not reused).
    #[inline]
    fn row_gradient_with<const MASKS: bool, const REUSE: bool, const CORRECT: bool>(
        &self,
        i: usize,
    ) -> (Matrix, f64) {
        // Every array cut to the particle count: one bounds check per neighbour j.
        let x = &self.st.position[..];
        let n = x.len();
        // V_j = m_j/ρ_j of the particle pass (ρ is that of this step until the drift).
        let (v, vol, mass) = (
            &self.st.velocity[..n],
            &self.de.volume[..n],
            &self.de.mass[..n],
        );
        let mut mom = Matrix::ZERO;
        let mut lraw = Matrix::ZERO;
        let mut craw = Matrix::ZERO;
        let mut count = 0usize;
        let mut add = |x_ij: Vector, v_ij: Vector, g: Vector, m_j: f64, vol: f64| {
            let vg = outer(v_ij, g);
            if CORRECT {
                mom += outer(g, -x_ij) * vol;
                count += usize::from(g != Vector::ZERO);
            }
            lraw -= vg * vol;
            craw += vg * m_j;
        };
        let row = self.nl.row(i);
        let sh = if MASKS { self.shield_row(i) } else { None };
        for (k, &j) in row.iter().enumerate() {
            let j = j as usize;
            let f = if MASKS {
                self.slot_factor(i, j, sh, k)
            } else {
                1.0
            };
            if MASKS && f == 0.0 {
                continue;
            }
            let x_ij = x[i] - x[j];
            let g = self.kernel.grad(x_ij, x_ij.length(), self.h);
            add(x_ij, v[i] - v[j], g * f, mass[j], vol[j]);
        }
        if !self.geometry.is_empty() {
            for_each_ghost(&self.geometry, x, i, row, self.support, |w, j, x_ig, r| {
                let f = if MASKS { self.pair_factor(i, j) } else { 1.0 };
                if MASKS && f == 0.0 {
                    return;
                }
                let vg = self.geometry[w].ghost_velocity(v[j]);
                let g = self.kernel.grad(x_ig, r, self.h) * f;
                add(x_ig, v[i] - vg, g, mass[j], vol[j]);
            });
        }
        if self.dum.active() {
            let (m, l, c, n) = self.dummy_gradient_sums::<MASKS>(i);
            mom += m;
            lraw += l;
            craw += c;
            count += n;
        }
        let b = if REUSE {
            self.de.correction[i]
        } else if CORRECT {
            correction_of(mom, count)
        } else {
            Matrix::IDENTITY
        };
        let l = lraw * b.transpose();
        // Σ_j m_j v_ij · (B g) = Σ_ab B_ab C_ab with C = Σ_j m_j v_ij ⊗ g.
        let drho = b.x_axis.dot(craw.x_axis) + b.y_axis.dot(craw.y_axis);
        (l, drho)
    }

    /// Row i of the correction pass: `B_i` exactly as [`Self::row_gradient`] forms it (masked
    /// gradients, mirror ghosts included), for the corrected momentum.
    /// The dummies' parts of [`Self::row_gradient_of`]'s sums `(Σ V ∇W ⊗ (−x_id),
    /// −Σ V v_id ⊗ ∇W, Σ m v_id ⊗ ∇W, non-zero gradients)`, out of line so the rows of a run
    /// without dummy walls keep their inlined loop.
    #[inline(never)]
    fn dummy_gradient_sums<const MASKS: bool>(&self, i: usize) -> (Matrix, Matrix, Matrix, usize) {
        let vi = self.st.velocity[i];
        let (mut mom, mut lraw, mut craw, mut count) =
            (Matrix::ZERO, Matrix::ZERO, Matrix::ZERO, 0);
        self.for_each_dummy(i, |_, d, x_id, r| {
            let f = if MASKS { self.dummy_factor(i, d) } else { 1.0 };
            let g = self.kernel.grad(x_id, r, self.h) * f;
            let (m_d, vol) = (self.dummy_mass(d), self.dx * self.dx);
            let vg = outer(vi - self.dum.vel_new[d], g);
            mom += outer(g, -x_id) * vol;
            count += usize::from(g != Vector::ZERO);
            lraw -= vg * vol;
            craw += vg * m_d;
        });
        (mom, lraw, craw, count)
    }

    #[inline]
    pub(super) fn row_correction(&self, i: usize) -> Matrix {
        if self.row_masks(i) {
            self.row_correction_of::<true>(i)
        } else {
            self.row_correction_of::<false>(i)
        }
    }

    #[inline]
    fn row_correction_of<const MASKS: bool>(&self, i: usize) -> Matrix {
        let (x, rho, mass) = (&self.st.position, &self.st.density, &self.de.mass);
        let mut mom = Matrix::ZERO;
        let mut count = 0usize;
        let mut add = |x_ij: Vector, g: Vector, vol: f64| {
            mom += outer(g, -x_ij) * vol;
            count += usize::from(g != Vector::ZERO);
        };
        let row = self.nl.row(i);
        let sh = if MASKS { self.shield_row(i) } else { None };
        for (k, &j) in row.iter().enumerate() {
            let j = j as usize;
            let f = if MASKS {
                self.slot_factor(i, j, sh, k)
            } else {
                1.0
            };
            let x_ij = x[i] - x[j];
            let g = self.kernel.grad(x_ij, x_ij.length(), self.h);
            add(x_ij, g * f, mass[j] / rho[j]);
        }
        if !self.geometry.is_empty() {
            for_each_ghost(&self.geometry, x, i, row, self.support, |_, j, x_ig, r| {
                let f = if MASKS { self.pair_factor(i, j) } else { 1.0 };
                let g = self.kernel.grad(x_ig, r, self.h) * f;
                add(x_ig, g, mass[j] / rho[j]);
            });
        }
        if self.dum.active() {
            self.for_each_dummy(i, |_, d, x_id, r| {
                let f = if MASKS { self.dummy_factor(i, d) } else { 1.0 };
                add(
                    x_id,
                    self.kernel.grad(x_id, r, self.h) * f,
                    self.dx * self.dx,
                );
            });
        }
        correction_of(mom, count)
    }

    #[inline]
    pub(super) fn particle_ctx(&self, i: usize, t: f64, pressure: f64) -> ParticleCtx {
        let (pressure, s) = self.carried(i, pressure);
        let stress = s.total(pressure);
        ParticleCtx {
            i,
            time: t,
            position: self.st.position[i],
            velocity: self.st.velocity[i],
            density: self.st.density[i],
            pressure,
            stress,
            principal: stress.principal(),
            mass: self.de.mass[i],
            h: self.h,
            dx: self.dx,
        }
    }

    /// The crack band of particle i's material (`Builder::crack_bands`), if it has one.
    #[inline]
    pub(super) fn band_of(&self, i: usize) -> Option<&crate::damage::CrackBand> {
        self.crack_bands.get(self.de.material[i] as usize)?.as_ref()
    }

    /// Pressure and deviatoric stress particle i carries into the pair sums (degraded by the
    /// fracture coupling when it has failed).
    ///
    /// A softening particle of a crack band (damage 0 < D < 1, still intact) carries
    /// `(1 − D) p` where p < 0 and `(1 − D) S` ([`crate::damage`]).
    #[inline]
    pub(super) fn carried(&self, i: usize, pressure: f64) -> (f64, Stress) {
        if !self.fracture_on() {
            return (pressure, self.st.stress[i]);
        }
        let mode = self.fr.mode[i];
        if !self.crack_bands.is_empty() && !mode.is_failed() {
            let d = self.fr.damage[i];
            if d > 0.0 {
                let p = if pressure < 0.0 {
                    (1.0 - d) * pressure
                } else {
                    pressure
                };
                let s = self.st.stress[i];
                // With friction, at least the shear it would carry failed.
                let keep = match self.friction {
                    Some(f) => (1.0 - d).max(f.factor(&s, pressure)),
                    None => 1.0 - d,
                };
                return (p, s * keep);
            }
        }
        if let (true, Some(f), true) = (C::DEGRADES, self.friction, mode.is_failed()) {
            // The failure pass returns the stored stress of a failed particle onto the bound
            // at the end of each step; the factor covers the first step, before any failure
            // pass (particles flagged failed at set-up with an initial stress).
            let s = self.st.stress[i];
            return (pressure.max(0.0), s * f.factor(&s, pressure));
        }
        if C::DEGRADES {
            self.coupling.degrade(mode, pressure, self.st.stress[i])
        } else {
            (pressure, self.st.stress[i])
        }
    }

    #[inline]
    fn scratch(&self, i: usize) -> X::Scratch {
        if X::PREPARE {
            self.de.scratch[i]
        } else {
            X::Scratch::default()
        }
    }

    /// The per-particle arrays a pair loop reads, each cut to the particle count.
    #[inline(always)]
    fn pair_arrays<'a>(&'a self, vel: &'a [Vector]) -> PairArrays<'a> {
        let x = &self.st.position[..];
        let n = x.len();
        PairArrays {
            x,
            vel: &vel[..n],
            rho: &self.st.density[..n],
            mass: &self.de.mass[..n],
            c: &self.de.signal_speed[..n],
            pm: &self.de.pmat[..n],
        }
    }

    /// The pair context of (i, j) for the effects' pair hooks.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn pair_ctx(
        &self,
        a: &PairArrays,
        (i, j): (usize, usize),
        (x_ij, r_ij): (Vector, f64),
        v_ij: Vector,
        grad_w: Vector,
        w: f64,
        mask: f64,
        ghost: bool,
    ) -> PairCtx {
        let (rho, mass, c) = (a.rho, a.mass, a.c);
        PairCtx {
            i,
            j,
            x_ij,
            r_ij,
            v_ij,
            grad_w,
            w,
            w_ref: self.w_ref,
            mask,
            h: self.h,
            dx: self.dx,
            m_i: mass[i],
            m_j: mass[j],
            rho_i: rho[i],
            rho_j: rho[j],
            c_i: c[i],
            c_j: c[j],
            ghost,
        }
    }

    /// The intact pairs of row i that were within the support at the start, with their
    /// initial separation `X_ij = X_j − X_i` and its length (the hourglass control's pairs).
    #[inline]
    fn for_each_reference_pair<G: FnMut(usize, Vector, f64)>(&self, i: usize, mut f: G) {
        let x0 = &self.de.initial_position;
        for &j in &self.nl.indices[self.nl.range(i)] {
            let j = j as usize;
            if self.pair_factor(i, j) < 1.0 {
                continue;
            }
            let xx = x0[j] - x0[i];
            let r0 = xx.length();
            if r0 > 0.0 && r0 < self.support {
                f(j, xx, r0);
            }
        }
    }

    /// `F_i = (Σ_j V_j x_ij ⊗ ∇W(X_ij)) (Σ_j V_j X_ij ⊗ ∇W(X_ij))⁻¹` over the intact reference
    /// pairs (`Builder::hourglass_control`); the identity where the second sum is singular.
    pub(super) fn row_deformation(&self, i: usize) -> Matrix {
        let x = &self.st.position;
        let (mut a, mut b) = (Matrix::ZERO, Matrix::ZERO);
        self.for_each_reference_pair(i, |j, xx, r0| {
            let g = self.kernel.grad(-xx, r0, self.h);
            let v = self.de.mass[j] / self.st.density[j];
            a += outer(x[j] - x[i], g) * v;
            b += outer(xx, g) * v;
        });
        let det = b.determinant();
        if det.abs() > 1e-3 && det.is_finite() {
            a * b.inverse()
        } else {
            Matrix::IDENTITY
        }
    }

    /// The hourglass control's acceleration of particle i (`Builder::hourglass_control`):
    /// `a_i = −Σ_j ½ α E V_i V_j W(|X_ij|)/|X_ij|² (δ_ij + δ_ji) x̂_ij / m_i` \[m/s²\].
    #[inline(never)]
    fn hourglass_accel(&self, i: usize) -> Vector {
        let (x, f) = (&self.st.position, &self.de.deformation);
        let stiff = self.hourglass_e[self.de.material[i] as usize];
        let m_i = self.de.mass[i];
        let v_i = m_i / self.st.density[i];
        let mut a = Vector::ZERO;
        self.for_each_reference_pair(i, |j, xx, r0| {
            let xij = x[j] - x[i];
            let r = xij.length();
            if r == 0.0 {
                return;
            }
            let e = xij / r;
            let delta = ((f[i] * xx - xij) + (f[j] * xx - xij)).dot(e);
            let v_j = self.de.mass[j] / self.st.density[j];
            let w0 = self.kernel.w(r0, self.h);
            a -= e * (0.5 * stiff * v_i * v_j * w0 / (r0 * r0) * delta / m_i);
        });
        a
    }

    /// W(r) × the pair factor m, where an effect needs W; 0 otherwise.
    #[inline(always)]
    fn w_on_the_fly(&self, r: f64, m: f64) -> f64 {
        if X::NEEDS_W {
            self.kernel.w(r, self.h) * m
        } else {
            0.0
        }
    }

    /// Visit every interacting pair of row i — its neighbours, then the mirror ghosts — with the
    /// pair's total contribution to dv_i/dt:
    ///
    /// `a_ij = m_j (P_i + P_j)·∇_iW_ij` + effect pair terms (paper Eq. 11; PHYSICS.md A.4), with
    /// `P = σ/ρ²` and the masked gradient. The pair term is antisymmetric, so linear momentum is
    /// conserved to round-off with a symmetric mask. By default the kernel correction is **not**
    /// applied here (only to L and dρ/dt): the corrected form `σ_i B_i/ρ_i² + σ_j B_j/ρ_j²` was
    /// measured to go unstable at platen corners in an earlier implementation
    /// (docs/architecture.md). With
    /// [`Builder::corrected_momentum`](super::Builder::corrected_momentum) the stress term is
    /// `m_j (P_i B_i + P_j B_j)·∇_iW_ij`, still antisymmetric: the particle pass stores
    /// `P_i B_i` in place of P_i, so this loop is unchanged (a ghost's `R P_j B_j R` is the
    /// product of its mirrored P and B, R² = I). `vel` are the velocities
    /// the effects see (the dummies' are those of the force evaluation). `f(partner, acc)`.
    #[inline(always)]
    pub(super) fn for_each_pair<G: FnMut(Partner, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        f: G,
    ) {
        self.pairs_unswitched::<true, G>(i, vel, f);
    }

    /// [`Self::for_each_pair`] without the neighbours: the mirror ghosts and the dummies only.
    #[inline(always)]
    pub(super) fn for_each_boundary_pair<G: FnMut(Partner, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        f: G,
    ) {
        self.pairs_unswitched::<false, G>(i, vel, f);
    }

    /// Unswitched by hand: a row without masking runs a loop with no factor at all.
    #[inline(always)]
    fn pairs_unswitched<const REAL: bool, G: FnMut(Partner, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        f: G,
    ) {
        if self.row_masks(i) {
            self.pairs_of::<true, REAL, G>(i, vel, f);
        } else {
            self.pairs_of::<false, REAL, G>(i, vel, f);
        }
    }

    /// The pairs of row i: the neighbours (when `REAL`), then the mirror ghosts and dummies.
    #[inline(always)]
    fn pairs_of<const MASKS: bool, const REAL: bool, G: FnMut(Partner, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        mut f: G,
    ) {
        // Every array cut to the particle count: one bounds check per neighbour j.
        let a = self.pair_arrays(vel);
        let (x, mass, pm, vel) = (a.x, a.mass, a.pm, a.vel);
        let pi = pm[i];
        let si = self.scratch(i);
        // Run-time effects that are absent (`None`) skip their pair context.
        let pairs = X::PAIR && self.effects.pair_active();
        let masked = X::MASKED_PAIRS && self.effects.masked_pairs_active();
        let row = self.nl.row(i);
        let sh = if MASKS && REAL {
            self.shield_row(i)
        } else {
            None
        };
        for (k, &j) in row.iter().enumerate().filter(|_| REAL) {
            let j = j as usize;
            let m = if MASKS { self.pair_factor(i, j) } else { 1.0 };
            if MASKS && m == 0.0 && !masked {
                continue;
            }
            let x_ij = x[i] - x[j];
            let r = x_ij.length();
            let g = self.kernel.grad(x_ij, r, self.h) * m;
            // A shielded pair carries s_ij of its tension and shear, all of its compression.
            let pp = match sh {
                Some(s) if MASKS && s[k] < 1.0 => {
                    let s = f64::from(s[k]);
                    let pc = &self.shield.pcomp;
                    (pi + pm[j]) * s + (pc[i] + pc[j]) * (1.0 - s)
                }
                _ => pi + pm[j],
            };
            let mut acc = PairAcc {
                accel: pp * g * mass[j],
                ..PairAcc::default()
            };
            if pairs {
                let w = self.w_on_the_fly(r, m);
                let ctx = self.pair_ctx(&a, (i, j), (x_ij, r), vel[i] - vel[j], g, w, m, false);
                self.effects.pair(&ctx, &si, &self.scratch(j), &mut acc);
            }
            f(Partner::Real(j, k), &acc);
        }
        if self.geometry.is_empty() {
            return;
        }
        for_each_ghost(&self.geometry, x, i, row, self.support, |w, j, x_ig, r| {
            let m = if MASKS { self.pair_factor(i, j) } else { 1.0 };
            if MASKS && m == 0.0 && !masked {
                return;
            }
            let wall = &self.geometry[w];
            let n = wall.normal;
            let refl = Matrix::IDENTITY - outer(n, n) * 2.0;
            let g = self.kernel.grad(x_ig, r, self.h) * m;
            let mut acc = PairAcc {
                accel: (pi + refl * pm[j] * refl) * g * mass[j],
                ..PairAcc::default()
            };
            if pairs {
                let wk = self.w_on_the_fly(r, m);
                let v_ij = vel[i] - wall.ghost_velocity(vel[j]);
                let ctx = self.pair_ctx(&a, (i, j), (x_ig, r), v_ij, g, wk, m, true);
                let sj = self.effects.mirror_scratch(&self.scratch(j), n);
                self.effects.pair(&ctx, &si, &sj, &mut acc);
            }
            f(Partner::Ghost(w, j), &acc);
        });
        if self.dum.active() {
            self.dummy_pairs_of::<MASKS, G>(i, vel, (pairs, masked), &mut f);
        }
    }

    /// The dummies' pairs of [`Self::pairs_of`], out of line so the rows of a run without
    /// dummy walls keep their inlined loop.
    #[inline(never)]
    fn dummy_pairs_of<const MASKS: bool, G: FnMut(Partner, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        (pairs, masked): (bool, bool),
        f: &mut G,
    ) {
        let pi = self.de.pmat[i];
        let si = self.scratch(i);
        self.for_each_dummy(i, |w, d, x_id, r| {
            let m = if MASKS { self.dummy_factor(i, d) } else { 1.0 };
            if MASKS && m == 0.0 && !masked {
                return;
            }
            let g = self.kernel.grad(x_id, r, self.h) * m;
            let m_d = self.dummy_mass(d);
            let mut acc = PairAcc {
                accel: (pi + self.dum.pm[d]) * g * m_d,
                ..PairAcc::default()
            };
            if pairs {
                let wk = self.w_on_the_fly(r, m);
                let near = self.dum.near[d] as usize;
                let ctx = PairCtx {
                    j: near,
                    m_j: m_d,
                    rho_j: self.dum.rho[d],
                    ..self.pair_ctx(
                        &self.pair_arrays(vel),
                        (i, near),
                        (x_id, r),
                        vel[i] - self.dum.vel[d],
                        g,
                        wk,
                        m,
                        true,
                    )
                };
                let sj = self
                    .effects
                    .mirror_scratch(&self.scratch(near), self.geometry[w].normal);
                self.effects.pair(&ctx, &si, &sj, &mut acc);
            }
            f(Partner::Dummy(w, d), &acc);
        });
    }

    /// Row i of the momentum pass: dv_i/dt (pairs, then effect `finish`), the XSPH velocity and
    /// the largest |μ_ij| of the viscosity (for the next time step); writes the force on i from
    /// each wall's ghosts, and (with the energy equation) each neighbour's `a_ij` into `slots`.
    #[inline]
    pub(super) fn row_momentum(
        &self,
        i: usize,
        t: f64,
        wall_force: &mut [Vector],
        slots: &mut [Vector],
    ) -> (Vector, Vector, f64) {
        let mut a = Vector::ZERO;
        let mut xs = Vector::ZERO;
        let mut mu = 0.0f64;
        let m_i = self.de.mass[i];
        self.for_each_pair(i, &self.st.velocity, |p, acc| {
            a += acc.accel;
            if X::ENERGY
                && let Partner::Real(_, k) = p
            {
                slots[k] = acc.accel;
            }
            if X::XSPH {
                xs += acc.xsph;
            }
            if X::SIGNAL {
                // `f64::max` without its NaN handling (μ starts at 0, never NaN).
                if acc.mu > mu {
                    mu = acc.mu;
                }
            }
            if let Partner::Ghost(w, _) | Partner::Dummy(w, _) = p {
                wall_force[w] += acc.accel * m_i;
            }
        });
        if self.hourglass > 0.0 {
            a += self.hourglass_accel(i);
        }
        if X::FINISH {
            let ctx = self.particle_ctx(i, t, self.de.pressure[i]);
            self.effects.finish(&ctx, &mut a);
        }
        (a, xs, mu)
    }
}
