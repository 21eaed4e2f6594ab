//! A circular hole in a uniform far field (Kirsch 1898): how stiff the free surface is where
//! cracks start (issue 15).
//!
//! **Problem.** An elastic plane-strain plate with a hole of radius a, far-field stresses
//! σ_yy = −S (vertical compression, as in the rock tests) and σ_xx = −K0 S. The annulus
//! a ≤ r ≤ R_b = 4a is simulated; a band of particles beyond R_b (3Δx, wider than the kernel's
//! support) moves with Kirsch's exact displacement field ([`kirsch_displacement`]), ramped in
//! with `½(1 − cos πt/T)` over T = 10 R_b/c_P, then held for another T with dynamic relaxation
//! ([`Damping`], γ = c_P/R_b), so the solution inside is the static one of the discrete
//! problem, without the finite-plate error of a plate loaded at its edges.
//!
//! **Measured** (tension-positive stresses, θ from +x): the hoop stress σ_θθ of each particle
//! against Kirsch's at the particle's own position ([`kirsch_stress`]):
//! - *wall*: the mean relative error of the boundary particles (r < a + Δx) within 10° of
//!   θ = 0° or 180°, where |σ_θθ| is largest (−3S for K0 = 0: the compressive concentration);
//! - *crown*: the same within 10° of θ = ±90° (+S for K0 = 0: the tensile stress where the
//!   primary cracks of a hole in compression start);
//! - *profile*: the signed largest relative error along θ = 0, 180° (|y| ≤ Δx/2: the axis's
//!   particles, or the two rows beside it) for r ≤ 3a;
//! - *operator*: the wall error of the SPH operator alone: one step from the exact Kirsch
//!   displacement field given as a velocity field, so the stress is C : ε computed by the
//!   velocity-gradient and continuity sums from exact data (what the operator, not the
//!   solution, contributes).
//!
//! Reference: Kirsch, Z. VDI 42 (1898); displacements e.g. Barber, *Elasticity* (3rd ed.,
//! §8.4.1), κ = 3 − 4ν in plane strain.

use super::{KernelChoice, Knobs};
use crate::effects::{Damping, PrescribedVelocity};
use crate::error::{Error, Result};
use crate::kernel::{CubicSpline, Kernel, WendlandC2};
use crate::material::Elastic;
use crate::math::{Stress, Vector};
use crate::specimen::Specimen;
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

/// How the annulus is filled.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
pub enum HolePacking {
    /// Concentric rings at radii a + (k + ½)Δx, each with round(2πr/Δx) particles: the hole's
    /// wall is a ring (the discretisation a mesh would use).
    Rings,
    /// The square lattice of a specimen's fill (nodes at (i + ½, j + ½)Δx, so the hole's centre
    /// lies between four nodes) with the particles inside the hole removed: a staircase wall.
    Lattice,
}

/// The hole problem's set-up.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Hole {
    /// a / Δx, the particles across the radius (`knobs.dx` is Δx).
    pub radius_over_dx: f64,
    /// Lateral pressure coefficient K0 = σ_xx / σ_yy of the far field.
    pub k0: f64,
    /// Packing of the annulus.
    pub packing: HolePacking,
    /// Numerical knobs (Δx, h/Δx, kernel, correction, Courant).
    pub knobs: Knobs,
}

/// The errors of one hole run (signed relative errors: measured / Kirsch − 1).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct HoleOutcome {
    /// σ_θθ at the boundary particles at θ = 0°, 180° (the largest |σ_θθ|).
    pub wall_error: f64,
    /// σ_θθ at the boundary particles at θ = ±90°.
    pub crown_error: f64,
    /// Signed largest error of σ_θθ along θ = 0°, 180° (|y| ≤ Δx/2) out to r = 3a.
    pub profile_error: f64,
    /// The wall error of the operator alone (one step from the exact field).
    pub operator_wall_error: f64,
    /// Kinetic over strain energy at the end (the static check).
    pub kinetic_ratio: f64,
    /// Particles.
    pub particles: usize,
    /// Steps of the loaded run.
    pub steps: u64,
    /// Wall-clock seconds (both runs).
    pub seconds: f64,
}

/// Kirsch's stresses (σ_rr, σ_θθ, σ_rθ) \[Pa\] at polar (r, θ) around a traction-free hole of
/// radius a in the far field σ_xx = `px`, σ_yy = `py` (tension-positive, no far shear).
pub fn kirsch_stress(a: f64, px: f64, py: f64, r: f64, theta: f64) -> (f64, f64, f64) {
    let (p, q) = (0.5 * (px + py), 0.5 * (px - py));
    let (s2, s4) = ((a / r).powi(2), (a / r).powi(4));
    let (c, s) = ((2.0 * theta).cos(), (2.0 * theta).sin());
    (
        p * (1.0 - s2) + q * (1.0 - 4.0 * s2 + 3.0 * s4) * c,
        p * (1.0 + s2) - q * (1.0 + 3.0 * s4) * c,
        -q * (1.0 + 2.0 * s2 - 3.0 * s4) * s,
    )
}

