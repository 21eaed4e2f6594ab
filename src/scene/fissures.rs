//! Fissures: explicit `[[fissures]]`, generated `[[fissure_sets]]`, and their PDSM seeding.

use super::Scene;
use super::checks::{Check, bad, finite, point, positive, required, unused};
use super::spec::{FissureSetSpec, FissureSpec, PdsmActionKind};
use crate::cracks::CrackOptions;
use crate::fissure::{Fissure, Pdsm, PdsmAction};
use crate::math::Vector;
use crate::specimen::Specimen;

/// What PDSM seeded: the fissures, the particles it marked, and the crack analytics' settings
/// for the flaws it left ([`CrackOptions::for_pdsm`]).
pub(super) struct Seeded {
    pub fissures: Vec<Fissure>,
    pub marked: usize,
    pub crack_options: CrackOptions,
}

/// PDSM's search radius r_d \[m\]: `[pdsm] radius_m`, or `radius_over_h · h` (default h).
fn search_radius(p: &super::spec::PdsmSpec, h: f64) -> Check<f64> {
    match (p.radius_m, p.radius_over_h) {
        (Some(_), Some(_)) => bad(
            "pdsm.radius_m",
            "give either radius_m (fixed in metres) or radius_over_h (scaling with h), not both",
        ),
        (Some(r), None) => positive("pdsm.radius_m", r),
        (None, Some(k)) => Ok(positive("pdsm.radius_over_h", k)? * h),
        (None, None) => Ok(h),
    }
}

/// Every fissure of the scene (explicit, then generated), seeded into `specimen` by PDSM with
/// radius r_d ([`search_radius`]).
///
/// A flaw tip's zone for the crack analytics reaches h past the flaw's surface
/// ([`CrackOptions::for_pdsm`]): radius r_d + h when PDSM deletes or flags the flaw's particles
/// (the surface lies r_d from the segment), 2h when it cuts bonds (no aperture); with the
/// default r_d = h both are 2h.
pub(super) fn seed(scene: &Scene, specimen: &mut Specimen, failure: bool, h: f64) -> Check<Seeded> {
    let dx = specimen.dx();
    let mut fissures = Vec::new();
    for (k, fs) in scene.fissures.iter().enumerate() {
        fissures.push(fissure(&format!("fissures[{k}]"), fs)?);
    }
    let (lo, hi) = specimen.bounds();
    for (k, set) in scene.fissure_sets.iter().enumerate() {
        fissures.extend(fissure_set(&format!("fissure_sets[{k}]"), set, lo, hi, dx)?);
    }
    let p = &scene.pdsm;
    let r = search_radius(p, h)?;
    if !failure && p.action != PdsmActionKind::Delete && !fissures.is_empty() {
        return bad(
            "pdsm.action",
            "flag and cut need a failure criterion (failure.criterion = \"mohr_coulomb\"); without one they would have no effect",
        );
    }
    let action = match p.action {
        PdsmActionKind::Delete => PdsmAction::Delete,
        PdsmActionKind::Flag => PdsmAction::Flag,
        PdsmActionKind::Cut => PdsmAction::Cut,
    };
    let pdsm = Pdsm::new(r).with_action(action);
    let crack_options = CrackOptions::for_pdsm(&pdsm, h);
    if fissures.is_empty() {
        return Ok(Seeded {
            fissures,
            marked: 0,
            crack_options,
        });
    }
    let report = specimen
        .seed_fissures(&fissures, &pdsm)
        .map_err(|e| match e {
            crate::Error::FissureOutsideSpecimen { fissure } => {
                let field = fissure_field(scene, fissure);
                let f = fissures[fissure];
                (
                    field,
                    format!(
                        "the fissure from ({:.4}, {:.4}) to ({:.4}, {:.4}) m lies outside the specimen (no particle within r_d = {r:.3e} m; the specimen spans ({:.4}, {:.4})–({:.4}, {:.4}) m)",
                        f.a.x, f.a.y, f.b.x, f.b.y, lo.x, lo.y, hi.x, hi.y
                    ),
                )
            }
            e => ("fissures".to_string(), e.to_string()),
        })?;
    Ok(Seeded {
        fissures,
        marked: report.marked,
        crack_options,
    })
}

