//! The bodies of `[specimen]` and `[[bodies]]`: rectangle, disc (optionally with flats or a
//! concentric hole) or polygon, each placed and moving as given, refused where they overlap and
//! before allocating when their run would not fit in memory.

use super::Scene;
use super::checks::{Check, bad, non_negative, point, positive, required, unused};
use super::memory::{BYTES_PER_PARTICLE, memory_estimate};
use super::spec::{BodySpec, Shape, SpecimenSpec};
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

/// A shape's fields, from `[specimen]` or a `[[bodies]]` entry, named under `prefix` in errors.
struct Outline<'a> {
    prefix: String,
    shape: Shape,
    width_m: Option<f64>,
    height_m: Option<f64>,
    diameter_m: Option<f64>,
    inner_diameter_m: Option<f64>,
    flat_angle_deg: Option<f64>,
    vertices_m: Option<&'a Vec<[f64; 2]>>,
    offset_m: Option<[f64; 2]>,
    velocity_m_s: Option<[f64; 2]>,
}

impl<'a> Outline<'a> {
    fn of_specimen(sp: &'a SpecimenSpec) -> Self {
        Outline {
            prefix: "specimen".into(),
            shape: sp.shape,
            width_m: sp.width_m,
            height_m: sp.height_m,
            diameter_m: sp.diameter_m,
            inner_diameter_m: sp.inner_diameter_m,
            flat_angle_deg: sp.flat_angle_deg,
            vertices_m: sp.vertices_m.as_ref(),
            offset_m: sp.offset_m,
            velocity_m_s: sp.velocity_m_s,
        }
    }

    fn of_body(k: usize, b: &'a BodySpec) -> Self {
        Outline {
            prefix: format!("bodies[{k}]"),
            shape: b.shape,
            width_m: b.width_m,
            height_m: b.height_m,
            diameter_m: b.diameter_m,
            inner_diameter_m: b.inner_diameter_m,
            flat_angle_deg: b.flat_angle_deg,
            vertices_m: b.vertices_m.as_ref(),
            offset_m: b.offset_m,
            velocity_m_s: b.velocity_m_s,
        }
    }

    /// The scene field `name` of this shape.
    fn field(&self, name: &str) -> String {
        format!("{}.{name}", self.prefix)
    }
}

/// The particles of the scene's bodies — `[specimen]` (material 0), then each `[[bodies]]`
/// entry k (material `regions.len() + k + 1`), each filled with the scene's packing and given
/// its initial velocity — and the nominal size: `[specimen]`'s (width, height) or (D, D), or
/// with several bodies the extent of their joint bounding box. Bodies
/// that overlap are refused, and so is a set whose run would need more than 80 % of `memory`
/// bytes.
pub(super) fn shape(scene: &Scene, dx: f64, memory: f64) -> Check<(Specimen, Vector)> {
    let packing = packing(scene)?;
    let outlines = std::iter::once(Outline::of_specimen(&scene.specimen)).chain(
        scene
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| Outline::of_body(k, b)),
    );
    let first_body_material = scene.regions.len() + 1;
    if first_body_material + scene.bodies.len() > u16::MAX as usize {
        return bad(
            "bodies",
            format!(
                "at most {} regions and bodies together",
                u16::MAX as usize - 1
            ),
        );
    }
    let mut bodies: Vec<(String, Specimen, Region)> = Vec::new();
    let mut points = 0.0;
    let mut size = Vector::ZERO;
    for (k, o) in outlines.enumerate() {
        let (s, nominal, region) = square_shape(&o, dx, memory, points)?;
        points += region.points;
        let mut s = if packing == Packing::Square {
            s
        } else {
            let (lo, hi) = region.bounds;
            Specimen::filled(lo, hi, dx, packing, |p| (region.inside)(p))
                .map_err(|e| (o.prefix.clone(), e.to_string()))?
        };
        if let Some(v) = o.velocity_m_s {
            let v = point(&o.field("velocity_m_s"), v)?;
            s = s.with_velocity(|_| v);
        }
        if k == 0 {
            size = nominal;
        } else {
            s = s.with_material((first_body_material + k - 1) as u16);
        }
        for (name, other, other_region) in &bodies {
            let overlap = s.positions().iter().any(|&p| (other_region.inside)(p))
                || other.positions().iter().any(|&p| (region.inside)(p));
            if overlap {
                return bad(
                    o.prefix,
                    format!("overlaps {name}: bodies must not overlap"),
                );
            }
        }
        bodies.push((o.prefix, s, region));
    }
    if bodies.len() > 1 {
        // Several bodies: the nominal size is their joint bounding box's.
        let (lo, hi) = bodies.iter().fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), (_, _, r)| (lo.min(r.bounds.0), hi.max(r.bounds.1)),
        );
        size = hi - lo;
    }
    let mut all = bodies.into_iter().map(|(_, s, _)| s);
    let first = all.next().expect("[specimen] is a body");
    let merged = all
        .try_fold(first, Specimen::merge)
        .map_err(|e| ("bodies".to_string(), e.to_string()))?;
    Ok((merged, size))
}