/// Kirsch's displacement \[m\] at x (hole of radius a centred at the origin) in plane strain
/// (κ = 3 − 4ν, shear modulus G) for the far field σ_xx = `px`, σ_yy = `py`:
/// `u_r = P/(4G) ((κ−1) r + 2a²/r) + Q/(2G) (r + (κ+1) a²/r − a⁴/r³) cos 2θ`,
/// `u_θ = −Q/(2G) (r + (κ−1) a²/r + a⁴/r³) sin 2θ`, P = (px + py)/2, Q = (px − py)/2.
pub fn kirsch_displacement(m: &Elastic, a: f64, px: f64, py: f64, x: Vector) -> Vector {
    let (g, kappa) = (m.shear_modulus(), 3.0 - 4.0 * m.poisson_ratio());
    let (p, q) = (0.5 * (px + py), 0.5 * (px - py));
    let r = x.length();
    let t = x.y.atan2(x.x);
    let (a2, a4) = (a * a, a.powi(4));
    let ur = p / (4.0 * g) * ((kappa - 1.0) * r + 2.0 * a2 / r)
        + q / (2.0 * g) * (r + (kappa + 1.0) * a2 / r - a4 / r.powi(3)) * (2.0 * t).cos();
    let ut = -q / (2.0 * g) * (r + (kappa - 1.0) * a2 / r + a4 / r.powi(3)) * (2.0 * t).sin();
    Vector::new(ur * t.cos() - ut * t.sin(), ur * t.sin() + ut * t.cos())
}

/// Hoop stress σ_θθ of a total stress at x.
fn hoop(s: &Stress, x: Vector) -> f64 {
    let t = x.y.atan2(x.x);
    let (c, sn) = (t.cos(), t.sin());
    s.xx * sn * sn + s.yy * c * c - 2.0 * s.xy * sn * c
}

impl Hole {
    /// The paper's rock, a/Δx = `radius_over_dx`, the library's default knobs at Δx = a/that
    /// with a = 20 mm.
    pub fn new(radius_over_dx: f64, k0: f64, packing: HolePacking) -> Self {
        Self {
            radius_over_dx,
            k0,
            packing,
            knobs: Knobs::at(0.02 / radius_over_dx),
        }
    }

    /// The hole radius a \[m\].
    pub fn radius(&self) -> f64 {
        self.radius_over_dx * self.knobs.dx
    }

    /// Particle positions of the annulus a ≤ r ≤ 4a + 3Δx.
    pub fn positions(&self) -> Vec<Vector> {
        let dx = self.knobs.dx;
        let a = self.radius();
        let r_out = 4.0 * a + 3.0 * dx;
        let mut out = Vec::new();
        match self.packing {
            HolePacking::Rings => {
                let mut r = a + 0.5 * dx;
                while r < r_out {
                    let n = (2.0 * PI * r / dx).round().max(3.0) as usize;
                    out.extend((0..n).map(|k| {
                        let t = 2.0 * PI * k as f64 / n as f64;
                        Vector::new(r * t.cos(), r * t.sin())
                    }));
                    r += dx;
                }
            }
            HolePacking::Lattice => {
                let n = (r_out / dx).ceil() as i64;
                for j in -n..=n {
                    for i in -n..=n {
                        let p = Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                        let r = p.length();
                        if r > a && r < r_out {
                            out.push(p);
                        }
                    }
                }
            }
        }
        out
    }

    /// Run the loaded problem and the operator check.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a/Δx < 4 or K0 outside \[0, 1\]; the simulation's
    /// errors.
    pub fn run(&self) -> Result<HoleOutcome> {
        if self.radius_over_dx.is_nan() || self.radius_over_dx < 4.0 {
            return Err(Error::InvalidParameter {
                name: "radius_over_dx",
                value: self.radius_over_dx,
                reason: "needs at least 4 particles across the radius",
            });
        }
        if !(0.0..=1.0).contains(&self.k0) {
            return Err(Error::InvalidParameter {
                name: "k0",
                value: self.k0,
                reason: "must lie in [0, 1]",
            });
        }
        match self.knobs.kernel {
            KernelChoice::CubicSpline => self.run_with(CubicSpline),
            KernelChoice::WendlandC2 => self.run_with(WendlandC2),
        }
    }

