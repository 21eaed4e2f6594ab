//! Point-wise constitutive formulas used by the passes (each documented with its equation).

use crate::math::{Matrix, Stress, at};

/// Strain rate and spin from the velocity gradient `L = ∂v^α/∂x^β` (PHYSICS.md A.7):
/// `ε̇ = ½(L + Lᵀ)`, `Ω = ½(L − Lᵀ)`. Returns (ε̇_xx, ε̇_yy, ε̇_xy, Ω_xy) \[1/s\], with
/// `Ω_xy = ½(∂v_x/∂y − ∂v_y/∂x)`; plane strain: ε̇_zz = 0.
#[inline]
pub fn strain_rate_and_spin(l: &Matrix) -> (f64, f64, f64, f64) {
    let (lxx, lxy, lyx, lyy) = (at(l, 0, 0), at(l, 0, 1), at(l, 1, 0), at(l, 1, 1));
    (lxx, lyy, 0.5 * (lxy + lyx), 0.5 * (lxy - lyx))
}

/// Jaumann-rate Hooke law for the deviatoric stress in plane strain, with S_zz kept
/// (paper Eq. 5; PHYSICS.md A.8):
///
/// ```text
/// dS_xx/dt = 2G(ε̇_xx − ε̇_v/3) + 2 S_xy w
/// dS_yy/dt = 2G(ε̇_yy − ε̇_v/3) − 2 S_xy w
/// dS_xy/dt = 2G ε̇_xy + w (S_yy − S_xx)
/// dS_zz/dt = −(2G/3) ε̇_v
/// ```
/// with `w = Ω_xy` and `ε̇_v = ε̇_xx + ε̇_yy`. Together with an EOS whose slope is the 3-D bulk
/// modulus K this reproduces plane-strain Hooke's law exactly. Units: G \[Pa\], rates \[Pa/s\].
/// Sign: tension-positive.
///
/// ```
/// use iksph::{Matrix, Stress, Vector, physics::jaumann_rate};
/// // Rigid rotation v = ω × x (ω = 1 rad/s): L = [[0, −1], [1, 0]] rotates S without stretching.
/// let l = Matrix::from_cols(Vector::new(0.0, 1.0), Vector::new(-1.0, 0.0));
/// let s = Stress::new(1.0, -1.0, 0.0, 0.0);
/// let ds = jaumann_rate(&s, &l, 1e9);
/// assert_eq!((ds.xx, ds.yy, ds.zz), (0.0, 0.0, 0.0));
/// assert_eq!(ds.xy, 2.0);  // dS_xy/dt = ω (S_xx − S_yy) for a counter-clockwise spin
/// ```
#[inline]
pub fn jaumann_rate(s: &Stress, l: &Matrix, shear_modulus: f64) -> Stress {
    let (exx, eyy, exy, w) = strain_rate_and_spin(l);
    let ev3 = (exx + eyy) / 3.0;
    let g2 = 2.0 * shear_modulus;
    Stress {
        xx: g2 * (exx - ev3) + 2.0 * s.xy * w,
        yy: g2 * (eyy - ev3) - 2.0 * s.xy * w,
        xy: g2 * exy + w * (s.yy - s.xx),
        zz: -g2 * ev3,
    }
}

/// Objective (Hughes–Winget-type) update of the deviatoric stress over one step dt, consistent
/// with [`jaumann_rate`] to second order and exactly invariant-preserving under rigid spin:
///
/// `S^{n+1} = Q (Q S^n Qᵀ + dt · 2G dev ε̇) Qᵀ`, with `Q` the in-plane rotation by `−Ω_xy dt/2`,
/// and `dev ε̇ = (ε̇_xx − ε̇_v/3, ε̇_yy − ε̇_v/3, ε̇_xy, −ε̇_v/3)`.
///
/// Forward-Euler integration of the rotation terms of the Jaumann rate would grow |S| by
/// `√(1 + (2Ω dt)²)` per step (+0.9 % in J2 over a quarter turn at Ω dt = 1.4e-3); this update
/// keeps p and J2 of a spinning body constant to round-off. Units: as [`jaumann_rate`].
///
/// ```
/// use iksph::{Matrix, Stress, Vector, physics::jaumann_update};
/// let l = Matrix::from_cols(Vector::new(0.0, 1.0), Vector::new(-1.0, 0.0)); // spin ω = 1 rad/s
/// let s0 = Stress::new(1.0, -1.0, 0.5, 0.0);
/// let mut s = s0;
/// for _ in 0..1000 { s = jaumann_update(&s, &l, 1e9, std::f64::consts::FRAC_PI_2 / 1000.0); }
/// let expect = s0.rotated(std::f64::consts::FRAC_PI_2);
/// assert!((s.xx - expect.xx).abs() < 1e-12 && (s.xy - expect.xy).abs() < 1e-12);
/// ```
#[inline]
pub fn jaumann_update(s: &Stress, l: &Matrix, shear_modulus: f64, dt: f64) -> Stress {
    let (exx, eyy, exy, w) = strain_rate_and_spin(l);
    let ev3 = (exx + eyy) / 3.0;
    let g2dt = 2.0 * shear_modulus * dt;
    let half = -0.5 * w * dt;
    let r = s.rotated(half);
    let r = Stress {
        xx: r.xx + g2dt * (exx - ev3),
        yy: r.yy + g2dt * (eyy - ev3),
        xy: r.xy + g2dt * exy,
        zz: r.zz - g2dt * ev3,
    };
    r.rotated(half)
}