/// A shape's region: its bounding box, membership test and lattice-point estimate.
struct Region {
    bounds: (Vector, Vector),
    inside: Box<dyn Fn(Vector) -> bool>,
    points: f64,
}

/// The square-lattice body of a shape, its nominal size and its region; refused before it is
/// allocated if its lattice points and the `before` of the bodies already filled would not fit
/// in `memory`.
fn square_shape(
    o: &Outline,
    dx: f64,
    memory: f64,
    before: f64,
) -> Check<(Specimen, Vector, Region)> {
    let lib = |field: &str, e: crate::Error| (field.to_string(), e.to_string());
    let f = |name: &str| o.field(name);
    let offset = match o.offset_m {
        Some(p) => point(&f("offset_m"), p)?,
        None => Vector::ZERO,
    };
    if o.shape != Shape::Disc {
        unused(
            &f("inner_diameter_m"),
            &o.inner_diameter_m,
            "without shape = \"disc\"",
        )?;
    }
    match o.shape {
        Shape::Rectangle => {
            let why = "for shape = \"rectangle\"";
            let w = positive(&f("width_m"), required(&f("width_m"), o.width_m, why)?)?;
            let h = positive(&f("height_m"), required(&f("height_m"), o.height_m, why)?)?;
            unused(&f("diameter_m"), &o.diameter_m, why)?;
            unused(&f("flat_angle_deg"), &o.flat_angle_deg, why)?;
            unused(&f("vertices_m"), &o.vertices_m, why)?;
            let points = small_enough(before, Specimen::lattice_points(w, h, dx), memory)?;
            let s = Specimen::rectangle(offset, Vector::new(w, h), dx)
                .map_err(|e| lib(&o.prefix, e))?;
            let hi = offset + Vector::new(w, h);
            let region = Region {
                bounds: (offset, hi),
                inside: Box::new(move |p| {
                    p.x > offset.x && p.x < hi.x && p.y > offset.y && p.y < hi.y
                }),
                points,
            };
            Ok((s, Vector::new(w, h), region))
        }
        Shape::Disc => {
            let why = "for shape = \"disc\"";
            let d = positive(
                &f("diameter_m"),
                required(&f("diameter_m"), o.diameter_m, why)?,
            )?;
            unused(&f("width_m"), &o.width_m, why)?;
            unused(&f("height_m"), &o.height_m, why)?;
            unused(&f("vertices_m"), &o.vertices_m, why)?;
            let points = small_enough(before, Specimen::lattice_points(d, d, dx), memory)?;
            let r = 0.5 * d;
            let r_in = match o.inner_diameter_m {
                None => 0.0,
                Some(di) => {
                    let di = positive(&f("inner_diameter_m"), di)?;
                    if di >= d {
                        return bad(
                            f("inner_diameter_m"),
                            format!("must be below diameter_m = {d}, got {di}"),
                        );
                    }
                    0.5 * di
                }
            };
            let mut s = if r_in > 0.0 {
                Specimen::ring(offset, r_in, r, dx)
            } else {
                Specimen::disc(offset, r, dx)
            }
            .map_err(|e| lib(&o.prefix, e))?;
            let mut flat = f64::INFINITY;
            if let Some(a) = o.flat_angle_deg {
                let a = non_negative(&f("flat_angle_deg"), a)?;
                if a >= 180.0 {
                    return bad(
                        f("flat_angle_deg"),
                        format!("must lie in [0, 180), got {a}"),
                    );
                }
                if a > 0.0 {
                    flat = r * (0.5 * a.to_radians()).cos();
                    s.retain(|x| (x.y - offset.y).abs() < flat);
                }
            }
            if s.is_empty() {
                return bad(
                    f(if r_in > 0.0 {
                        "inner_diameter_m"
                    } else {
                        "diameter_m"
                    }),
                    "the disc holds no lattice point (smaller or thinner than dx_m)",
                );
            }
            let region = Region {
                bounds: (offset - Vector::splat(r), offset + Vector::splat(r)),
                inside: Box::new(move |p| {
                    let q = p - offset;
                    q.length() < r && q.length() > r_in && q.y.abs() < flat
                }),
                points,
            };
            Ok((s, Vector::new(d, d), region))
        }
        Shape::Polygon => {
            let why = "for shape = \"polygon\"";
            let v = o
                .vertices_m
                .map_or_else(|| bad(f("vertices_m"), format!("is required {why}")), Ok)?;
            unused(&f("width_m"), &o.width_m, why)?;
            unused(&f("height_m"), &o.height_m, why)?;
            unused(&f("diameter_m"), &o.diameter_m, why)?;
            unused(&f("flat_angle_deg"), &o.flat_angle_deg, why)?;
            if v.len() < 3 {
                return bad(
                    f("vertices_m"),
                    format!("needs at least 3 vertices, got {}", v.len()),
                );
            }
            let pts = v
                .iter()
                .map(|&p| point(&f("vertices_m"), p).map(|p| p + offset))
                .collect::<Check<Vec<_>>>()?;
            let (lo, hi) = pts.iter().fold(
                (
                    Vector::splat(f64::INFINITY),
                    Vector::splat(f64::NEG_INFINITY),
                ),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            let points = small_enough(
                before,
                Specimen::lattice_points(hi.x - lo.x, hi.y - lo.y, dx),
                memory,
            )?;
            let s = Specimen::polygon(&pts, dx).map_err(|e| lib(&f("vertices_m"), e))?;
            if s.is_empty() {
                return bad(
                    f("vertices_m"),
                    "the polygon holds no lattice point (zero area or smaller than dx_m)",
                );
            }
            let region = Region {
                bounds: (lo, hi),
                inside: Box::new(move |p| crate::specimen::point_in_polygon(p, &pts)),
                points,
            };
            Ok((s, hi - lo, region))
        }
    }
}

/// Refuse, before allocating them, `n` lattice points that with the `before` already there
/// would need more than 80 % of `have` bytes for the run, with the estimate; `n` back. The count is the lattice fill's own
/// ([`Specimen::lattice_points`]), so a huge extent in one direction and a tiny one in the
/// other cannot slip through.
fn small_enough(before: f64, n: f64, have: f64) -> Check<f64> {
    let need = memory_estimate(before + n);
    if need.is_nan() || need > 0.8 * have {
        return bad(
            "specimen.dx_m",
            format!(
                "would give ≈ {:.2e} particles and need ≈ {:.2} GB ({} B per particle), more than 80 % of the {:.2} GB available; use a larger spacing",
                before + n,
                need / 1e9,
                BYTES_PER_PARTICLE,
                have / 1e9
            ),
        );
    }
    Ok(n)
}
