//! The jointed rock slope under gravity overloading (paper Sec. 5.4; PHYSICS.md E).

use super::{H_OVER_DX, RockSim, paper_rock, slope_strength};
use crate::boundary::{Slip, Wall};
use crate::coupling::DefaultCoupling;
use crate::cracks::{CrackOptions, FailureMap};
use crate::effects::{ArtificialViscosity, CrackContact, Gravity};
use crate::error::Result;
use crate::failure::MohrCoulomb;
use crate::fissure::{Fissure, Pdsm, PdsmReport};
use crate::loading::{Curve, LoadingOptions, Record, Sample};
use crate::material::{Elastic, Material};
use crate::math::Vector;
use crate::simulation::{Simulation, SimulationView};
use crate::specimen::Specimen;
use serde::Serialize;

/// Radius of the toe and crest zones of [`Slope::observations`] \[m\].
pub const SLOPE_ZONE_M: f64 = 5.0;

/// A jointed slope's run against the paper's observations ([`Slope::observations`]); the
/// overload factors are those of the first sample at or after the event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlopeObservations {
    /// F_o at the first failure.
    pub first_failure_overload: Option<f64>,
    /// The first failure's distance from the nearest joint's centre line, in h (the opened
    /// joint reaches r_d = h from it).
    pub first_failure_from_joint_h: Option<f64>,
    /// How many of the first ten failures lie within 3 h of a joint.
    pub first_ten_near_joints: usize,
    /// F_o at the first failure within [`SLOPE_ZONE_M`] of the toe ([`Slope::toe`]).
    pub toe_overload: Option<f64>,
    /// F_o at the first failure within [`SLOPE_ZONE_M`] of the crest edge ([`Slope::crest`]).
    pub crest_overload: Option<f64>,
    /// F_o at mobilisation: the largest displacement first above Δx.
    pub mobilisation_overload: Option<f64>,
    /// Share of the particles failed at mobilisation (issue 16: below 0.4).
    pub failed_at_mobilisation: Option<f64>,
    /// Whether at mobilisation the failed particles and the joints they touch link the toe
    /// zone to the crest bench's top surface ([`crate::cracks::connects`]): the sliding surface.
    pub toe_to_top_path: Option<bool>,
}

/// The slope's simulation type.
pub type SlopeSim = RockSim<DefaultCoupling, (ArtificialViscosity, CrackContact, Gravity)>;

/// Jointed rock slope under gravity overloading (paper Sec. 5.4; our reconstruction of the
/// geometry, PHYSICS.md E): base layer 10 m, slope height 30 m at 60°, crest and toe benches
/// 20 m (57.3 m wide); joint set J1 dipping 35° out of the face, trace 6 m, rock bridges 3 m,
/// normal spacing 5 m, rows staggered by half a period, starting 2 m behind the face; joints
/// opened by PDSM deletion (r_d = h). Bottom and sides on rollers (frictionless mirror walls; a
/// no-slip base produced spurious tensile failures along the base row at F_o ≈ 0.3, so it is not
/// used); gravity ramped from zero, `g_eff = g λ t`, so the overload factor is `F_o = λ t`.
///
/// **Quasi-static criterion** for λ: the overload factor may rise by at most 1/40 per P-wave
/// transit across the slope, `λ ≤ 1/(40 t_P)` with `t_P = W/c_P` = 21.9 ms (W = 57.3 m), i.e.
/// λ ≤ 1.14 /s ([`Slope::quasi_static_rate`]); the default λ = 1 /s meets it. Measured at
/// Δx = 0.7 m (docs/specimens.md): the share of particles failed at mobilisation is 67.7, 28.3,
/// 24.8 and 22.0 % at λ = 10, 2, 1 and 0.5 /s, the first failure's F_o 0.42, 0.38, 0.39, 0.39 —
/// the faster ramps overshoot dynamically and their stress waves break the slope's body.
#[derive(Clone, Debug)]
pub struct Slope {
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength (c 6 MPa, φ 40°, σ_t 0.3 MPa).
    pub strength: MohrCoulomb,
    /// Overload rate λ \[1/s\].
    pub overload_rate: f64,
    /// Joint segments.
    pub joints: Vec<Fissure>,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
}

