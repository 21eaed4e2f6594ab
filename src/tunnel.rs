//! Tunnel breakout (issue 17): a circular opening in brittle rock under an anisotropic in-situ
//! field, excavated by relaxing its support, and the depth of the failed notch against the
//! empirical line of Martin, Kaiser & McCreath (1999, *Hoek–Brown parameters for predicting the
//! depth of brittle failure around tunnels*, Can. Geotech. J. 36:136–151):
//!
//! `R_f / a = 0.49 + 1.25 σ_max / σ_c`   (± 0.1; for σ_max/σ_c ≳ 0.4),
//!
//! with a the radius, R_f the radius of the notch tip, σ_c the laboratory UCS and
//! `σ_max = 3σ_1 − σ_3` Kirsch's largest hoop stress at the wall (compression-positive
//! magnitudes). Martin et al. found the same depth from an elastic analysis with the "brittle"
//! Hoek–Brown parameters m = 0, s = 0.11: failure where `σ_1 − σ_3 ≥ √s σ_c ≈ 0.332 σ_c`
//! ([`elastic_depth`]).
//!
//! **Set-up** ([`Breakout`]). A square block of half-width L = `half_width_over_a` · a, on
//! frictionless rollers on its four faces (the far field held by displacement, as the rock
//! around a tunnel is: with tractions instead, the softening notch is load-controlled and the
//! failure runs through the block — measured, `docs/rock-tests.md`), starts in the uniform
//! in-situ stress σ_xx = −σ_1 (horizontal, the major stress, so the notches form in the crown
//! and the invert, as in the Mine-by tunnel), σ_yy = −K0 σ_1, with σ_1 from the asked
//! σ_max/σ_c. The opening is an [`Excavation`]: supported for 2 L/c
//! (the equilibrium check), then its support relaxed linearly over `relaxation_transits` L/c,
//! then held for 10 L/c, with mass-proportional damping c/L throughout (c the P-wave speed).
//!
//! **Rock** ([`Breakout::granite`]): a Lac du Bonnet-like granite, ρ 2650 kg/m³, E 60 GPa,
//! ν 0.25, σ_c 200 MPa (Martin 1997: 213 MPa), with the brittle strength as a Mohr–Coulomb
//! criterion: φ = 0, c = 0.166 σ_c (so σ_1 − σ_3 ≥ 0.332 σ_c), tension cut-off 0.05 σ_c. Failure
//! softens over a crack band (tension G_f 400 J/m², shear G_II 10 kJ/m², band 2 Δx; these are
//! above the snap-back limits of Δx = a/10 at a = 1 m, not measured granite values; without
//! the shear energy a shear failure is instantaneous and the failure runs through the block).
use crate::confinement::Face;
use crate::damage::CrackBand;
use crate::effects::Damping;
use crate::error::{Error, Result, positive};
use crate::failure::{FailureMode, MohrCoulomb};
use crate::in_situ::InSitu;
use crate::material::{Elastic, Material};
use crate::math::Vector;
use crate::opening::{Excavation, Opening};
use crate::{Simulation, SimulationView, Specimen};
use serde::Serialize;

/// Martin, Kaiser & McCreath's (1999) breakout radius over the tunnel radius, `0.49 + 1.25 σ_max/σ_c`.
pub fn martin_depth(ratio: f64) -> f64 {
    0.49 + 1.25 * ratio
}

