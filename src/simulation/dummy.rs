//! Dummy-lattice walls ([`WallModel::Dummy`](crate::boundary::WallModel::Dummy)): where the
//! dummies are and the state interpolated at their mirror points.
//!
//! Per dummy wall w, a grid of dummies `(a, k)`, a ∈ [a0, a0 + na), k ∈ [0, layers):
//! `x_d = p_w + (φ_w + a Δx) t_w − (k + ½) Δx n_w`, with p_w the wall's point, n_w its normal
//! into the material, t_w = (−n_y, n_x) and φ_w the tangential phase fixed at build (the real
//! particle nearest the wall then has a dummy at its mirror position). Layers run while
//! `(k + ½) Δx` is inside the support. The grid covers the tangential extent of the real
//! particles within the support of the wall, widened by the support.
//!
//! Once per step (positions x^n): the real particles near the wall are sorted by their
//! tangential coordinate, and each dummy gets the linear moving-least-squares weights w_dj
//! (`mls_weights`: exact for linear fields; Shepard's `V_j W_j / Σ V_j W_j` where too few
//! particles make it ill-posed) of the real particles within the support of its mirror point
//! `x_m = x_d + 2 (k + ½) Δx n`, its density `ρ_d = Σ_j w_dj ρ_j` and the index of the real
//! particle of largest weight (whose failure mode, signal speed and effect scratch it
//! borrows). Per evaluation, its velocity is the slip rule applied to `Σ_j w_dj v_j`, and its
//! stress term `P_d = M (Σ_j w_dj ρ_j² P_j) M / ρ_d²` with `M = I − 2 n⊗n` (P_j = σ_j/ρ_j², or
//! σ_j B_j/ρ_j² with the corrected momentum). Everything is serial and in a fixed order, so the
//! result does not depend on the thread count; the buffers are reserved at build, so a step
//! does not allocate.

use super::Simulation;
use crate::boundary::WallGeometry;
use crate::coupling::Coupling;
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::failure::FailureCriterion;
use crate::kernel::Kernel;
use crate::math::{Matrix, Vector, outer};
use crate::neighbour::NeighbourSearch;

/// The dummy grid of one wall.
#[derive(Copy, Clone, Debug, Default)]
pub(super) struct Grid {
    /// First tangential index.
    a0: i64,
    /// Tangential count (0: not a dummy wall, or nothing near it).
    na: usize,
    /// Index of the wall's first dummy in the per-dummy arrays.
    base: usize,
}

/// Dummy state of every dummy wall (all empty when no wall is a dummy wall).
#[derive(Clone, Debug, Default)]
pub(super) struct Dummies {
    /// Per wall (mirror walls get an empty grid).
    grids: Vec<Grid>,
    /// Tangential phase φ_w per wall \[m\], in [0, Δx).
    phase: Vec<f64>,
    /// Layers behind every dummy wall.
    layers: usize,
    /// Interpolated density (0: no real particle near the mirror point, the dummy is absent).
    pub rho: Vec<f64>,
    /// Velocity at the force evaluation (from v^{n−1/2}, the walls at t_n).
    pub vel: Vec<Vector>,
    /// Velocity from v^{n+1/2} (the energy pass, then the rate evaluation).
    pub vel_new: Vec<Vector>,
    /// Stress term P_d.
    pub pm: Vec<Matrix>,
    /// The real particle of largest weight.
    pub near: Vec<u32>,
    /// Interpolation weights, CSR by dummy.
    woff: Vec<u32>,
    wts: Vec<(u32, f64)>,
    /// Scratch: (tangential coordinate − φ, index) of the real particles near one wall.
    set: Vec<(f64, u32)>,
}

impl Dummies {
    /// `true` when some wall is a dummy wall.
    #[inline]
    pub fn active(&self) -> bool {
        !self.grids.is_empty()
    }

    /// Reserve every buffer to twice its present length plus 64 (so later steps, whose dummy
    /// counts move by a few as the particles move, do not allocate).
    fn reserve(&mut self) {
        fn twice<T>(v: &mut Vec<T>) {
            // Capacity ≥ 2 len + 64.
            v.reserve(v.len() + 64);
        }
        twice(&mut self.rho);
        twice(&mut self.vel);
        twice(&mut self.vel_new);
        twice(&mut self.pm);
        twice(&mut self.near);
        twice(&mut self.woff);
        twice(&mut self.wts);
        twice(&mut self.set);
    }
}