    fn run_with<K: Kernel>(&self, kernel: K) -> Result<HoleOutcome> {
        let clock = Instant::now();
        let m = crate::paper::paper_rock();
        let (a, dx) = (self.radius(), self.knobs.dx);
        let s_far = 1e6;
        let (px, py) = (-self.k0 * s_far, -s_far);
        let r_b = 4.0 * a;
        let c = m.p_wave_speed();
        let ramp = 10.0 * r_b / c;
        let u = move |x: Vector| kirsch_displacement(&m, a, px, py, x);
        let x0 = self.positions();
        let n = x0.len();
        let base = |s: Specimen| super::builder(kernel, s, &self.knobs, m);

        // The loaded run: the outer band follows ramp(t) · u(x).
        let drive = PrescribedVelocity::new(move |t: f64, x: Vector| {
            (x.length() > r_b).then(|| {
                let rate = if t < ramp {
                    0.5 * PI / ramp * (PI * t / ramp).sin()
                } else {
                    0.0
                };
                u(x) * rate
            })
        });
        let mut sim = base(Specimen::from_positions(x0.clone(), dx)?)
            .effects((Damping::new(c / r_b)?, drive))
            .build()?;
        sim.run_until(2.0 * ramp)?;
        let kinetic_ratio = sim.kinetic_energy() / sim.strain_energy();
        let stress: Vec<Stress> = (0..n).map(|i| sim.stress(i)).collect();
        let steps = sim.steps();
        let (wall_error, crown_error, profile_error) =
            self.errors(&x0, |i| hoop(&stress[i], x0[i]), (px, py));

        // The operator alone: one step from v = u(x) · (strain 10⁻⁶ per step) / dt.
        let dt0 = self.knobs.courant * self.knobs.h_over_dx * dx / c;
        let scale = 1e-6 * m.youngs_modulus() / s_far / dt0;
        let mut op =
            base(Specimen::from_positions(x0.clone(), dx)?.with_velocity(|x| u(x) * scale))
                .build()?;
        op.step()?;
        let k = 1.0 / (scale * op.time());
        let (operator_wall_error, _, _) =
            self.errors(&x0, |i| hoop(&op.stress(i), x0[i]) * k, (px, py));
        Ok(HoleOutcome {
            wall_error,
            crown_error,
            profile_error,
            operator_wall_error,
            kinetic_ratio,
            particles: n,
            steps,
            seconds: clock.elapsed().as_secs_f64(),
        })
    }

    /// The same hole opened in an **in-situ field** held by the library's rock-test parts
    /// (issue 17): a square block of half-width `half_width_over_a · a` (square lattice,
    /// centred on the hole), given the in-situ stress σ_xx = −K0 S, σ_yy = −S
    /// ([`InSitu`](crate::in_situ::InSitu)), held on its four faces by that stress's traction
    /// ([`Confinement::stress`](crate::confinement::Confinement::stress)), with the hole cut
    /// out at the start ([`Opening::circle`](crate::opening::Opening::circle): a staircase
    /// wall, whatever `packing` says) — an instantaneous excavation — and dynamic relaxation
    /// (γ = c_P/L) for 20 L/c_P. Any K0 ≥ 0. The errors are against Kirsch's infinite plate, so
    /// they include the finite block's (of order (a/L)²); `operator_wall_error` is not
    /// measured (NaN).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a/Δx < 4, K0 < 0 or a half-width below 2a; the
    /// simulation's errors.
    pub fn run_in_situ(&self, half_width_over_a: f64) -> Result<HoleOutcome> {
        if self.radius_over_dx.is_nan() || self.radius_over_dx < 4.0 {
            return Err(Error::InvalidParameter {
                name: "radius_over_dx",
                value: self.radius_over_dx,
                reason: "needs at least 4 particles across the radius",
            });
        }
        crate::error::non_negative("k0", self.k0)?;
        if half_width_over_a.is_nan() || half_width_over_a < 2.0 {
            return Err(Error::InvalidParameter {
                name: "half_width_over_a",
                value: half_width_over_a,
                reason: "the block must be at least 2 radii wide on each side",
            });
        }
        match self.knobs.kernel {
            KernelChoice::CubicSpline => self.run_in_situ_with(CubicSpline, half_width_over_a),
            KernelChoice::WendlandC2 => self.run_in_situ_with(WendlandC2, half_width_over_a),
        }
    }