/// The radius over a out to which Kirsch's elastic stresses along the direction of the largest
/// hoop stress satisfy `σ_1 − σ_3 ≥ strength` (the "brittle" Hoek–Brown analysis of Martin et
/// al. 1999 with `strength = √s σ_c`), for the far field σ_1 (major), K0 σ_1, with
/// `σ_max = (3 − K0) σ_1 = ratio σ_c`, all as compression-positive magnitudes over σ_c (Kirsch's
/// stresses are linear in the far field, so the sign convention cancels in σ_θθ − σ_rr).
/// Returns 1 when the wall does not fail.
///
/// ```
/// use iksph::tunnel::{elastic_depth, martin_depth};
/// // K0 = 0.5, √0.11 ≈ 0.332: the depths next to Martin et al.'s line (an independent
/// // bisection of Kirsch's σ_θθ − σ_rr along the crown axis gives 1.271, 1.483, 1.738).
/// for (ratio, want) in [(0.6, 1.271), (0.8, 1.483), (1.0, 1.738)] {
///     let r = elastic_depth(ratio, 0.5, 0.332);
///     assert!((r - want).abs() < 1e-3, "{ratio}: {r}");
///     assert!((r - martin_depth(ratio)).abs() < 0.04);
/// }
/// assert_eq!(elastic_depth(0.3, 0.5, 0.332), 1.0); // the wall holds
/// ```
pub fn elastic_depth(ratio: f64, k0: f64, strength_over_ucs: f64) -> f64 {
    let s1 = ratio / (3.0 - k0);
    // Along the direction of σ_max: the point at angle 90° from σ_1.
    let deviator = |r: f64| {
        let (sr, st, _) =
            crate::accuracy::kirsch_stress(1.0, s1, k0 * s1, r, 0.5 * std::f64::consts::PI);
        st - sr
    };
    if deviator(1.0) < strength_over_ucs {
        return 1.0;
    }
    let (mut lo, mut hi) = (1.0, 1.0);
    while deviator(hi) >= strength_over_ucs && hi < 100.0 {
        lo = hi;
        hi *= 1.5;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if deviator(mid) >= strength_over_ucs {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// One breakout run. See the [module docs](self).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Breakout {
    /// σ_max/σ_c.
    pub ratio: f64,
    /// σ_3/σ_1 of the in-situ field.
    pub k0: f64,
    /// Tunnel radius a \[m\].
    pub radius: f64,
    /// a/Δx.
    pub radius_over_dx: f64,
    /// L/a of the block's half-width.
    pub half_width_over_a: f64,
    /// The relaxation time in P-wave transits L/c.
    pub relaxation_transits: f64,
    /// The rock.
    pub rock: Elastic,
    /// Laboratory UCS σ_c \[Pa\].
    pub ucs: f64,
    /// The brittle strength.
    pub strength: MohrCoulomb,
    /// The crack band (`None`: instantaneous failure).
    pub crack_band: Option<CrackBand>,
    /// How the block is filled (the default square lattice has lattice rows on its faces,
    /// which its mirror-wall rollers need).
    pub packing: crate::specimen::Packing,
    /// Coulomb friction of the failed rock (`None`: failed particles carry no shear;
    /// [`crate::damage::ResidualFriction`]).
    pub friction: Option<crate::damage::ResidualFriction>,
}

/// When [`Breakout::run_with`] shows the state.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The first step, the opening still supported.
    Start,
    /// The sample at which the first particle failed.
    FirstFailure,
    /// The end of the run.
    End,
}

/// What a breakout run measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BreakoutOutcome {
    /// σ_max/σ_c asked.
    pub ratio: f64,
    /// Largest E_kin/E_strain before the excavation (the equilibrium check).
    pub kinetic_ratio_before: f64,
    /// Failed particles before the excavation.
    pub failed_before: usize,
    /// Support factor s(t) at the first failure (NaN: none).
    pub support_at_first_failure: f64,
    /// Angle of the first failure from the σ_1 axis (x) \[°\], folded into \[0, 90\] (90: where
    /// the hoop stress peaks; NaN: none).
    pub first_failure_angle_deg: f64,
    /// Failed particles at the end.
    pub failed: usize,
    /// Share of the failed particles within 30° of the σ_max direction (the y axis).
    pub share_in_notches: f64,
    /// Largest initial radius over a of a failed particle within 30° of +y (the crown notch) and
    /// of −y (the invert notch); 1 if none.
    pub depth_crown: f64,
    /// See `depth_crown`.
    pub depth_invert: f64,
    /// The failed width over a of each lattice row above the crown (|x| < 1.5 a), with the
    /// row's height over a: (y/a, width/a), from the wall outward. Separates the notch from a
    /// thin streak beyond it.
    pub crown_width: Vec<(f64, f64)>,
    /// Martin et al.'s R_f/a.
    pub martin: f64,
    /// The elastic brittle-Hoek–Brown R_f/a ([`elastic_depth`] with the strength's σ_1 − σ_3).
    pub elastic: f64,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
}