/// Turn the raw weights `V_j W(x_m − x_j)` (summing to `sum` > 0) into linear moving-least-
/// squares weights, `w_j = V_j W_j pᵀ(x_j − x_m) A⁻¹ e₁` with `p(Δ) = (1, Δ/h)` and
/// `A = Σ_j V_j W_j p pᵀ`, which interpolate linear fields exactly (a one-sided support at a
/// wall biases the Shepard average toward the interior); the Shepard weights `V_j W_j / Σ`
/// where A is ill-conditioned (fewer than three particles, or all on a line).
fn mls_weights(wts: &mut [(u32, f64)], x: &[Vector], xm: Vector, h: f64, sum: f64) {
    use glam::{DMat3, DVec3};
    let p = |j: u32| {
        let d = (x[j as usize] - xm) / h;
        DVec3::new(1.0, d.x, d.y)
    };
    let a = wts.iter().fold(DMat3::ZERO, |acc, &(j, wj)| {
        let q = p(j);
        acc + DMat3::from_cols(q * q.x, q * q.y, q * q.z) * wj
    });
    let det = a.determinant();
    if wts.len() >= 3 && det.is_finite() && det > 1e-6 * sum * sum * sum {
        let c = a.inverse().col(0);
        for e in wts.iter_mut() {
            e.1 *= p(e.0).dot(c);
        }
    } else {
        for e in wts.iter_mut() {
            e.1 /= sum;
        }
    }
}