impl Slope {
    /// Slope outline, counter-clockwise \[m\].
    pub fn outline() -> Vec<Vector> {
        let run = 30.0 / 60f64.to_radians().tan();
        vec![
            Vector::new(0.0, 0.0),
            Vector::new(40.0 + run, 0.0),
            Vector::new(40.0 + run, 40.0),
            Vector::new(20.0 + run, 40.0),
            Vector::new(20.0, 10.0),
            Vector::new(0.0, 10.0),
        ]
    }

    /// Joint set J1 clipped to the slope region behind the face.
    pub fn joint_set() -> Vec<Fissure> {
        let outline = Self::outline();
        let run = 30.0 / 60f64.to_radians().tan();
        let dip = 35f64.to_radians();
        // Direction down-dip, out of the face (towards −x).
        let t = Vector::new(-dip.cos(), -dip.sin());
        // Rows are offset up and towards the face, so that each daylights on the face.
        let n = Vector::new(t.y, -t.x);
        let (trace, bridge, spacing) = (6.0, 3.0, 5.0);
        let period = trace + bridge;
        // Face from toe (20, 10) to crest edge (20 + run, 40); joints start 2 m behind it.
        let face_dir = Vector::new(run, 30.0).normalize();
        let face_in = Vector::new(face_dir.y, -face_dir.x); // into the rock (towards +x)
        let origin = Vector::new(20.0, 10.0) + face_in * 2.0;
        let inside = |p: Vector| crate::specimen::point_in_polygon(p, &outline) && p.y > 11.0;
        let behind = |p: Vector| (p - Vector::new(20.0, 10.0)).dot(face_in) > 1.9;
        let mut out = Vec::new();
        for row in 0..8 {
            let base = origin + n * (spacing * row as f64) + t * (-40.0);
            let stagger = if row % 2 == 0 { 0.0 } else { 0.5 * period };
            let mut s = stagger;
            while s < 80.0 {
                let a = base + t * s;
                let b = a + t * trace;
                if inside(a)
                    && inside(b)
                    && behind(a)
                    && behind(b)
                    && a.x.max(b.x) < 52.0
                    && a.y.max(b.y) < 39.0
                {
                    out.push(Fissure { a, b });
                }
                s += period;
            }
        }
        out
    }

    /// Default slope at spacing dx (0.35 m ≈ 11.4 k particles): overload rate 1 /s (the
    /// quasi-static criterion above).
    pub fn new(dx: f64) -> Self {
        Self {
            dx,
            rock: paper_rock(),
            strength: slope_strength(),
            overload_rate: 1.0,
            joints: Self::joint_set(),
            viscosity: (1.0, 0.5),
        }
    }

    /// Wave transit across the width \[s\].
    pub fn transit_time(&self) -> f64 {
        Self::outline()[1].x / self.rock.p_wave_speed()
    }

    /// The fastest quasi-static overload rate \[1/s\]: one unit of F_o per 40 transits,
    /// `1/(40 t_P)`.
    pub fn quasi_static_rate(&self) -> f64 {
        1.0 / (40.0 * self.transit_time())
    }

    /// The toe: the foot of the face \[m\].
    pub fn toe() -> Vector {
        Self::outline()[4]
    }

    /// The crest edge: the top of the face \[m\].
    pub fn crest() -> Vector {
        Self::outline()[3]
    }

