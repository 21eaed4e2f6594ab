//! Confining pressure: a traction boundary on named faces that follows the deforming surface
//! (issue 17), so a specimen can be held at a constant σ3 while platens load it (a biaxial,
//! plane-strain "triaxial" test) or a block can be held in its in-situ stress.
//!
//! **Model.** At build, the particles of each named face of the specimen's bounding box are
//! collected (those within 0.6 Δx of the face: the outer column of a square lattice, and both
//! staggered columns of a hexagonal one, whose rows alternate by 0.54 Δx) and ordered counter-clockwise around the body
//! (bottom: +x, right: +y, top: −x, left: −y). At every force evaluation, face particle k with
//! chain neighbours k−1 and k+1 at the current positions gets the force
//!
//! `f_k = p(t) · J (x_{k+1} − x_{k−1}) / 2`  \[N per m of thickness\],  `J(t_x, t_y) = (−t_y, t_x)`,
//!
//! the pressure times the inward normal of its tributary chord (at the two ends of a chain the
//! one segment to the neighbour, whole: the end particle also carries the half cell out to the
//! corner). A far-field stress σ_b instead of a pressure ([`Confinement::stress`], to hold an
//! anisotropic in-situ field) gives the traction of σ_b on the same chord,
//! `f_k = −σ_b · J (x_{k+1} − x_{k−1}) / 2` (σ_b = −p I is the pressure). On an undeformed face of N particles at spacing Δx the forces add up to `p N Δx`,
//! the face's length times p; as the face bulges, shortens or tilts the chords follow it, so the
//! load stays a pressure normal to the current surface (a follower load, as a membrane or a
//! fluid applies it). The force enters the particle's acceleration after the pair sums, like
//! gravity. The work it does is not in the energy equation.
//!
//! **Sign convention.** p > 0 is a compression (a confining pressure); the traction on the face
//! is `t = −p n` with n the outward normal, so a body held at p carries σ_nn = −p
//! (tension-positive stresses).
//!
//! **What it is not.** The particles of a face are those of the initial bounding box: a crack
//! that opens a new surface is not loaded (a jacket, not a fluid that enters the cracks). SPH's
//! own surface force of a uniform stress is spread over the outer two rows (the kernel's
//! truncated support); the pressure acts on the outer row only, so the rows next to a confined
//! face carry a small boundary layer (measured in `docs/rock-tests.md`).

use crate::error::{Error, Result, non_negative};
use crate::math::Vector;
use serde::{Deserialize, Serialize};

/// A face of the specimen's bounding box.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    /// y = min.
    Bottom,
    /// y = max.
    Top,
    /// x = min.
    Left,
    /// x = max.
    Right,
}

impl Face {
    /// The face's name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Face::Bottom => "bottom",
            Face::Top => "top",
            Face::Left => "left",
            Face::Right => "right",
        }
    }
}

/// A confining pressure on named faces, optionally ramped in.
///
/// ```
/// use iksph::confinement::{Confinement, Face};
/// // σ3 = 5 MPa on the two sides, ramped in over 1 ms:
/// let c = Confinement::new(5e6, &[Face::Left, Face::Right]).unwrap().with_ramp(1e-3).unwrap();
/// assert_eq!(c.pressure_at(0.5e-3), 2.5e6);
/// assert_eq!(c.pressure_at(2e-3), 5e6);
/// assert!(Confinement::new(-1.0, &[Face::Left]).is_err());
/// // An anisotropic far field, σ_xx = −2, σ_yy = −4 MPa, on all four faces:
/// let all = [Face::Bottom, Face::Right, Face::Top, Face::Left];
/// let c = Confinement::stress(-2e6, -4e6, 0.0, &all).unwrap();
/// assert_eq!(c.pressure(), 3e6);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Confinement {
    /// The boundary stress σ_b (xx, yy, xy), tension-positive \[Pa\]; −p I for a pressure.
    stress: [f64; 3],
    faces: Vec<Face>,
    ramp_time: f64,
}

fn check_faces(faces: &[Face]) -> Result<()> {
    let twice = faces
        .iter()
        .enumerate()
        .any(|(k, f)| faces[..k].contains(f));
    if faces.is_empty() || twice {
        return Err(Error::InvalidParameter {
            name: "faces",
            value: faces.len() as f64,
            reason: "name at least one face of the bounding box, each at most once",
        });
    }
    Ok(())
}