/// Position of dummy (a, k) of a wall.
#[inline]
fn dummy_position(g: &WallGeometry, phase: f64, a: i64, k: usize, dx: f64) -> Vector {
    g.point + g.tangent() * (phase + a as f64 * dx) - g.normal * ((k as f64 + 0.5) * dx)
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
    /// Set up the dummy state at build (the phases from the initial positions, the buffers
    /// reserved); nothing when no wall is a dummy wall.
    pub(super) fn init_dummies(&mut self) {
        if !self
            .walls
            .iter()
            .any(|w| w.model() == crate::boundary::WallModel::Dummy)
        {
            return;
        }
        self.set_geometry(0.0);
        let dx = self.dx;
        let x = &self.st.position;
        let mut d = Dummies {
            layers: ((self.support / dx - 0.5).ceil().max(1.0)) as usize,
            ..Dummies::default()
        };
        for g in &self.geometry {
            // The phase of the real particle nearest the wall (the first of equals).
            let nearest = x
                .iter()
                .map(|&p| (g.distance(p).abs(), (p - g.point).dot(g.tangent())))
                .fold((f64::INFINITY, 0.0), |b, c| if c.0 < b.0 { c } else { b });
            d.phase.push(nearest.1.rem_euclid(dx));
            d.grids.push(Grid::default());
        }
        self.dum = d;
        self.locate_dummies();
        self.dum.reserve();
    }

    /// Once per step, at x^n: the grids, the interpolation weights, the densities and the nearest
    /// real particle of every dummy.
    pub(super) fn locate_dummies(&mut self) {
        let mut d = std::mem::take(&mut self.dum);
        let (x, rho, mass) = (&self.st.position, &self.st.density, &self.de.mass);
        let (dx, support, h) = (self.dx, self.support, self.h);
        let reach = (d.layers as f64 - 0.5) * dx + support;
        d.rho.clear();
        d.near.clear();
        d.woff.clear();
        d.wts.clear();
        d.woff.push(0);
        for (w, g) in self.geometry.iter().enumerate() {
            d.grids[w] = Grid {
                base: d.rho.len(),
                ..Grid::default()
            };
            if !g.dummy {
                continue;
            }
            let (t, phase) = (g.tangent(), d.phase[w]);
            d.set.clear();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (j, &p) in x.iter().enumerate() {
                let dj = g.distance(p);
                if dj > -support && dj < reach {
                    let s = (p - g.point).dot(t) - phase;
                    d.set.push((s, j as u32));
                    if dj < support {
                        lo = lo.min(s);
                        hi = hi.max(s);
                    }
                }
            }
            if lo > hi {
                continue;
            }
            d.set
                .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let a0 = ((lo - support) / dx).floor() as i64;
            let a1 = ((hi + support) / dx).ceil() as i64;
            d.grids[w].a0 = a0;
            d.grids[w].na = (a1 - a0 + 1) as usize;
            for a in a0..=a1 {
                for k in 0..d.layers {
                    let depth = (k as f64 + 0.5) * dx;
                    let xm = dummy_position(g, phase, a, k, dx) + g.normal * (2.0 * depth);
                    let sm = a as f64 * dx;
                    let first = d.set.partition_point(|e| e.0 < sm - support);
                    let start = d.wts.len();
                    let (mut sum, mut best) = (0.0, (0.0, 0u32));
                    for &(s, j) in &d.set[first..] {
                        if s > sm + support {
                            break;
                        }
                        let r = (xm - x[j as usize]).length();
                        if r < support {
                            let wk = self.kernel.w(r, h);
                            let wj = wk * mass[j as usize] / rho[j as usize];
                            if wj > 0.0 {
                                d.wts.push((j, wj));
                                sum += wj;
                                if wk > best.0 {
                                    best = (wk, j);
                                }
                            }
                        }
                    }
                    let mut r_d = 0.0;
                    if sum > 0.0 {
                        mls_weights(&mut d.wts[start..], x, xm, h, sum);
                        for e in &d.wts[start..] {
                            r_d += e.1 * rho[e.0 as usize];
                        }
                    }
                    d.rho.push(r_d);
                    d.near.push(best.1);
                    d.woff.push(d.wts.len() as u32);
                }
            }
        }
        let n = d.rho.len();
        d.vel.resize(n, Vector::ZERO);
        d.vel_new.resize(n, Vector::ZERO);
        d.pm.resize(n, Matrix::ZERO);
        self.dum = d;
    }

    /// The dummies' velocities from the real velocities `v` and the present wall geometry,
    /// into `vel` (`new = false`) or `vel_new`.
    pub(super) fn dummy_velocities(&mut self, new: bool) {
        let mut d = std::mem::take(&mut self.dum);
        let v = &self.st.velocity;
        let out = if new { &mut d.vel_new } else { &mut d.vel };
        for (w, g) in self.geometry.iter().enumerate() {
            let grid = d.grids[w];
            let ids = grid.base..grid.base + grid.na * d.layers;
            for (k, o) in ids.clone().zip(&mut out[ids]) {
                let span = d.woff[k] as usize..d.woff[k + 1] as usize;
                let vt = d.wts[span]
                    .iter()
                    .fold(Vector::ZERO, |acc, &(j, wj)| acc + v[j as usize] * wj);
                *o = g.ghost_velocity(vt);
            }
        }
        self.dum = d;
    }

    /// The dummies' stress terms P_d from the real particles' (after the particle pass).
    pub(super) fn dummy_stresses(&mut self) {
        let mut d = std::mem::take(&mut self.dum);
        let (pm, rho) = (&self.de.pmat, &self.st.density);
        for (w, g) in self.geometry.iter().enumerate() {
            let grid = d.grids[w];
            let refl = Matrix::IDENTITY - outer(g.normal, g.normal) * 2.0;
            for k in grid.base..grid.base + grid.na * d.layers {
                if d.rho[k] == 0.0 {
                    continue;
                }
                let span = d.woff[k] as usize..d.woff[k + 1] as usize;
                let s = d.wts[span].iter().fold(Matrix::ZERO, |acc, &(j, wj)| {
                    let r = rho[j as usize];
                    acc + pm[j as usize] * (wj * r * r)
                });
                d.pm[k] = refl * s * refl * (1.0 / (d.rho[k] * d.rho[k]));
            }
        }
        self.dum = d;
    }

    /// Call `f(wall, d, x_id, r_id)` for every present dummy within the support of particle i.
    #[inline]
    pub(super) fn for_each_dummy<G: FnMut(usize, usize, Vector, f64)>(&self, i: usize, mut f: G) {
        let d = &self.dum;
        let (xi, dx, support) = (self.st.position[i], self.dx, self.support);
        for (w, g) in self.geometry.iter().enumerate() {
            let grid = d.grids[w];
            if grid.na == 0 {
                continue;
            }
            let di = g.distance(xi);
            if di >= support {
                continue;
            }
            let phase = d.phase[w];
            let si = (xi - g.point).dot(g.tangent()) - phase;
            let a_lo = (((si - support) / dx).ceil() as i64).max(grid.a0);
            let a_hi = (((si + support) / dx).floor() as i64).min(grid.a0 + grid.na as i64 - 1);
            for k in 0..d.layers {
                if di + (k as f64 + 0.5) * dx >= support {
                    break;
                }
                for a in a_lo..=a_hi {
                    let id = grid.base + (a - grid.a0) as usize * d.layers + k;
                    if d.rho[id] == 0.0 {
                        continue;
                    }
                    let x_id = xi - dummy_position(g, phase, a, k, dx);
                    let r2 = x_id.length_squared();
                    if r2 < support * support {
                        f(w, id, x_id, r2.sqrt());
                    }
                }
            }
        }
    }

    /// Mass of dummy d \[kg/m\]: ρ_d Δx².
    #[inline]
    pub(super) fn dummy_mass(&self, d: usize) -> f64 {
        self.dum.rho[d] * self.dx * self.dx
    }

    /// The factor of the pair (i, dummy d): the coupling's, with the dummy in the failure mode
    /// of its nearest real particle.
    #[inline]
    pub(super) fn dummy_factor(&self, i: usize, d: usize) -> f64 {
        if C::MASKS && self.fracture_on() {
            self.coupling
                .factor(self.fr.mode[i], self.fr.mode[self.dum.near[d] as usize])
        } else {
            1.0
        }
    }
}