    fn run_in_situ_with<K: Kernel>(
        &self,
        kernel: K,
        half_width_over_a: f64,
    ) -> Result<HoleOutcome> {
        use crate::confinement::{Confinement, Face};
        let clock = Instant::now();
        let m = crate::paper::paper_rock();
        let (a, dx) = (self.radius(), self.knobs.dx);
        let s_far = 1e6;
        let (px, py) = (-self.k0 * s_far, -s_far);
        let l = (half_width_over_a * a / dx).ceil() * dx;
        let mut sp = Specimen::rectangle(Vector::splat(-l), Vector::splat(2.0 * l), dx)?;
        sp.excavate(&crate::opening::Opening::circle(Vector::ZERO, a)?)?;
        let field = crate::in_situ::InSitu::uniform(px, py, 0.0)?;
        let sp = sp.with_in_situ(&field, m.poisson_ratio());
        let all = [Face::Bottom, Face::Right, Face::Top, Face::Left];
        let c = m.p_wave_speed();
        let mut sim = super::builder(kernel, sp, &self.knobs, m)
            .confinement(Confinement::stress(px, py, 0.0, &all)?)
            .effects((Damping::new(c / l)?,))
            .build()?;
        sim.run_until(20.0 * l / c)?;
        let x0 = crate::SimulationView::initial_positions(&sim).to_vec();
        let stress: Vec<Stress> = (0..x0.len()).map(|i| sim.stress(i)).collect();
        let (wall_error, crown_error, profile_error) =
            self.errors(&x0, |i| hoop(&stress[i], x0[i]), (px, py));
        Ok(HoleOutcome {
            wall_error,
            crown_error,
            profile_error,
            operator_wall_error: f64::NAN,
            kinetic_ratio: sim.kinetic_energy() / sim.strain_energy(),
            particles: x0.len(),
            steps: sim.steps(),
            seconds: clock.elapsed().as_secs_f64(),
        })
    }

    /// (wall, crown, profile) errors of the hoop stresses `s(i)` at the reference positions.
    fn errors(
        &self,
        x: &[Vector],
        s: impl Fn(usize) -> f64,
        (px, py): (f64, f64),
    ) -> (f64, f64, f64) {
        let (a, dx) = (self.radius(), self.knobs.dx);
        let cos10 = 10f64.to_radians().cos();
        let (mut wall, mut crown) = ((0.0, 0usize), (0.0, 0usize));
        let mut profile = 0.0f64;
        for (i, &p) in x.iter().enumerate() {
            let r = p.length();
            let t = p.y.atan2(p.x);
            let exact = kirsch_stress(a, px, py, r, t).1;
            let e = s(i) / exact - 1.0;
            let ct = t.cos().abs();
            if r < a + dx {
                if ct > cos10 {
                    wall = (wall.0 + e, wall.1 + 1);
                } else if t.sin().abs() > cos10 {
                    crown = (crown.0 + e, crown.1 + 1);
                }
            }
            if p.y.abs() <= 0.5 * dx * (1.0 + 1e-9) && r <= 3.0 * a && e.abs() > profile.abs() {
                profile = e;
            }
        }
        (
            wall.0 / wall.1.max(1) as f64,
            crown.0 / crown.1.max(1) as f64,
            profile,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_displacement_field_gives_kirsch_stresses() {
        // Plane-strain Hooke on the finite-difference strain of u reproduces the stresses.
        let m = crate::paper::paper_rock();
        let (a, px, py) = (1.0, -0.5e6, -1e6);
        let (g, nu) = (m.shear_modulus(), m.poisson_ratio());
        let lambda = 2.0 * g * nu / (1.0 - 2.0 * nu);
        for (r, t) in [(1.0f64, 0.3f64), (1.5, 1.0), (2.5, 2.0), (3.7, -2.6)] {
            let x = Vector::new(r * t.cos(), r * t.sin());
            let e = 1e-6;
            let d = |dx: Vector| kirsch_displacement(&m, a, px, py, x + dx);
            let (ux, uy) = (
                (d(Vector::new(e, 0.0)) - d(Vector::new(-e, 0.0))) / (2.0 * e),
                (d(Vector::new(0.0, e)) - d(Vector::new(0.0, -e))) / (2.0 * e),
            );
            let (exx, eyy, exy) = (ux.x, uy.y, 0.5 * (ux.y + uy.x));
            let s = Stress::new(
                lambda * (exx + eyy) + 2.0 * g * exx,
                lambda * (exx + eyy) + 2.0 * g * eyy,
                2.0 * g * exy,
                0.0,
            );
            let exact = kirsch_stress(a, px, py, r, t);
            assert!((hoop(&s, x) - exact.1).abs() < 1e-3 * 1e6, "{r} {t}");
        }
        // At the wall: −3S at θ = 0 and +S at θ = 90° for uniaxial vertical compression.
        assert!((kirsch_stress(1.0, 0.0, -1.0, 1.0, 0.0).1 + 3.0).abs() < 1e-12);
        assert!((kirsch_stress(1.0, 0.0, -1.0, 1.0, PI / 2.0).1 - 1.0).abs() < 1e-12);
    }
}
