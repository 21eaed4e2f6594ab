//! Smoothing kernels W(r, h) in 2-D.
//!
//! Convention (PHYSICS.md §0): `∇_i W_ij = (dW/dr)(r_ij) · x_ij / r_ij` with `x_ij = x_i − x_j`.
//! Since `dW/dr < 0`, this vector points from i towards j. The support radius is stored
//! explicitly as `SUPPORT · h` so the "h" conventions of different codes cannot be mixed up
//! (PHYSICS.md A.2).

use crate::math::Vector;
use std::f64::consts::PI;

/// A radially symmetric smoothing kernel. Called per pair, so it is infallible and inlined.
///
/// `SUPPORT` is a constant (in units of h) so that the neighbour-search radius folds at compile
/// time; this rules out `dyn Kernel` on purpose.
///
/// # Implementing a kernel
/// ```
/// use iksph::kernel::Kernel;
/// /// Top-hat-like quadratic kernel, normalised in 2-D over r < h (for illustration only).
/// #[derive(Copy, Clone, Debug, Default)]
/// struct Quadratic;
/// impl Kernel for Quadratic {
///     const SUPPORT: f64 = 1.0;
///     fn w(&self, r: f64, h: f64) -> f64 {
///         let q = r / h;
///         if q < 1.0 { 2.0 / (std::f64::consts::PI * h * h) * (1.0 - q * q) } else { 0.0 }
///     }
///     fn dw_dr(&self, r: f64, h: f64) -> f64 {
///         let q = r / h;
///         if q < 1.0 { -4.0 * q / (std::f64::consts::PI * h * h * h) } else { 0.0 }
///     }
/// }
/// assert_eq!(Quadratic.w(1.0, 1.0), 0.0);
/// ```
pub trait Kernel: Copy + Send + Sync + 'static {
    /// Support radius in units of h: W = 0 for r ≥ SUPPORT · h.
    const SUPPORT: f64;
    /// Kernel value W(r, h) \[1/m²\].
    fn w(&self, r: f64, h: f64) -> f64;
    /// Radial derivative dW/dr \[1/m³\] (≤ 0 for a monotone kernel).
    fn dw_dr(&self, r: f64, h: f64) -> f64;
    /// Gradient `∇_i W_ij` for `x_ij = x_i − x_j`, `r = |x_ij|` \[1/m³\]; zero at r = 0.
    #[inline]
    fn grad(&self, x_ij: Vector, r: f64, h: f64) -> Vector {
        if r > 0.0 {
            x_ij * (self.dw_dr(r, h) / r)
        } else {
            Vector::ZERO
        }
    }
}

/// Cubic B-spline (M4) kernel, 2-D (PHYSICS.md A.1; Monaghan & Lattanzio 1985; Liu & Liu 2003).
///
/// `W = α_D f(q)`, `q = r/h`, `α_D = 10/(7π h²)`, with
/// `f = 1 − 1.5q² + 0.75q³` on \[0, 1), `0.25(2 − q)³` on \[1, 2), 0 beyond. Support 2h.
/// This is the paper's Eq. (2) (printed there with typographical errors).
///
/// ```
/// use iksph::kernel::{CubicSpline, Kernel};
/// let h = 1.0e-3;
/// // f(0) = 1, so W(0) = 10 / (7π h²):
/// assert!((CubicSpline.w(0.0, h) - 10.0 / (7.0 * std::f64::consts::PI * h * h)).abs() < 1e-6);
/// assert_eq!(CubicSpline.w(2.0 * h, h), 0.0);
/// ```
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    const SUPPORT: f64 = 2.0;

    #[inline]
    fn w(&self, r: f64, h: f64) -> f64 {
        let q = r * (1.0 / h); // 1/h is hoisted out of the pair loops: no division per pair
        let a = 10.0 / (7.0 * PI * h * h);
        if q < 1.0 {
            a * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            a * 0.25 * t * t * t
        } else {
            0.0
        }
    }

    #[inline]
    fn dw_dr(&self, r: f64, h: f64) -> f64 {
        let q = r * (1.0 / h);
        let a = 10.0 / (7.0 * PI * h * h * h);
        if q < 1.0 {
            a * (-3.0 * q + 2.25 * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            a * (-0.75 * t * t)
        } else {
            0.0
        }
    }
}

/// Wendland C2 kernel, 2-D (PHYSICS.md A.2; Wendland 1995, Dehnen & Aly 2012).
///
/// `W = α_D (1 − q/2)⁴ (2q + 1)`, `0 ≤ q < 2`, `α_D = 7/(4π h²)`; support 2h.
/// Its gradient `∇_i W_ij = −(5α_D/h²)(1 − q/2)³ x_ij` has no 1/r singularity, and it is free of
/// the pairing instability for large neighbour counts.
///
/// ```
/// use iksph::kernel::{Kernel, WendlandC2};
/// let h = 1.0;
/// assert!((WendlandC2.w(0.0, h) - 7.0 / (4.0 * std::f64::consts::PI)).abs() < 1e-12);
/// assert_eq!(WendlandC2.w(2.0, h), 0.0);
/// ```
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    const SUPPORT: f64 = 2.0;

    #[inline]
    fn w(&self, r: f64, h: f64) -> f64 {
        let q = r * (1.0 / h);
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            let t2 = t * t;
            7.0 / (4.0 * PI * h * h) * t2 * t2 * (2.0 * q + 1.0)
        } else {
            0.0
        }
    }

    #[inline]
    fn dw_dr(&self, r: f64, h: f64) -> f64 {
        let q = r * (1.0 / h);
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            -5.0 * 7.0 / (4.0 * PI * h * h * h) * t * t * t * q
        } else {
            0.0
        }
    }

    #[inline]
    fn grad(&self, x_ij: Vector, r: f64, h: f64) -> Vector {
        let q = r * (1.0 / h);
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            x_ij * (-5.0 * 7.0 / (4.0 * PI * h * h * h * h) * t * t * t)
        } else {
            Vector::ZERO
        }
    }
}
