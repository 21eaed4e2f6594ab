//! Openings (issue 17): tunnels, boreholes and drifts cut out of a specimen before the run
//! ([`Specimen::excavate`]).
//!
//! An opening is a region; excavating it removes every particle whose centre lies inside (on
//! a square lattice the wall is then a staircase of particle faces, as a lattice-cut hole in
//! `accuracy::Hole` is). Removing particles from a body that carries an in-situ stress leaves
//! the new wall out of equilibrium at t = 0: the run starts as an instantaneous excavation,
//! and settles to the static state only with damping (`effects::Damping`, scene
//! `[effects] damping_per_s`).
//!
//! **Excavation during the run** ([`Excavation`], [`Builder::excavation`](crate::simulation::Builder::excavation)):
//! the opening's particles (the *core*) are removed at build, and the force the core exerted
//! on the rock is put back as an external support, released at the excavation time t_e at once
//! or linearly over a relaxation time T_r — the convergence–confinement view of an advancing
//! tunnel face, in which the wall's support falls from the in-situ stress to nothing (Panet
//! 1995; the "excavation forces" of finite-element codes, the "internal pressure reduction"
//! of FLAC and RS2). Particle i of the rock gets
//!
//! `f_i = s(t) · Σ_{j ∈ core} m_i m_j (σ_i/ρ_i² + σ_j/ρ_j²) · ∇_i W_ij` \[N/m\],
//!
//! the solver's own momentum pair sum (PHYSICS.md A.4) over the core's particles, evaluated
//! once in the initial state (σ tension-positive, in plane, from [`Specimen::with_in_situ`] or
//! [`Specimen::with_stress`]; ρ the density of the initial pressure; the reference positions),
//! with the support factor `s(t) = 1` before t_e, `1 − (t − t_e)/T_r` during the relaxation, 0
//! after. So until t_e each rock particle feels exactly the pair forces it felt with the core in
//! place: a body that starts in equilibrium stays in it, to round-off (measured in
//! `docs/rock-tests.md`), whatever the opening's shape or the packing. The force keeps its
//! initial direction (not a follower load: the wall's rotation before the support is gone is
//! small in rock). Only particles within the kernel support of the core carry it. Its work is
//! not in the energy equation. The plain gradient is used: with the corrected momentum
//! ([`Builder::corrected_momentum`](crate::simulation::Builder::corrected_momentum)) or a core
//! within 2h of a mirror wall (its ghosts' share) the balance before t_e is approximate, and so
//! it is next to a particle that starts failed (PDSM `Flag`), whose stress the support does not
//! degrade as the coupling does.
//!
//! Shapes (lengths in m, angles in rad, counter-clockwise from +x):
//! - [`Opening::Circle`]: `|x − c| < r`;
//! - [`Opening::Ellipse`]: semi-axes a along the direction `angle`, b across it;
//! - [`Opening::Polygon`]: a simple polygon (vertices in either order);
//! - [`Opening::Horseshoe`]: the arched (D-shaped) tunnel profile: a semicircular crown of
//!   radius r centred at c above the springline y = c_y, vertical side walls `|x − c_x| = r`
//!   from the springline down to the flat invert at `c_y − wall_height`.

use crate::error::{Error, Result, non_negative, positive};
use crate::math::Vector;
use crate::specimen::{Specimen, point_in_polygon};
use serde::{Deserialize, Serialize};

