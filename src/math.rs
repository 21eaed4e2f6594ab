//! Vectors, plane-strain stress tensors and principal stresses.
//!
//! This module is the **only** place that names the spatial dimension: [`Vector`] and [`Matrix`]
//! are aliases of glam's 2-D double-precision types, and [`Stress`] is the plane-strain stress
//! (in-plane components plus the out-of-plane normal component `zz`). A 3-D port changes these
//! aliases and the tensor type; the passes are written against them.
//!
//! Sign convention (see `docs/notation.md`): stresses are **tension-positive** (Cauchy),
//! `σ = −p I + S` with `p > 0` in compression.

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Sub};

/// Position / velocity / force vector \[m, m/s, N …\]. The dimension is named only here.
pub type Vector = glam::DVec2;
/// In-plane second-order tensor (velocity gradient, kernel correction). glam stores it
/// column-major: `m.x_axis` is the first column, so the component (row a, column b) is
/// `m.col(b)[a]`.
pub type Matrix = glam::DMat2;
/// Number of spatial dimensions of the particle motion.
pub const DIM: usize = 2;

/// Outer product `u ⊗ g` (component `(a, b) = u_a g_b`).
#[inline]
pub fn outer(u: Vector, g: Vector) -> Matrix {
    Matrix::from_cols(u * g.x, u * g.y)
}

/// Component `(row, col)` of a [`Matrix`].
#[inline]
pub fn at(m: &Matrix, row: usize, col: usize) -> f64 {
    m.col(col)[row]
}

/// Symmetric plane-strain stress (or stress-like) tensor with the out-of-plane normal component.
///
/// In plane strain `σ_xz = σ_yz = 0`, so four numbers describe the tensor: `xx`, `yy`, `xy` and
/// `zz`. For the deviatoric stress `S` the trace `xx + yy + zz` is zero; `zz` must be kept
/// (PHYSICS.md A.8: dropping it turns the effective Lamé constant into λ − G/3). Units: Pa.
#[derive(Copy, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stress {
    /// σ_xx \[Pa\].
    pub xx: f64,
    /// σ_yy \[Pa\].
    pub yy: f64,
    /// σ_xy = σ_yx \[Pa\].
    pub xy: f64,
    /// σ_zz, out of plane \[Pa\].
    pub zz: f64,
}

impl Stress {
    /// The zero tensor.
    pub const ZERO: Stress = Stress {
        xx: 0.0,
        yy: 0.0,
        xy: 0.0,
        zz: 0.0,
    };

    /// Tensor from its four plane-strain components \[Pa\].
    pub const fn new(xx: f64, yy: f64, xy: f64, zz: f64) -> Self {
        Self { xx, yy, xy, zz }
    }

    /// Isotropic tensor `s I` (s tension-positive).
    pub const fn isotropic(s: f64) -> Self {
        Self::new(s, s, 0.0, s)
    }

    /// Trace `xx + yy + zz`.
    #[inline]
    pub fn trace(&self) -> f64 {
        self.xx + self.yy + self.zz
    }

    /// Mean stress `tr/3` (tension-positive; the pressure is its negative).
    #[inline]
    pub fn mean(&self) -> f64 {
        self.trace() / 3.0
    }

    /// Deviatoric part `σ − (tr σ / 3) I`.
    #[inline]
    pub fn deviator(&self) -> Stress {
        let m = self.mean();
        Stress::new(self.xx - m, self.yy - m, self.xy, self.zz - m)
    }

    /// Second invariant of the deviator, `J2 = ½ s:s` \[Pa²\].
    #[inline]
    pub fn j2(&self) -> f64 {
        let s = self.deviator();
        0.5 * (s.xx * s.xx + s.yy * s.yy + s.zz * s.zz + 2.0 * s.xy * s.xy)
    }

    /// Total stress `σ = −p I + S` from the deviatoric stress `self` and the pressure `p`.
    #[inline]
    pub fn total(&self, pressure: f64) -> Stress {
        Stress::new(
            self.xx - pressure,
            self.yy - pressure,
            self.xy,
            self.zz - pressure,
        )
    }

    /// In-plane part as a 2×2 [`Matrix`].
    #[inline]
    pub fn in_plane(&self) -> Matrix {
        Matrix::from_cols(Vector::new(self.xx, self.xy), Vector::new(self.xy, self.yy))
    }

    /// Mirror image `M σ M` with `M = I − 2 n⊗n` for a unit normal `n` (Type II ghosts).
    /// For a wall normal to y, `xy` flips sign and the normal components are unchanged.
    #[inline]
    pub fn mirrored(&self, n: Vector) -> Stress {
        let m = Matrix::IDENTITY - outer(n, n) * 2.0;
        let r = m * self.in_plane() * m;
        Stress::new(at(&r, 0, 0), at(&r, 1, 1), at(&r, 0, 1), self.zz)
    }

    /// The tensor rotated in-plane by `angle` radians (counter-clockwise): `Q σ Qᵀ`.
    pub fn rotated(&self, angle: f64) -> Stress {
        let q = Matrix::from_angle(angle);
        let r = q * self.in_plane() * q.transpose();
        Stress::new(at(&r, 0, 0), at(&r, 1, 1), at(&r, 0, 1), self.zz)
    }