fn fissure(field: &str, f: &FissureSpec) -> Check<Fissure> {
    let lib = |e: crate::Error| (field.to_string(), e.to_string());
    match (f.centre_m, f.from_m) {
        (Some(c), None) => {
            unused(&format!("{field}.to_m"), &f.to_m, "with centre_m")?;
            let c = point(&format!("{field}.centre_m"), c)?;
            let l = positive(
                &format!("{field}.length_m"),
                required(&format!("{field}.length_m"), f.length_m, "with centre_m")?,
            )?;
            let a = finite(
                &format!("{field}.angle_deg"),
                required(&format!("{field}.angle_deg"), f.angle_deg, "with centre_m")?,
            )?;
            Fissure::centred(c, l, a.to_radians()).map_err(lib)
        }
        (None, Some(a)) => {
            for (name, v) in [("length_m", f.length_m), ("angle_deg", f.angle_deg)] {
                unused(&format!("{field}.{name}"), &v, "with from_m/to_m")?;
            }
            let a = point(&format!("{field}.from_m"), a)?;
            let b = point(
                &format!("{field}.to_m"),
                required(&format!("{field}.to_m"), f.to_m, "with from_m")?,
            )?;
            Fissure::new(a, b).map_err(|e| (format!("{field}.to_m"), e.to_string()))
        }
        (Some(_), Some(_)) => bad(
            format!("{field}.from_m"),
            "give either centre_m + length_m + angle_deg or from_m + to_m, not both",
        ),
        (None, None) => bad(
            field,
            "needs centre_m + length_m + angle_deg, or from_m + to_m",
        ),
    }
}

use crate::math::SplitMix;

fn fissure_set(
    field: &str,
    s: &FissureSetSpec,
    lo: Vector,
    hi: Vector,
    dx: f64,
) -> Check<Vec<Fissure>> {
    let angle = finite(&format!("{field}.angle_deg"), s.angle_deg)?.to_radians();
    let len = positive(&format!("{field}.trace_length_m"), s.trace_length_m)?;
    let spacing = positive(&format!("{field}.spacing_m"), s.spacing_m)?;
    let p = positive(&format!("{field}.persistence"), s.persistence)?;
    if p > 1.0 {
        return bad(
            format!("{field}.persistence"),
            format!("must lie in (0, 1], got {p}"),
        );
    }
    let rmin = match s.region_min_m {
        Some(v) => point(&format!("{field}.region_min_m"), v)?,
        None => lo + Vector::splat(dx),
    };
    let rmax = match s.region_max_m {
        Some(v) => point(&format!("{field}.region_max_m"), v)?,
        None => hi - Vector::splat(dx),
    };
    if rmax.x <= rmin.x || rmax.y <= rmin.y {
        return bad(
            format!("{field}.region_max_m"),
            "the region is empty (region_max_m must exceed region_min_m in x and y)",
        );
    }
    let t = Vector::from_angle(angle);
    let n = t.perp();
    let period = len / p;
    // Lines through the region's centre ± k·spacing along n, spanning its diagonal.
    let centre = 0.5 * (rmin + rmax);
    let reach = 0.5 * (rmax - rmin).length();
    let lines = (reach / spacing).ceil() as i64;
    if (2 * lines + 1) as f64 * (2.0 * reach / period + 1.0) > 1e6 {
        return bad(
            format!("{field}.spacing_m"),
            "would generate more than a million fissures; use a larger spacing or trace length",
        );
    }
    let mut rng = SplitMix(s.seed);
    let inside = |q: Vector| q.x >= rmin.x && q.y >= rmin.y && q.x <= rmax.x && q.y <= rmax.y;
    let mut out = Vec::new();
    for k in -lines..=lines {
        let base = centre + n * (k as f64 * spacing);
        let mut along = -reach - rng.next_f64() * period;
        while along < reach {
            let a = base + t * along;
            let b = a + t * len;
            if inside(a) && inside(b) {
                out.push(Fissure { a, b });
            }
            along += period;
        }
    }
    Ok(out)
}

/// Dotted field of PDSM fissure `k` (explicit ones first, then the generated sets).
fn fissure_field(scene: &Scene, k: usize) -> String {
    if k < scene.fissures.len() {
        format!("fissures[{k}]")
    } else {
        "fissure_sets".to_string()
    }
}