/// An opening's shape (see the [module docs](self)).
///
/// ```
/// use iksph::opening::Opening;
/// use iksph::Vector;
/// let tunnel = Opening::horseshoe(Vector::new(0.0, 0.0), 2.0, 1.5).unwrap();
/// assert!(tunnel.contains(Vector::new(0.0, 1.9)));   // under the crown
/// assert!(!tunnel.contains(Vector::new(1.9, 1.0)));  // outside the arch
/// assert!(tunnel.contains(Vector::new(1.9, -1.0)));  // between the walls
/// assert!(!tunnel.contains(Vector::new(0.0, -1.6))); // below the invert
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Opening {
    /// A circle.
    Circle {
        /// Centre \[m\].
        centre: Vector,
        /// Radius \[m\].
        radius: f64,
    },
    /// An ellipse.
    Ellipse {
        /// Centre \[m\].
        centre: Vector,
        /// Semi-axis along `angle` \[m\].
        a: f64,
        /// Semi-axis across it \[m\].
        b: f64,
        /// Direction of the a axis from +x \[rad\].
        angle: f64,
    },
    /// A simple polygon.
    Polygon {
        /// Vertices \[m\].
        vertices: Vec<Vector>,
    },
    /// The arched (D-shaped) tunnel profile.
    Horseshoe {
        /// Centre of the crown's arch, on the springline \[m\].
        centre: Vector,
        /// Radius of the arch, half the span \[m\].
        radius: f64,
        /// Height of the vertical side walls below the springline \[m\].
        wall_height: f64,
    },
}

fn finite_point(name: &'static str, p: Vector) -> Result<Vector> {
    if p.is_finite() {
        Ok(p)
    } else {
        Err(Error::NonFiniteInput { name, index: 0 })
    }
}

impl Opening {
    /// A circle of `radius` > 0 around `centre`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius`; [`Error::NonFiniteInput`] naming
    /// `opening_centre`.
    pub fn circle(centre: Vector, radius: f64) -> Result<Self> {
        Ok(Opening::Circle {
            centre: finite_point("opening_centre", centre)?,
            radius: positive("radius", radius)?,
        })
    }
    /// An ellipse of semi-axes `a` (along `angle` from +x, rad) and `b` around `centre`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `semi_axis` or `angle`; [`Error::NonFiniteInput`]
    /// naming `opening_centre`.
    pub fn ellipse(centre: Vector, a: f64, b: f64, angle: f64) -> Result<Self> {
        if !angle.is_finite() {
            return Err(Error::InvalidParameter {
                name: "angle",
                value: angle,
                reason: "must be finite",
            });
        }
        Ok(Opening::Ellipse {
            centre: finite_point("opening_centre", centre)?,
            a: positive("semi_axis", a)?,
            b: positive("semi_axis", b)?,
            angle,
        })
    }
    /// A simple polygon (at least 3 finite vertices, no self-intersection).
    ///
    /// # Errors
    /// As [`Specimen::polygon`]'s checks of its vertices.
    pub fn polygon(vertices: &[Vector]) -> Result<Self> {
        crate::specimen::check_polygon(vertices)?;
        Ok(Opening::Polygon {
            vertices: vertices.to_vec(),
        })
    }
    /// The arched tunnel profile: crown radius `radius` > 0 centred at `centre` on the
    /// springline, side walls `wall_height` ≥ 0 below it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius` or `wall_height`; [`Error::NonFiniteInput`]
    /// naming `opening_centre`.
    pub fn horseshoe(centre: Vector, radius: f64, wall_height: f64) -> Result<Self> {
        Ok(Opening::Horseshoe {
            centre: finite_point("opening_centre", centre)?,
            radius: positive("radius", radius)?,
            wall_height: non_negative("wall_height", wall_height)?,
        })
    }
    /// Whether x lies inside the opening.
    pub fn contains(&self, x: Vector) -> bool {
        match self {
            Opening::Circle { centre, radius } => (x - *centre).length() < *radius,
            Opening::Ellipse {
                centre,
                a,
                b,
                angle,
            } => {
                let (s, c) = angle.sin_cos();
                let d = x - *centre;
                let (u, v) = (c * d.x + s * d.y, -s * d.x + c * d.y);
                (u / a).powi(2) + (v / b).powi(2) < 1.0
            }
            Opening::Polygon { vertices } => point_in_polygon(x, vertices),
            Opening::Horseshoe {
                centre,
                radius,
                wall_height,
            } => {
                let d = x - *centre;
                if d.y >= 0.0 {
                    d.length() < *radius
                } else {
                    d.x.abs() < *radius && -d.y < *wall_height
                }
            }
        }
    }
}