    /// `true` if all four components are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.xx.is_finite() && self.yy.is_finite() && self.xy.is_finite() && self.zz.is_finite()
    }

    /// Principal stresses (PHYSICS.md B.1).
    #[inline]
    pub fn principal(&self) -> Principal {
        let c = 0.5 * (self.xx + self.yy);
        let d = 0.5 * (self.xx - self.yy);
        let r = (d * d + self.xy * self.xy).sqrt();
        Principal {
            major: c + r,
            minor: c - r,
            out_of_plane: self.zz,
            angle: 0.5 * (2.0 * self.xy).atan2(self.xx - self.yy),
        }
    }
}

impl Add for Stress {
    type Output = Stress;
    #[inline]
    fn add(self, o: Stress) -> Stress {
        Stress::new(
            self.xx + o.xx,
            self.yy + o.yy,
            self.xy + o.xy,
            self.zz + o.zz,
        )
    }
}

impl AddAssign for Stress {
    #[inline]
    fn add_assign(&mut self, o: Stress) {
        *self = *self + o;
    }
}

impl Sub for Stress {
    type Output = Stress;
    #[inline]
    fn sub(self, o: Stress) -> Stress {
        Stress::new(
            self.xx - o.xx,
            self.yy - o.yy,
            self.xy - o.xy,
            self.zz - o.zz,
        )
    }
}

impl Mul<f64> for Stress {
    type Output = Stress;
    #[inline]
    fn mul(self, s: f64) -> Stress {
        Stress::new(self.xx * s, self.yy * s, self.xy * s, self.zz * s)
    }
}

impl approx::AbsDiffEq for Stress {
    type Epsilon = f64;
    fn default_epsilon() -> f64 {
        f64::EPSILON
    }
    fn abs_diff_eq(&self, o: &Self, eps: f64) -> bool {
        self.xx.abs_diff_eq(&o.xx, eps)
            && self.yy.abs_diff_eq(&o.yy, eps)
            && self.xy.abs_diff_eq(&o.xy, eps)
            && self.zz.abs_diff_eq(&o.zz, eps)
    }
}

impl approx::RelativeEq for Stress {
    fn default_relative_epsilon() -> f64 {
        f64::EPSILON
    }
    fn default_max_relative() -> f64 {
        f64::EPSILON
    }
    fn relative_eq(&self, o: &Self, eps: f64, rel: f64) -> bool {
        self.xx.relative_eq(&o.xx, eps, rel)
            && self.yy.relative_eq(&o.yy, eps, rel)
            && self.xy.relative_eq(&o.xy, eps, rel)
            && self.zz.relative_eq(&o.zz, eps, rel)
    }
}

/// Principal stresses of a plane-strain tensor, tension-positive (PHYSICS.md B.1).
///
/// `major = σ_c + R` is the most tensile in-plane principal stress, `minor = σ_c − R` the most
/// compressive, with `σ_c = (σ_xx+σ_yy)/2` and `R = √(((σ_xx−σ_yy)/2)² + σ_xy²)`; `out_of_plane`
/// is σ_zz, the third principal stress. `angle` is the direction of `major`, measured
/// counter-clockwise from x \[rad\].
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Principal {
    /// Larger in-plane principal stress σ_a \[Pa\].
    pub major: f64,
    /// Smaller in-plane principal stress σ_b \[Pa\].
    pub minor: f64,
    /// Out-of-plane principal stress σ_zz \[Pa\].
    pub out_of_plane: f64,
    /// Direction of `major` from the x axis \[rad\].
    pub angle: f64,
}

impl Principal {
    /// The principal stresses of `k σ` for k > 0: each value times k, the directions kept.
    #[inline]
    pub fn scaled(self, k: f64) -> Self {
        Self {
            major: self.major * k,
            minor: self.minor * k,
            out_of_plane: self.out_of_plane * k,
            angle: self.angle,
        }
    }
    /// Largest of the three principal stresses (3-D-consistent mode of PHYSICS.md B.1).
    #[inline]
    pub fn max3(&self) -> f64 {
        self.major.max(self.out_of_plane)
    }
    /// Smallest of the three principal stresses.
    #[inline]
    pub fn min3(&self) -> f64 {
        self.minor.min(self.out_of_plane)
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, well-mixed deterministic generator (fissure
/// sets, jittered packings); the same seed gives the same numbers on every machine.
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    /// Uniform in [0, 1).
    pub(crate) fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn principal_reconstructs_tensor() {
        let s = Stress::new(3.0e6, -1.0e6, 2.0e6, 0.5e6);
        let p = s.principal();
        let back = Stress::new(p.major, p.minor, 0.0, s.zz).rotated(p.angle);
        assert_relative_eq!(back, s, max_relative = 1e-12, epsilon = 1e-6);
    }

    #[test]
    fn mirror_about_y_normal_flips_shear_only() {
        let s = Stress::new(1.0, 2.0, 3.0, 4.0);
        let m = s.mirrored(Vector::Y);
        assert_eq!(m, Stress::new(1.0, 2.0, -3.0, 4.0));
    }

    #[test]
    fn j2_is_rotation_invariant() {
        let s = Stress::new(3.0, -1.0, 2.0, 0.5);
        assert_relative_eq!(s.j2(), s.rotated(0.7).j2(), max_relative = 1e-12);
    }
}
