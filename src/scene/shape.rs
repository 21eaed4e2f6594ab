//! The specimen of `[specimen]`: rectangle, disc (optionally with flats) or polygon, refused
//! before allocating when its run would not fit in memory.

use super::Scene;
use super::checks::{Check, bad, non_negative, point, positive, required, unused};
use super::memory::{BYTES_PER_PARTICLE, memory_estimate};
use super::spec::Shape;
use crate::math::Vector;
use crate::specimen::{Packing, Specimen};

/// `[specimen] packing` (with its jitter fields) as the library's [`Packing`].
fn packing(scene: &Scene) -> Check<Packing> {
    let sp = &scene.specimen;
    if !sp.packing.is_jittered() {
        let why = "only with packing = \"jittered\" or \"relaxed\"";
        unused("specimen.jitter_fraction", &sp.jitter_fraction, why)?;
        unused("specimen.jitter_seed", &sp.jitter_seed, why)?;
    }
    let fraction = non_negative(
        "specimen.jitter_fraction",
        sp.jitter_fraction.unwrap_or(0.2),
    )?;
    if fraction > 0.5 {
        return bad(
            "specimen.jitter_fraction",
            format!("must lie in [0, 0.5], got {fraction}"),
        );
    }
    let seed = sp.jitter_seed.unwrap_or(1);
    Ok(sp.packing.packing(fraction, seed, sp.h_over_dx))
}

/// The specimen of `[specimen]` and its nominal size (width, height) or (D, D), filled with
/// the scene's packing.
pub(super) fn shape(scene: &Scene, dx: f64, memory: f64) -> Check<(Specimen, Vector)> {
    let packing = packing(scene)?;
    let (s, size, region) = square_shape(scene, dx, memory)?;
    if packing == Packing::Square {
        return Ok((s, size));
    }
    let (lo, hi) = region.bounds;
    let s = Specimen::filled(lo, hi, dx, packing, |p| (region.inside)(p))
        .map_err(|e| ("specimen".to_string(), e.to_string()))?;
    Ok((s, size))
}

/// A shape's region: its bounding box and membership test.
struct Region {
    bounds: (Vector, Vector),
    inside: Box<dyn Fn(Vector) -> bool>,
}

/// The square-lattice specimen of `[specimen]`, its nominal size and its region.
fn square_shape(scene: &Scene, dx: f64, memory: f64) -> Check<(Specimen, Vector, Region)> {
    let sp = &scene.specimen;
    let lib = |field: &str, e: crate::Error| (field.to_string(), e.to_string());
    match sp.shape {
        Shape::Rectangle => {
            let why = "for shape = \"rectangle\"";
            let w = positive(
                "specimen.width_m",
                required("specimen.width_m", sp.width_m, why)?,
            )?;
            let h = positive(
                "specimen.height_m",
                required("specimen.height_m", sp.height_m, why)?,
            )?;
            unused("specimen.diameter_m", &sp.diameter_m, why)?;
            unused("specimen.flat_angle_deg", &sp.flat_angle_deg, why)?;
            unused("specimen.vertices_m", &sp.vertices_m, why)?;
            small_enough(w, h, dx, memory)?;
            let s = Specimen::rectangle(Vector::ZERO, Vector::new(w, h), dx)
                .map_err(|e| lib("specimen", e))?;
            let region = Region {
                bounds: (Vector::ZERO, Vector::new(w, h)),
                inside: Box::new(move |p| p.x > 0.0 && p.x < w && p.y > 0.0 && p.y < h),
            };
            Ok((s, Vector::new(w, h), region))
        }
        Shape::Disc => {
            let why = "for shape = \"disc\"";
            let d = positive(
                "specimen.diameter_m",
                required("specimen.diameter_m", sp.diameter_m, why)?,
            )?;
            unused("specimen.width_m", &sp.width_m, why)?;
            unused("specimen.height_m", &sp.height_m, why)?;
            unused("specimen.vertices_m", &sp.vertices_m, why)?;
            small_enough(d, d, dx, memory)?;
            let r = 0.5 * d;
            let mut s = Specimen::disc(Vector::ZERO, r, dx).map_err(|e| lib("specimen", e))?;
            let mut flat = f64::INFINITY;
            if let Some(a) = sp.flat_angle_deg {
                let a = non_negative("specimen.flat_angle_deg", a)?;
                if a >= 180.0 {
                    return bad(
                        "specimen.flat_angle_deg",
                        format!("must lie in [0, 180), got {a}"),
                    );
                }
                if a > 0.0 {
                    flat = r * (0.5 * a.to_radians()).cos();
                    s.retain(|x| x.y.abs() < flat);
                }
            }
            let region = Region {
                bounds: (Vector::splat(-r), Vector::splat(r)),
                inside: Box::new(move |p| p.length() < r && p.y.abs() < flat),
            };
            Ok((s, Vector::new(d, d), region))
        }
        Shape::Polygon => {
            let why = "for shape = \"polygon\"";
            let v = sp.vertices_m.as_ref().map_or_else(
                || bad("specimen.vertices_m", format!("is required {why}")),
                Ok,
            )?;
            unused("specimen.width_m", &sp.width_m, why)?;
            unused("specimen.height_m", &sp.height_m, why)?;
            unused("specimen.diameter_m", &sp.diameter_m, why)?;
            unused("specimen.flat_angle_deg", &sp.flat_angle_deg, why)?;
            if v.len() < 3 {
                return bad(
                    "specimen.vertices_m",
                    format!("needs at least 3 vertices, got {}", v.len()),
                );
            }
            let pts = v
                .iter()
                .map(|&p| point("specimen.vertices_m", p))
                .collect::<Check<Vec<_>>>()?;
            let (lo, hi) = pts.iter().fold(
                (
                    Vector::splat(f64::INFINITY),
                    Vector::splat(f64::NEG_INFINITY),
                ),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            small_enough(hi.x - lo.x, hi.y - lo.y, dx, memory)?;
            let s = Specimen::polygon(&pts, dx).map_err(|e| lib("specimen.vertices_m", e))?;
            if s.is_empty() {
                return bad(
                    "specimen.vertices_m",
                    "the polygon holds no lattice point (zero area or smaller than dx_m)",
                );
            }
            let region = Region {
                bounds: (lo, hi),
                inside: Box::new(move |p| crate::specimen::point_in_polygon(p, &pts)),
            };
            Ok((s, hi - lo, region))
        }
    }
}

/// Refuse, before allocating anything, a lattice whose run would need more than 80 % of
/// `have` bytes, with the estimate. The count is the lattice fill's own
/// ([`Specimen::lattice_points`]), so a huge extent in one direction and a tiny one in the
/// other cannot slip through.
fn small_enough(w: f64, h: f64, dx: f64, have: f64) -> Check<()> {
    let n = Specimen::lattice_points(w, h, dx);
    let need = memory_estimate(n);
    if need.is_nan() || need > 0.8 * have {
        return bad(
            "specimen.dx_m",
            format!(
                "would give ≈ {n:.2e} particles and need ≈ {:.2} GB ({} B per particle), more than 80 % of the {:.2} GB available; use a larger spacing",
                need / 1e9,
                BYTES_PER_PARTICLE,
                have / 1e9
            ),
        );
    }
    Ok(())
}