impl Specimen {
    /// Remove the particles inside `opening`; returns how many.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `opening` if it would remove every particle.
    pub fn excavate(&mut self, opening: &Opening) -> Result<usize> {
        if self.positions().iter().all(|&x| opening.contains(x)) {
            return Err(Error::InvalidParameter {
                name: "opening",
                value: self.len() as f64,
                reason: "the opening would remove every particle",
            });
        }
        Ok(self.retain(|x| !opening.contains(x)))
    }
}

/// An opening excavated during the run: its core is replaced by the support it gave the wall,
/// released at `start` at once or over a relaxation time (see the [module docs](self)).
///
/// ```
/// use iksph::opening::{Excavation, Opening};
/// use iksph::Vector;
/// let hole = Opening::circle(Vector::ZERO, 0.5).unwrap();
/// // Excavated at 1 ms, the support relaxed linearly over 2 ms:
/// let e = Excavation::new(hole, 1e-3).unwrap().with_relaxation(2e-3).unwrap();
/// assert_eq!(e.support_at(0.5e-3), 1.0);
/// assert!((e.support_at(2e-3) - 0.5).abs() < 1e-12);
/// assert_eq!(e.support_at(4e-3), 0.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Excavation {
    opening: Opening,
    start: f64,
    relaxation_time: f64,
}