impl Breakout {
    /// The granite of the [module docs](self) and its brittle strength and crack band.
    pub fn granite(ratio: f64, radius_over_dx: f64) -> Result<Self> {
        let rock = Elastic::new(2650.0, 60e9, 0.25)?;
        let ucs = 200e6;
        Ok(Self {
            ratio: positive("ratio", ratio)?,
            k0: 0.5,
            radius: 1.0,
            radius_over_dx: positive("radius_over_dx", radius_over_dx)?,
            half_width_over_a: 4.0,
            relaxation_transits: 10.0,
            rock,
            ucs,
            strength: MohrCoulomb::new(0.166 * ucs, 0.0, 0.05 * ucs)?,
            crack_band: Some(
                CrackBand::new(400.0, rock.youngs_modulus(), 2.0)?
                    .with_shear(1e4, rock.shear_modulus())?,
            ),
            packing: crate::specimen::Packing::Square,
            friction: None,
        })
    }

    /// The in-situ field (σ_xx, σ_yy) \[Pa\], tension-positive: σ_xx = −σ_1,
    /// σ_yy = −K0 σ_1 with σ_1 = ratio σ_c / (3 − K0).
    pub fn far_field(&self) -> (f64, f64) {
        let s1 = self.ratio * self.ucs / (3.0 - self.k0);
        (-s1, -self.k0 * s1)
    }

    /// The block's half-width L \[m\] (a whole number of Δx).
    pub fn half_width(&self) -> f64 {
        let dx = self.radius / self.radius_over_dx;
        (self.half_width_over_a * self.radius / dx).ceil() * dx
    }

    /// (excavation time, relaxation time, end time) \[s\]: 2 L/c, `relaxation_transits` L/c and
    /// 10 L/c after the relaxation.
    pub fn schedule(&self) -> (f64, f64, f64) {
        let transit = self.half_width() / self.rock.p_wave_speed();
        let (t_e, t_r) = (2.0 * transit, self.relaxation_transits * transit);
        (t_e, t_r, t_e + t_r + 10.0 * transit)
    }

    /// The mass-proportional damping rate c/L \[1/s\].
    pub fn damping(&self) -> f64 {
        self.rock.p_wave_speed() / self.half_width()
    }

    /// Run (see [`Breakout::run_with`]).
    pub fn run(&self) -> Result<BreakoutOutcome> {
        self.run_with(|_, _| {})
    }

