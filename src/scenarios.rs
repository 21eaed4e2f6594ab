//! Ready-made loading set-ups shared by the examples and the tests.

use crate::boundary::{Slip, Wall};
use crate::error::{Result, positive};
use crate::math::Vector;
use crate::setup::Specimen;

/// Two frictionless rigid platens (Type II mirror walls) on the bottom and top faces of a
/// specimen, closing at a combined speed `speed` \[m/s\] (each moves at `speed/2`), with the
/// velocity ramped up over `ramp_time` \[s\]. Returns `[bottom, top]`.
///
/// The nominal axial strain is `(d_top − d_bottom)·ŷ / H` and the axial stress is
/// `reaction_top · ŷ / W` (compression-positive for both), see [`axial_stress_strain`].
pub fn compression_platens(specimen: &Specimen, speed: f64, ramp_time: f64) -> Result<[Wall; 2]> {
    positive("platen_speed", speed)?;
    let (lo, hi) = specimen.bounds();
    let half = 0.5 * speed;
    Ok([
        Wall::new(lo, Vector::Y, Slip::Free)
            .moving(Vector::new(0.0, half))
            .with_ramp(ramp_time)?,
        Wall::new(hi, -Vector::Y, Slip::Free)
            .moving(Vector::new(0.0, -half))
            .with_ramp(ramp_time)?,
    ])
}

/// Nominal axial (compressive-positive) stress and strain between two platens
/// `[bottom, top]` of [`compression_platens`], for a specimen of initial `width` and `height`.
/// Stress = mean of the two reactions / width \[Pa\]; strain = closure / height.
pub fn axial_stress_strain(walls: &[Wall], width: f64, height: f64) -> (f64, f64) {
    let (b, t) = (&walls[0], &walls[1]);
    let force = 0.5 * (t.reaction().y - b.reaction().y);
    let closure = b.displacement().y - t.displacement().y;
    (force / width, closure / height)
}

/// Extent of the particle centres along x \[m\] (for the lateral strain of a compressed block).
pub fn x_extent(positions: &[Vector]) -> f64 {
    let (lo, hi) = positions
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    hi - lo
}

/// Least-squares slope of y against x over the points (x, y); NaN for fewer than two distinct x.
///
/// ```
/// let pts = [(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)];
/// assert_eq!(iksph::scenarios::least_squares_slope(&pts), 2.0);
/// ```
pub fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx).powi(2))
    });
    num / den
}