impl Excavation {
    /// Excavate `opening` at time `start` ≥ 0 \[s\], instantly (0: the wall is free from the
    /// first step, as [`Specimen::excavate`] but with the same wall as a delayed one).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `excavation_time` (negative or not finite).
    pub fn new(opening: Opening, start: f64) -> Result<Self> {
        Ok(Self {
            opening,
            start: non_negative("excavation_time", start)?,
            relaxation_time: 0.0,
        })
    }
    /// Release the support linearly over `relaxation_time` ≥ 0 \[s\] from the excavation time
    /// (0: at once).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `relaxation_time` (negative or not finite).
    pub fn with_relaxation(mut self, relaxation_time: f64) -> Result<Self> {
        self.relaxation_time = non_negative("relaxation_time", relaxation_time)?;
        Ok(self)
    }
    /// The support factor s(t) ∈ \[0, 1\]: 1 before the excavation, falling linearly over the
    /// relaxation time, 0 after.
    #[inline]
    pub fn support_at(&self, t: f64) -> f64 {
        if t < self.start {
            1.0
        } else if self.relaxation_time > 0.0 {
            (1.0 - (t - self.start) / self.relaxation_time).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
    /// The opening.
    pub fn opening(&self) -> &Opening {
        &self.opening
    }
    /// The excavation time t_e \[s\].
    pub fn start(&self) -> f64 {
        self.start
    }
    /// The relaxation time T_r \[s\] (0: instant).
    pub fn relaxation_time(&self) -> f64 {
        self.relaxation_time
    }
}

/// One excavation's support as the solver applies it.
#[derive(Clone, Debug)]
struct Support {
    spec: Excavation,
    /// The rock particles it acts on (ascending).
    ids: Vec<u32>,
    /// Their full support forces \[N/m\].
    force: Vec<Vector>,
    /// The total support force at the last evaluation \[N/m\].
    total: Vector,
}

/// The supports of every excavation (empty: inactive, one branch per step).
#[derive(Clone, Debug, Default)]
pub(crate) struct Supports {
    supports: Vec<Support>,
}

impl Supports {
    /// Compute each excavation's support from the initial state of `sp` (densities `density`,
    /// kernel `kernel` of support radius `support` and smoothing length h), then remove the
    /// cores from `sp`. A particle inside several openings belongs to the first.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `opening` if an opening holds no particle (the value
    /// is its index), or the openings hold every particle.
    pub(crate) fn new<K: crate::kernel::Kernel>(
        excavations: Vec<Excavation>,
        sp: &mut Specimen,
        density: &[f64],
        kernel: &K,
        h: f64,
    ) -> Result<Self> {
        if excavations.is_empty() {
            return Ok(Self::default());
        }
        let support = K::SUPPORT * h;
        let x = sp.positions().to_vec();
        let n = x.len();
        // The excavation each particle belongs to (u32::MAX: rock).
        let owner: Vec<u32> = x
            .iter()
            .map(|&p| {
                excavations
                    .iter()
                    .position(|e| e.opening.contains(p))
                    .map_or(u32::MAX, |k| k as u32)
            })
            .collect();
        for k in 0..excavations.len() {
            if !owner.contains(&(k as u32)) {
                return Err(Error::InvalidParameter {
                    name: "opening",
                    value: k as f64,
                    reason: "an excavated opening contains no particle",
                });
            }
        }
        if owner.iter().all(|&o| o != u32::MAX) {
            return Err(Error::InvalidParameter {
                name: "opening",
                value: n as f64,
                reason: "the openings would remove every particle",
            });
        }
        let area = sp.areas();
        let mass: Vec<f64> = (0..n).map(|i| density[i] * area[i]).collect();
        let p_mat: Vec<crate::math::Matrix> = (0..n)
            .map(|i| sp.stress[i].in_plane() / (density[i] * density[i]))
            .collect();
        // The core particles on a grid of cell `support`.
        let cell = |p: Vector| {
            (
                (p.x / support).floor() as i64,
                (p.y / support).floor() as i64,
            )
        };
        let mut grid: std::collections::HashMap<(i64, i64), Vec<u32>> =
            std::collections::HashMap::new();
        for (j, &o) in owner.iter().enumerate() {
            if o != u32::MAX {
                grid.entry(cell(x[j])).or_default().push(j as u32);
            }
        }
        // The rock's new indices (retain keeps the order).
        let mut new_index = vec![u32::MAX; n];
        let mut next = 0u32;
        for i in 0..n {
            if owner[i] == u32::MAX {
                new_index[i] = next;
                next += 1;
            }
        }
        let mut supports: Vec<Support> = excavations
            .into_iter()
            .map(|spec| Support {
                spec,
                ids: Vec::new(),
                force: Vec::new(),
                total: Vector::ZERO,
            })
            .collect();
        let mut f = vec![Vector::ZERO; supports.len()];
        for i in (0..n).filter(|&i| owner[i] == u32::MAX) {
            f.fill(Vector::ZERO);
            let (cx, cy) = cell(x[i]);
            for gx in cx - 1..=cx + 1 {
                for gy in cy - 1..=cy + 1 {
                    for &j in grid.get(&(gx, gy)).map_or(&[][..], |v| v.as_slice()) {
                        let j = j as usize;
                        let x_ij = x[i] - x[j];
                        let r = x_ij.length();
                        if r < support {
                            let g = kernel.grad(x_ij, r, h);
                            f[owner[j] as usize] += (p_mat[i] + p_mat[j]) * g * (mass[i] * mass[j]);
                        }
                    }
                }
            }
            for (s, &fk) in supports.iter_mut().zip(&f) {
                if fk != Vector::ZERO {
                    s.ids.push(new_index[i]);
                    s.force.push(fk);
                }
            }
        }
        sp.retain_indexed(|i| owner[i] == u32::MAX);
        Ok(Self { supports })
    }

    /// Whether any excavation is set.
    #[inline]
    pub(crate) fn active(&self) -> bool {
        !self.supports.is_empty()
    }

    /// Add the supports at time t to the accelerations (serial: the result does not depend on
    /// the thread count).
    pub(crate) fn apply(&mut self, t: f64, mass: &[f64], accel: &mut [Vector]) {
        for sup in &mut self.supports {
            sup.total = Vector::ZERO;
            let s = sup.spec.support_at(t);
            if s == 0.0 {
                continue;
            }
            for (&i, &f) in sup.ids.iter().zip(&sup.force) {
                let i = i as usize;
                accel[i] += f * (s / mass[i]);
                sup.total += f * s;
            }
        }
    }

    /// Per excavation: its spec, the particles its support acts on and the total support
    /// force of the last evaluation \[N/m\].
    pub(crate) fn supports(&self) -> impl Iterator<Item = (&Excavation, &[u32], Vector)> + '_ {
        self.supports
            .iter()
            .map(|s| (&s.spec, s.ids.as_slice(), s.total))
    }
}
