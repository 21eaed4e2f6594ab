//! Monaghan / Gray artificial stress against the tensile instability.

use super::{Effect, PairAcc, PairCtx, ParticleCtx};
use crate::error::{Result, in_range, positive};
use crate::math::Vector;

/// Artificial stress of Monaghan (2000) and Gray, Monaghan & Swift (2001) (PHYSICS.md A.10).
///
/// Per particle, in the principal frame of σ = −pI + S (tension-positive):
/// `R̄_k = −ε σ̄_k/ρ²` if `σ̄_k > 0`, else 0, and `R = Σ_k R̄_k n_k⊗n_k`. The pair term
/// `dv_i/dt += Σ_j m_j f_ij^n (R_i + R_j)·∇_iW_ij`, `f_ij = W(r_ij)/W(Δp)` with Δp the initial
/// spacing, adds a small repulsion between particles in tension and removes the clumping
/// instability. Defaults ε = 0.3, n = 4 (PySPH). Units: R \[m⁵/(kg s²)\] = \[Pa/(kg/m³)²\].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ArtificialStress {
    eps: f64,
    n: i32,
}

impl ArtificialStress {
    /// Artificial stress with 0 ≤ ε ≤ 1 and exponent n ≥ 1.
    pub fn new(eps: f64, n: i32) -> Result<Self> {
        in_range(
            "artificial_stress_epsilon",
            eps,
            0.0,
            1.0,
            "must be in [0, 1]",
        )?;
        positive("artificial_stress_exponent", n as f64)?;
        Ok(Self { eps, n })
    }
}

impl Default for ArtificialStress {
    fn default() -> Self {
        Self { eps: 0.3, n: 4 }
    }
}

/// R as (xx, yy, xy).
pub type RTensor = [f64; 3];

impl Effect for ArtificialStress {
    type Scratch = RTensor;
    const PREPARE: bool = true;
    const PAIR: bool = true;
    const NEEDS_W: bool = true;

    #[inline]
    fn prepare(&self, p: &ParticleCtx, r: &mut RTensor) {
        let pr = p.principal;
        let k = -self.eps / (p.density * p.density);
        let ra = if pr.major > 0.0 { k * pr.major } else { 0.0 };
        let rb = if pr.minor > 0.0 { k * pr.minor } else { 0.0 };
        let (s, c) = pr.angle.sin_cos();
        *r = [
            c * c * ra + s * s * rb,
            s * s * ra + c * c * rb,
            s * c * (ra - rb),
        ];
    }

    #[inline]
    fn pair(&self, c: &PairCtx, ri: &RTensor, rj: &RTensor, acc: &mut PairAcc) {
        let f = (c.w / c.w_ref).powi(self.n);
        let (xx, yy, xy) = (ri[0] + rj[0], ri[1] + rj[1], ri[2] + rj[2]);
        let g = c.grad_w;
        acc.accel += Vector::new(xx * g.x + xy * g.y, xy * g.x + yy * g.y) * (c.m_j * f);
    }

    #[inline]
    fn mirror_scratch(&self, r: &RTensor, n: Vector) -> RTensor {
        // M R M with M = I − 2 n⊗n.
        let m = crate::math::Matrix::IDENTITY - crate::math::outer(n, n) * 2.0;
        let t = crate::math::Matrix::from_cols(Vector::new(r[0], r[2]), Vector::new(r[2], r[1]));
        let o = m * t * m;
        [o.x_axis.x, o.y_axis.y, o.y_axis.x]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Stress;

    fn ctx(stress: Stress) -> ParticleCtx {
        ParticleCtx {
            i: 0,
            time: 0.0,
            position: Vector::ZERO,
            velocity: Vector::ZERO,
            density: 2000.0,
            pressure: -stress.mean(),
            stress,
            principal: stress.principal(),
            mass: 1.0,
            h: 1.0,
            dx: 1.0,
        }
    }

    fn r(stress: Stress) -> RTensor {
        let mut r = RTensor::default();
        ArtificialStress::default().prepare(&ctx(stress), &mut r);
        r
    }

    #[test]
    fn tension_only_and_rotated_with_the_principal_frame() {
        let k = -0.3 / (2000.0 * 2000.0);
        // Uniaxial tension along x: R_xx = −ε σ/ρ², nothing else.
        let a = r(Stress::new(1e6, 0.0, 0.0, 0.0));
        assert!((a[0] - k * 1e6).abs() < 1e-15 && a[1].abs() < 1e-15 && a[2].abs() < 1e-15);
        // Compression gets no artificial stress.
        assert_eq!(r(Stress::new(-1e6, -2e6, 0.0, 0.0)), [0.0, 0.0, 0.0]);
        // The same tension rotated by 45°: R = k σ n⊗n with n = (1, 1)/√2.
        let b = r(Stress::new(1e6, 0.0, 0.0, 0.0).rotated(std::f64::consts::FRAC_PI_4));
        for (got, want) in b.iter().zip([0.5, 0.5, 0.5]) {
            assert!(
                (got - k * 1e6 * want).abs() < 1e-12 * (k * 1e6).abs(),
                "{b:?}"
            );
        }
    }

    #[test]
    fn mirrored_scratch_flips_shear_for_a_wall_normal_to_y() {
        let m = ArtificialStress::default().mirror_scratch(&[1.0, 2.0, 3.0], Vector::Y);
        assert_eq!(m, [1.0, 2.0, -3.0]);
    }
}