    /// The paper's observations (Sec. 5.4: "the crack is first generated along the joint
    /// surface, and the slope toe is firstly destroyed. Finally it forms an obvious sliding
    /// surface") and issue 16's reading of them, measured on a run's failure map and record
    /// (any overload curve: `strain` = F_o, `stress` = the largest displacement).
    pub fn observations(&self, map: &FailureMap<'_>, record: &Record) -> SlopeObservations {
        let n = map.positions.len();
        // F_o at time t: the first sample at or after it.
        let overload = |t: f64| {
            record
                .samples
                .iter()
                .find(|s| s.time >= t)
                .map_or(f64::NAN, |s| s.strain)
        };
        let mut order: Vec<usize> = (0..n).filter(|&i| map.failed(i, f64::INFINITY)).collect();
        order.sort_by(|&a, &b| map.times[a].total_cmp(&map.times[b]).then(a.cmp(&b)));
        let to_joint = |p: Vector| {
            self.joints
                .iter()
                .map(|j| j.distance(p) / map.h)
                .fold(f64::INFINITY, f64::min)
        };
        let first_in = |centre: Vector| {
            order
                .iter()
                .find(|&&i| (map.positions[i] - centre).length() < SLOPE_ZONE_M)
                .map(|&i| overload(map.times[i]))
        };
        let mobilised = record.samples.iter().find(|s| s.stress > map.dx);
        let (toe, crest) = (Self::toe(), Self::crest());
        let at_toe = |p: Vector| (p - toe).length() < SLOPE_ZONE_M;
        let on_top = |p: Vector| p.y > crest.y - 1.5 * map.dx && p.x >= crest.x;
        SlopeObservations {
            first_failure_overload: order.first().map(|&i| overload(map.times[i])),
            first_failure_from_joint_h: order.first().map(|&i| to_joint(map.positions[i])),
            first_ten_near_joints: order
                .iter()
                .take(10)
                .filter(|&&i| to_joint(map.positions[i]) < 3.0)
                .count(),
            toe_overload: first_in(toe),
            crest_overload: first_in(crest),
            mobilisation_overload: mobilised.map(|s| s.strain),
            failed_at_mobilisation: mobilised
                .map(|s| (0..n).filter(|&i| map.failed(i, s.time)).count() as f64 / n as f64),
            toe_to_top_path: mobilised.map(|s| {
                crate::cracks::connects(
                    map,
                    &self.joints,
                    &CrackOptions::default(),
                    s.time,
                    &at_toe,
                    &on_top,
                )
            }),
        }
    }

    /// The particles after PDSM, in Morton order ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<(Specimen, PdsmReport)> {
        let mut s = Specimen::polygon(&Self::outline(), self.dx)?;
        let r = H_OVER_DX * self.dx;
        let rep = s.seed_fissures(&self.joints, &Pdsm::new(r))?;
        s.sort_spatially();
        Ok((s, rep))
    }

    /// Build the simulation (effects: viscosity, crack contact, ramped gravity).
    pub fn build(&self) -> Result<(SlopeSim, PdsmReport)> {
        let (s, rep) = self.specimen()?;
        let (lo, hi) = s.bounds();
        let sim = Simulation::builder(s)
            .material(Material::elastic(self.rock).with_failure(self.strength))
            .coupling(DefaultCoupling::default())
            .smoothing_ratio(H_OVER_DX)
            .wall(Wall::new(lo, Vector::Y, Slip::Free))
            .wall(Wall::new(lo, Vector::X, Slip::Free))
            .wall(Wall::new(hi, -Vector::X, Slip::Free))
            .effects((
                ArtificialViscosity::new(self.viscosity.0, self.viscosity.1)?,
                CrackContact::default(),
                Gravity::ramped(Vector::new(0.0, -9.81), self.overload_rate)?,
            ))
            .build()?;
        Ok((sim, rep))
    }

    /// Run ([`Curve::OverloadDisplacement`]): `strain` = overload factor F_o = λ t, `stress` =
    /// the largest particle displacement \[m\] (mobilisation when it exceeds Δx).
    pub fn run(
        &self,
        sim: &mut dyn SimulationView,
        opts: &LoadingOptions,
        observe: &mut dyn FnMut(&Sample),
    ) -> Result<Record> {
        let curve = (
            Curve::OverloadDisplacement,
            Vector::ZERO,
            self.overload_rate,
        );
        crate::loading::run_curve(sim, opts, curve, observe)
    }
}

