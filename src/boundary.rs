//! Virtual-particle walls: fixed walls, rollers and rigid loading platens, as Type II mirror
//! ghosts (Liu & Liu 2003; PHYSICS.md A.16) or as a fixed lattice of dummy particles
//! ([`WallModel::Dummy`]; Marrone et al. 2011, Adami et al. 2012).
//!
//! A wall is an infinite line through `point` with unit normal `n` pointing **into the
//! material**. For every real particle i within the support radius of the wall, each particle j
//! of i's neighbourhood (and i itself) that also lies within the support radius contributes a
//! ghost at the mirror position `x_g = x_j − 2((x_j − x_w)·n) n`, with
//!
//! - ρ_g = ρ_j, m_g = m_j, p_g = p_j, S_g = M S_j M with M = I − 2 n⊗n;
//! - free slip (frictionless): `v_g = v_j − 2((v_j − v_w)·n) n`; no slip: `v_g = 2 v_w − v_j`.
//!
//! Ghosts contribute only to the sums of real particles and are never stored or integrated (a
//! ghost of j within the support of i always comes from a j within the support of i, so the
//! existing neighbour list suffices). The wall **reaction** is the force the material exerts on the
//! wall, `−Σ_i m_i a_i^(ghost)` \[N per m of thickness\]; for a platen pressing a specimen, the
//! axial stress is `|reaction · n| / width`.
//!
//! **Dummy walls** ([`WallModel::Dummy`]): the mirror ghosts of a face that is not a lattice row
//! (a rotated or irregular packing) leave gaps of up to 2Δx across the wall, a seam that takes up
//! most of a platen's closure (docs/validation.md). A dummy wall instead places its own square
//! lattice of spacing Δx behind the wall, rows at `(k + ½)Δx` (k = 0, 1, … while inside the
//! support), columns at a phase fixed at build from the real particle nearest the wall (so on an
//! aligned face the dummies sit exactly where the mirror ghosts would). Dummy d takes the state
//! interpolated at its mirror point `x_m = x_d + 2 δ_d n` (δ_d its depth behind the wall) by
//! linear moving least squares (exact for a linear field; Shepard's
//! `Σ_j V_j q_j W(x_m − x_j) / Σ_j V_j W(x_m − x_j)` where fewer than three particles, or
//! particles on one line, make it ill-posed), then mirrored as a ghost's is: ρ_d = ρ̃,
//! σ_d = M σ̃ M, v_d from ṽ by the slip rule, volume Δx² (m_d = ρ_d Δx²). A dummy with no real
//! particle within the support of its mirror point is left out. The reaction is read as for the
//! mirror wall, from the dummies' pair forces.

use crate::error::{Error, Result, non_negative};
use crate::math::Vector;

/// Tangential condition at a wall.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Slip {
    /// Frictionless: the tangential velocity is free, the shear traction zero.
    #[default]
    Free,
    /// No slip: the material sticks to the wall.
    NoSlip,
}

/// How a wall appears in the pair sums (see the module documentation).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallModel {
    /// Mirror ghosts of the real particles near the wall (Type II): exact on a face that is a
    /// lattice row, a seam on any other face.
    #[default]
    Mirror,
    /// A fixed lattice of dummy particles behind the wall with the state interpolated at their
    /// mirror points: any face. On a face that is not a lattice row it still leaves part of the
    /// contact soft (a 25 mm block rotated by 30°: −12 % of the aligned modulus at Δx 1.25 mm,
    /// −9 % at 0.625 mm, through SPH's zero-energy mode excited at the ragged contact), and with
    /// h = 2 Δx such a block is unstable: use it at the default h = 1.2 Δx
    /// (docs/validation.md, "Free surfaces").
    Dummy,
}

/// A planar wall, possibly moving at a prescribed velocity (a rigid platen).
///
/// ```
/// use iksph::{Vector, boundary::{Slip, Wall}};
/// // Top platen of a 0.1 m tall specimen, pressing down at 5 mm/s after a 1 ms ramp:
/// let top = Wall::new(Vector::new(0.0, 0.1), Vector::new(0.0, -1.0), Slip::Free)
///     .moving(Vector::new(0.0, -5e-3)).with_ramp(1e-3).unwrap();
/// assert_eq!(top.velocity_at(0.5e-3), Vector::new(0.0, -2.5e-3));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    point: Vector,
    normal: Vector,
    slip: Slip,
    model: WallModel,
    velocity: Vector,
    ramp_time: f64,
    displacement: Vector,
    reaction: Vector,
}