impl Confinement {
    /// A pressure `pressure_pa` ≥ 0 \[Pa\] (compression-positive) on `faces` (at least one, none
    /// twice).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `pressure_pa` (negative or not finite) or `faces`
    /// (empty, or a face named twice: the value is the number of faces given).
    pub fn new(pressure_pa: f64, faces: &[Face]) -> Result<Self> {
        let p = non_negative("pressure_pa", pressure_pa)?;
        check_faces(faces)?;
        Ok(Self {
            stress: [-p, -p, 0.0],
            faces: faces.to_vec(),
            ramp_time: 0.0,
        })
    }
    /// The traction of a far-field stress σ_b = (xx, yy, xy) \[Pa\] (tension-positive) on
    /// `faces`, following the surface: what holds a body in a uniform anisotropic in-situ
    /// stress (`Confinement::stress(−K0 S, −S, 0, …)`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `boundary_stress` (a component not finite) or
    /// `faces`.
    pub fn stress(xx: f64, yy: f64, xy: f64, faces: &[Face]) -> Result<Self> {
        crate::error::finite_all("boundary_stress", &[xx, yy, xy])?;
        check_faces(faces)?;
        Ok(Self {
            stress: [xx, yy, xy],
            faces: faces.to_vec(),
            ramp_time: 0.0,
        })
    }
    /// Ramp the pressure linearly from 0 over `ramp_time` \[s\] (0: the full pressure from the
    /// start, for a body that starts in its in-situ stress).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `ramp_time` (negative or not finite).
    pub fn with_ramp(mut self, ramp_time: f64) -> Result<Self> {
        self.ramp_time = non_negative("ramp_time", ramp_time)?;
        Ok(self)
    }
    /// The ramp factor at time t, in \[0, 1\].
    #[inline]
    fn ramp(&self, t: f64) -> f64 {
        if self.ramp_time > 0.0 && t < self.ramp_time {
            t / self.ramp_time
        } else {
            1.0
        }
    }
    /// The pressure at time t \[Pa\] (for a boundary stress: minus its in-plane mean).
    #[inline]
    pub fn pressure_at(&self, t: f64) -> f64 {
        self.pressure() * self.ramp(t)
    }
    /// The full pressure \[Pa\] (for a boundary stress: minus its in-plane mean).
    pub fn pressure(&self) -> f64 {
        -0.5 * (self.stress[0] + self.stress[1])
    }
    /// The full boundary stress σ_b = (xx, yy, xy) \[Pa\], tension-positive (−p I for a
    /// pressure).
    pub fn boundary_stress(&self) -> [f64; 3] {
        self.stress
    }
    /// The confined faces.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }
    /// The ramp time \[s\].
    pub fn ramp_time(&self) -> f64 {
        self.ramp_time
    }
}

/// The confinement as the solver applies it: each face's particles in counter-clockwise order.
#[derive(Clone, Debug, Default)]
pub(crate) struct Chains {
    spec: Option<Confinement>,
    /// Per face, its particle indices.
    chains: Vec<(Face, Vec<u32>)>,
    /// The total force applied to each face at the last evaluation \[N/m\].
    force: Vec<Vector>,
}

impl Chains {
    /// Collect the face particles of `positions` (within `0.6 dx` of each named face of their
    /// bounding box).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `faces` if a face holds fewer than two particles.
    pub(crate) fn new(spec: Confinement, positions: &[Vector], dx: f64) -> Result<Self> {
        let (lo, hi) = positions.iter().fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), &x| (lo.min(x), hi.max(x)),
        );
        // The outer column of a square lattice (the next lies 1 Δx in); both staggered columns
        // of a hexagonal one (0.54 Δx apart; the next 1.07 Δx in).
        let tol = 0.6 * dx;
        let mut chains = Vec::with_capacity(spec.faces.len());
        for &face in &spec.faces {
            let on = |x: Vector| match face {
                Face::Bottom => x.y - lo.y <= tol,
                Face::Top => hi.y - x.y <= tol,
                Face::Left => x.x - lo.x <= tol,
                Face::Right => hi.x - x.x <= tol,
            };
            // Counter-clockwise: the key increases along the chain.
            let key = |x: Vector| match face {
                Face::Bottom => x.x,
                Face::Right => x.y,
                Face::Top => -x.x,
                Face::Left => -x.y,
            };
            let mut ids: Vec<u32> = (0..positions.len() as u32)
                .filter(|&i| on(positions[i as usize]))
                .collect();
            if ids.len() < 2 {
                return Err(Error::InvalidParameter {
                    name: "faces",
                    value: ids.len() as f64,
                    reason: "a confined face holds fewer than two particles",
                });
            }
            ids.sort_by(|&a, &b| {
                key(positions[a as usize])
                    .total_cmp(&key(positions[b as usize]))
                    .then(a.cmp(&b))
            });
            chains.push((face, ids));
        }
        let force = vec![Vector::ZERO; chains.len()];
        Ok(Self {
            spec: Some(spec),
            chains,
            force,
        })
    }

    /// Whether a confinement is set.
    #[inline]
    pub(crate) fn active(&self) -> bool {
        self.spec.is_some()
    }

    /// Add the pressure forces at time t to the accelerations (serial, in chain order: the
    /// result does not depend on the thread count).
    pub(crate) fn apply(&mut self, t: f64, x: &[Vector], mass: &[f64], accel: &mut [Vector]) {
        let Some(spec) = &self.spec else {
            return;
        };
        let r = spec.ramp(t);
        let [sxx, syy, sxy] = spec.stress.map(|c| c * r);
        for ((_, ids), total) in self.chains.iter().zip(&mut self.force) {
            *total = Vector::ZERO;
            let n = ids.len();
            for k in 0..n {
                let (a, b) = (ids[k.saturating_sub(1)], ids[(k + 1).min(n - 1)]);
                let chord = x[b as usize] - x[a as usize];
                // Interior: half the chord over k−1..k+1; ends: the one segment, whole.
                let weight = if k == 0 || k == n - 1 { 1.0 } else { 0.5 };
                // −σ_b · (inward normal × length) = σ_b · (outward normal × length).
                let out = Vector::new(chord.y, -chord.x) * weight;
                let f = Vector::new(sxx * out.x + sxy * out.y, sxy * out.x + syy * out.y);
                let i = ids[k] as usize;
                accel[i] += f / mass[i];
                *total += f;
            }
        }
    }

    /// The total force applied to each confined face at the last evaluation \[N/m\], with the
    /// face.
    pub(crate) fn forces(&self) -> impl Iterator<Item = (Face, Vector)> + '_ {
        self.chains
            .iter()
            .map(|c| c.0)
            .zip(self.force.iter().copied())
    }

    /// The confinement as given.
    pub(crate) fn spec(&self) -> Option<&Confinement> {
        self.spec.as_ref()
    }
}