/// The paper slope's outline with one weak seam instead of the joint set (issue 17's layered
/// slope): a straight band of thickness `thickness` through the face point `daylight`, dipping
/// `dip` out of the face, with its own strength. The rock wedge above it — between the face,
/// the top surface and the seam — can slide on it (planar failure, Hoek & Bray 1981, Ch. 7).
///
/// **Limit equilibrium.** Under gravity overloaded by F, the wedge of area A (weight
/// `W = F ρ g A` per m) on a seam of length L (the seam's line from the face to the top) slides
/// when `F ρ g A sin ψ = c L + F ρ g A cos ψ tan φ`, so
///
/// `F_c = c L / (ρ g A (sin ψ − cos ψ tan φ))`      (sin ψ > cos ψ tan φ; else it never slides),
///
/// with c, φ the seam's peak strength and ψ its dip ([`WeakSeam::critical_overload`]). No
/// tension crack and no water; the seam's c and φ act over its whole length at once (no
/// progressive failure).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeakSeam {
    /// Where the seam's centre line meets the slope face \[m\].
    pub daylight: Vector,
    /// Dip ψ from horizontal, rising into the slope (+x) \[rad\].
    pub dip: f64,
    /// Thickness \[m\].
    pub thickness: f64,
    /// The seam's strength.
    pub strength: MohrCoulomb,
}

impl WeakSeam {
    /// The default seam at spacing `dx`: through the face 5 m above the toe, dipping 45° (less
    /// than the face's 60°, so it daylights: the wedge is free to slide), 3 Δx thick (wider than
    /// the kernel support, 2.4 Δx, so the rock on its two sides does not interact across it),
    /// c 30 kPa, φ 30°, σ_t 10 kPa. Its F_c is 1.05 ([`WeakSeam::critical_overload`] with the
    /// paper rock).
    ///
    /// ```
    /// use iksph::paper::{WeakSeam, paper_rock};
    /// let seam = WeakSeam::default_for(0.35);
    /// // The wedge: A = 132.08 m², L = 35.36 m; F_c = c L / (ρ g A (sin 45° − cos 45° tan 30°)).
    /// let f = seam.critical_overload(paper_rock().density(), 9.81);
    /// assert!((f - 1.0535).abs() < 1e-3, "{f}");
    /// ```
    pub fn default_for(dx: f64) -> Self {
        let run = 5.0 / 60f64.to_radians().tan();
        Self {
            daylight: Vector::new(20.0 + run, 15.0),
            dip: 45f64.to_radians(),
            thickness: 3.0 * dx,
            strength: MohrCoulomb::new(30e3, 30f64.to_radians(), 10e3).expect("valid strength"),
        }
    }

    /// Unit vector along the seam, up-dip into the slope.
    fn direction(&self) -> Vector {
        Vector::new(self.dip.cos(), self.dip.sin())
    }

    /// The seam band as a polygon reaching past the specimen on both ends \[m\].
    pub fn band(&self) -> Vec<Vector> {
        let (d, half) = (self.direction(), 0.5 * self.thickness);
        let n = Vector::new(-d.y, d.x) * half;
        let (p0, p1) = (self.daylight - d * 5.0, self.daylight + d * 60.0);
        vec![p0 - n, p1 - n, p1 + n, p0 + n]
    }

    /// The sliding wedge (face point, crest edge, where the seam meets the top surface y = 40).
    pub fn wedge(&self) -> [Vector; 3] {
        let crest = Slope::outline()[3];
        let d = self.direction();
        let top = self.daylight + d * ((crest.y - self.daylight.y) / d.y);
        [self.daylight, crest, top]
    }

    /// The limit-equilibrium overload factor F_c of the wedge on the seam (see the type's docs)
    /// for rock density `density` \[kg/m³\] and gravity `g` \[m/s²\]; infinite if it cannot
    /// slide.
    pub fn critical_overload(&self, density: f64, g: f64) -> f64 {
        let [a, b, c] = self.wedge();
        let area = 0.5 * ((b - a).perp_dot(c - a)).abs();
        let length = (c - a).length();
        let (s, co) = self.dip.sin_cos();
        let drive = s - co * self.strength.friction_angle().tan();
        if drive <= 0.0 {
            return f64::INFINITY;
        }
        self.strength.cohesion() * length / (density * g * area * drive)
    }
}
