//! Openings (issue 17): tunnels, boreholes and drifts cut out of a specimen before the run
//! ([`Specimen::excavate`]).
//!
//! An opening is a region; excavating it removes every particle whose centre lies inside (on
//! a square lattice the wall is then a staircase of particle faces, as a lattice-cut hole in
//! `accuracy::Hole` is). Removing particles from a body that carries an in-situ stress leaves
//! the new wall out of equilibrium at t = 0: the run starts as an instantaneous excavation,
//! and settles to the static state only with damping (`effects::Damping`, scene
//! `[effects] damping_per_s`). Excavation during a run, and gradual relaxation, are not built.
//!
//! Shapes (lengths in m, angles in rad, counter-clockwise from +x):
//! - [`Opening::Circle`]: `|x − c| < r`;
//! - [`Opening::Ellipse`]: semi-axes a along the direction `angle`, b across it;
//! - [`Opening::Polygon`]: a simple polygon (vertices in either order);
//! - [`Opening::Horseshoe`]: the arched (D-shaped) tunnel profile: a semicircular crown of
//!   radius r centred at c above the springline y = c_y, vertical side walls `|x − c_x| = r`
//!   from the springline down to the flat invert at `c_y − wall_height`.

use crate::error::{Error, Result, positive};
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
            wall_height: crate::error::non_negative("wall_height", wall_height)?,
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