impl Wall {
    /// A fixed wall through `point` with a normal pointing into the material (normalised on
    /// [`build`](crate::Builder::build); a zero or non-finite normal is refused there).
    pub fn new(point: Vector, normal: Vector, slip: Slip) -> Self {
        Self {
            point,
            normal,
            slip,
            model: WallModel::Mirror,
            velocity: Vector::ZERO,
            ramp_time: 0.0,
            displacement: Vector::ZERO,
            reaction: Vector::ZERO,
        }
    }
    /// A fixed frictionless roller on `face` of the box `lo`–`hi` (e.g. a specimen's
    /// [`bounds`](crate::Specimen::bounds)), its normal into the box.
    pub fn roller(face: crate::confinement::Face, lo: Vector, hi: Vector) -> Self {
        use crate::confinement::Face;
        match face {
            Face::Bottom => Wall::new(lo, Vector::Y, Slip::Free),
            Face::Left => Wall::new(lo, Vector::X, Slip::Free),
            Face::Right => Wall::new(hi, -Vector::X, Slip::Free),
            Face::Top => Wall::new(hi, -Vector::Y, Slip::Free),
        }
    }
    /// The wall moves at `velocity` \[m/s\] (a rigid loading platen).
    pub fn moving(mut self, velocity: Vector) -> Self {
        self.velocity = velocity;
        self
    }
    /// Represent the wall by `model` (default [`WallModel::Mirror`]).
    pub fn with_model(mut self, model: WallModel) -> Self {
        self.model = model;
        self
    }
    /// Ramp the velocity linearly from 0 over `ramp_time` \[s\] (avoids a loading shock).
    pub fn with_ramp(mut self, ramp_time: f64) -> Result<Self> {
        self.ramp_time = non_negative("ramp_time", ramp_time)?;
        Ok(self)
    }
    /// Prescribed velocity at time t \[m/s\].
    #[inline]
    pub fn velocity_at(&self, t: f64) -> Vector {
        if self.ramp_time > 0.0 && t < self.ramp_time {
            self.velocity * (t / self.ramp_time)
        } else {
            self.velocity
        }
    }
    /// Time \[s\] at which the wall has travelled `distance` \[m\] (the integral of
    /// [`velocity_at`](Wall::velocity_at)): with speed v and ramp T,
    /// `√(2 d T / v)` while `d ≤ v T / 2`, else `d / v + T / 2`; ∞ for a wall at rest.
    ///
    /// ```
    /// use iksph::{Vector, boundary::{Slip, Wall}};
    /// let w = Wall::new(Vector::ZERO, Vector::Y, Slip::Free).moving(Vector::new(0.0, 2.0));
    /// assert_eq!(w.time_to_travel(1.0), 0.5);
    /// let w = w.with_ramp(1.0).unwrap();
    /// assert_eq!(w.time_to_travel(1.0), 1.0); // covers v T / 2 = 1 m during the ramp
    /// assert_eq!(w.time_to_travel(3.0), 2.0);
    /// ```
    pub fn time_to_travel(&self, distance: f64) -> f64 {
        let v = self.velocity.length();
        let t = self.ramp_time;
        if v == 0.0 {
            f64::INFINITY
        } else if distance <= 0.5 * v * t {
            (2.0 * distance * t / v).sqrt()
        } else {
            distance / v + 0.5 * t
        }
    }
    /// Current point on the wall \[m\].
    pub fn point(&self) -> Vector {
        self.point
    }
    /// Unit normal into the material.
    pub fn normal(&self) -> Vector {
        self.normal
    }
    /// Total displacement since the start \[m\].
    pub fn displacement(&self) -> Vector {
        self.displacement
    }
    /// Force the material exerts on the wall at the last rate evaluation \[N/m\].
    pub fn reaction(&self) -> Vector {
        self.reaction
    }
    /// Tangential condition.
    pub fn slip(&self) -> Slip {
        self.slip
    }
    /// How the wall appears in the pair sums.
    pub fn model(&self) -> WallModel {
        self.model
    }

    pub(crate) fn validate(&mut self, index: usize) -> Result<()> {
        let len = self.normal.length();
        if !(self.point.is_finite() && self.velocity.is_finite() && len.is_finite() && len > 0.0) {
            return Err(Error::InvalidWall { wall: index });
        }
        self.normal /= len;
        Ok(())
    }

    pub(crate) fn advance(&mut self, t: f64, dt: f64) {
        let d = self.velocity_at(t + 0.5 * dt) * dt;
        self.point += d;
        self.displacement += d;
    }

    /// Put back the moving state saved in a checkpoint.
    pub(crate) fn restore(&mut self, point: Vector, displacement: Vector, reaction: Vector) {
        self.point = point;
        self.displacement = displacement;
        self.reaction = reaction;
    }

    pub(crate) fn set_reaction(&mut self, r: Vector) {
        self.reaction = r;
    }

    pub(crate) fn geometry(&self, t: f64) -> WallGeometry {
        WallGeometry {
            point: self.point,
            normal: self.normal,
            velocity: self.velocity_at(t),
            no_slip: self.slip == Slip::NoSlip,
            dummy: self.model == WallModel::Dummy,
        }
    }
}

/// Snapshot of a wall at one rate evaluation (what the hot loop reads).
#[derive(Copy, Clone, Debug)]
pub(crate) struct WallGeometry {
    pub point: Vector,
    pub normal: Vector,
    pub velocity: Vector,
    pub no_slip: bool,
    /// A dummy-lattice wall (skipped by the mirror-ghost loops).
    pub dummy: bool,
}

impl WallGeometry {
    /// Signed distance of x from the wall, positive on the material side.
    #[inline]
    pub fn distance(&self, x: Vector) -> f64 {
        (x - self.point).dot(self.normal)
    }
    /// Unit tangent `(−n_y, n_x)`.
    #[inline]
    pub fn tangent(&self) -> Vector {
        Vector::new(-self.normal.y, self.normal.x)
    }
    /// Ghost velocity of a particle with velocity v.
    #[inline]
    pub fn ghost_velocity(&self, v: Vector) -> Vector {
        if self.no_slip {
            self.velocity * 2.0 - v
        } else {
            v - self.normal * (2.0 * (v - self.velocity).dot(self.normal))
        }
    }
}