    /// Run, showing the state to `show` at the start, at the first failure and at the end.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius_over_dx` (< 4), `half_width_over_a` (< 2),
    /// `k0` (outside \[0, 1\]) or `relaxation_transits`; any error of the run.
    pub fn run_with(
        &self,
        mut show: impl FnMut(Stage, &dyn SimulationView),
    ) -> Result<BreakoutOutcome> {
        let bad = |name, value, reason| {
            Err(Error::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if self.radius_over_dx.is_nan() || self.radius_over_dx < 4.0 {
            return bad(
                "radius_over_dx",
                self.radius_over_dx,
                "needs at least 4 particles across the radius",
            );
        }
        if self.half_width_over_a.is_nan() || self.half_width_over_a < 2.0 {
            return bad(
                "half_width_over_a",
                self.half_width_over_a,
                "the block must be at least 2 radii wide on each side",
            );
        }
        if !(0.0..=1.0).contains(&self.k0) {
            return bad("k0", self.k0, "σ_3/σ_1 must lie in [0, 1]");
        }
        positive("relaxation_transits", self.relaxation_transits)?;
        let a = self.radius;
        let dx = a / self.radius_over_dx;
        let l = self.half_width();
        let (sxx, syy) = self.far_field();
        let sp = Specimen::filled(Vector::splat(-l), Vector::splat(l), dx, self.packing, |p| {
            p.x.abs() < l && p.y.abs() < l
        })?
        .with_in_situ(&InSitu::uniform(sxx, syy, 0.0)?, self.rock.poisson_ratio());
        let (lo, hi) = sp.bounds();
        let (t_e, t_r, t_end) = self.schedule();
        let excavation =
            Excavation::new(Opening::circle(Vector::ZERO, a)?, t_e)?.with_relaxation(t_r)?;
        let mut b = Simulation::builder(sp)
            .material(Material::elastic(self.rock).with_failure(self.strength))
            .excavation(excavation.clone())
            .effects((Damping::new(self.damping())?,));
        for face in [Face::Bottom, Face::Left, Face::Right, Face::Top] {
            b = b.wall(crate::boundary::Wall::roller(face, lo, hi));
        }
        if let Some(band) = self.crack_band {
            b = b.crack_band(band);
        }
        if let Some(f) = self.friction {
            b = b.residual_friction(f);
        }
        let mut sim = b.build()?;
        let failed = |s: &dyn SimulationView| {
            s.failure_modes()
                .map_or(0, |m| m.iter().filter(|m| m.is_failed()).count())
        };
        sim.run_steps(1)?;
        show(Stage::Start, &sim);
        let mut peak = 0.0f64;
        while sim.time() < t_e {
            sim.run_steps(5)?;
            peak = peak.max(sim.kinetic_energy() / sim.strain_energy());
        }
        let failed_before = failed(&sim);
        let (mut first_support, mut first_angle) = (f64::NAN, f64::NAN);
        while sim.time() < t_end {
            sim.run_steps(5)?;
            if first_support.is_nan() && failed(&sim) > 0 {
                first_support = excavation.support_at(sim.time());
                let modes = sim.failure_modes().unwrap_or(&[]);
                let x0 = sim.initial_positions();
                // The first failures' mean folded angle from the x axis.
                let angles: Vec<f64> = (0..modes.len())
                    .filter(|&i| modes[i].is_failed())
                    .map(|i| x0[i].y.abs().atan2(x0[i].x.abs()).to_degrees())
                    .collect();
                first_angle = angles.iter().sum::<f64>() / angles.len() as f64;
                show(Stage::FirstFailure, &sim);
            }
        }
        show(Stage::End, &sim);
        Ok(self.measure(&sim, peak, failed_before, first_support, first_angle))
    }

    fn measure(
        &self,
        sim: &dyn SimulationView,
        kinetic_ratio_before: f64,
        failed_before: usize,
        support_at_first_failure: f64,
        first_failure_angle_deg: f64,
    ) -> BreakoutOutcome {
        let a = self.radius;
        let x0 = sim.initial_positions();
        let modes = sim.failure_modes().unwrap_or(&[]);
        let is_failed = |i: usize| modes.get(i).is_some_and(|m: &FailureMode| m.is_failed());
        let cos30 = 30f64.to_radians().cos();
        let (mut n, mut inside) = (0usize, 0usize);
        let (mut crown, mut invert) = (1.0f64, 1.0f64);
        for (i, &p) in x0.iter().enumerate() {
            if !is_failed(i) {
                continue;
            }
            n += 1;
            let r = p.length();
            if (p.y / r).abs() > cos30 {
                inside += 1;
                if p.y > 0.0 {
                    crown = crown.max(r / a);
                } else {
                    invert = invert.max(r / a);
                }
            }
        }
        let dx = a / self.radius_over_dx;
        let mut rows: std::collections::BTreeMap<i64, usize> = std::collections::BTreeMap::new();
        for (i, &p) in x0.iter().enumerate() {
            if p.y > a && p.x.abs() < 1.5 * a {
                let row = rows.entry((p.y / dx).floor() as i64).or_default();
                *row += usize::from(is_failed(i));
            }
        }
        let crown_width = rows
            .into_iter()
            .map(|(k, n)| ((k as f64 + 0.5) * dx / a, n as f64 * dx / a))
            .collect();
        let strength = self.strength.uniaxial_compressive_strength();
        BreakoutOutcome {
            ratio: self.ratio,
            kinetic_ratio_before,
            failed_before,
            support_at_first_failure,
            first_failure_angle_deg,
            failed: n,
            share_in_notches: inside as f64 / n.max(1) as f64,
            depth_crown: crown,
            depth_invert: invert,
            crown_width,
            martin: martin_depth(self.ratio),
            elastic: elastic_depth(self.ratio, self.k0, strength / self.ucs),
            particles: x0.len(),
            steps: sim.steps(),
        }
    }
}
