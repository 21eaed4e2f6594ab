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
