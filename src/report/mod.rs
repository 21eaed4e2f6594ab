//! A run's report for people: pictures (PNG, GIF) and tables (CSV, JSON), every file written
//! atomically ([`crate::files::write_atomic`]). Behind the `report` feature (png, gif, font8x8
//! and serde_json), which the `iksph` command and scene runs need and an embedding program may
//! leave out (`default-features = false`).
//!
//! | file | what | function |
//! |---|---|---|
//! | `history.csv` | every sample: step, time, Δt, curve x and y, lateral strain, failed counts by mode, energies | [`write_history`] |
//! | `curve.png`, `failed.png` | the curve with its thresholds σci, σcd and the peak; failed counts by mode | [`write_curves`] |
//! | `crack_<k>_<stage>.png` | failure map at each snapshot, cracks numbered, flaw tips marked | [`write_crack_maps`] |
//! | `sigma_max.png` | maximum principal stress at the peak, with a colour bar (like the paper's Fig. 11b) | [`write_stress_map`] |
//! | `failure.gif` | the failure map over the run | [`write_animation`] |
//! | `cracks.csv` | one row per crack per stage ([`crate::cracks`]) | [`write_cracks`] |
//! | `crack_growth.csv` | each crack's length whenever it grew | [`write_crack_growth`] |
//! | `summary.json` | peak, first failure, counts, E_kin/E_strain, run time, `cracks`, `tips`, `coalescence`, `thresholds`, and extra fields | [`write_summary`] |
//!
//! **Why the hand-written canvas** and not a plotting crate: the pictures must be byte-identical
//! between a run and its resumed twin on any machine, and text must not depend on the fonts a
//! machine has; the canvas draws with an embedded 8 × 8 font, costs no system library and almost
//! no compile time. A plotting crate (plotters) renders text through system or bundled TrueType
//! fonts and adds a dependency tree several times this library's.

mod animation;
mod canvas;
mod map;
mod plot;

pub use animation::write_animation;
pub use canvas::{Canvas, Rgb};
pub use map::{
    ColourBar, Decorations, MapView, diverging, material_colour, mode_colour, particle_map,
};
pub use plot::{Axis, Series, plot};

use crate::cracks::{CrackReport, FailureMap};
use crate::failure::FailureMode;
use crate::files::{write_atomic, write_csv};
use crate::loading::{CurveLabels, Record, Snapshot, failure_counts};
use crate::math::Vector;
use std::path::{Path, PathBuf};

/// Extra fields for `summary.json`.
pub type Extra = serde_json::Map<String, serde_json::Value>;

/// Everything a report is made of.
#[derive(Clone, Copy)]
pub struct Report<'a> {
    /// Title of the pictures (the specimen or scene name).
    pub title: &'a str,
    /// The loading run's record.
    pub record: &'a Record,
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Axis labels of the curve.
    pub labels: CurveLabels,
    /// The crack analytics of the run ([`crate::cracks::analyse`]), if any.
    pub cracks: Option<&'a CrackReport>,
    /// The failure map at the end of the run (for the animation), if any.
    pub map: Option<FailureMap<'a>>,
}

/// Write a run's pictures and tables into `dir` (created): everything in the module table
/// (the crack files and the animation only with cracks and a map). Returns the paths written.
pub fn write_report(
    dir: &Path,
    report: &Report<'_>,
    extra: Extra,
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let rec = report.record;
    let mut written = vec![write_history(dir, rec)?];
    written.extend(write_curves(dir, report)?);
    let view = snapshot_view(&rec.snapshots, report.dx);
    written.extend(write_crack_maps(dir, report, &view)?);
    written.extend(write_stress_map(dir, report.title, rec, &view)?);
    if let Some(map) = report.map {
        written.push(write_animation(dir, report.title, &map, rec, &view)?);
    }
    if let Some(c) = report.cracks {
        written.push(write_cracks(dir, c)?);
        written.push(write_crack_growth(dir, c)?);
    }
    written.push(write_summary(dir, report, extra)?);
    Ok(written)
}

/// `history.csv`: one row per sample.
pub fn write_history(dir: &Path, rec: &Record) -> std::io::Result<PathBuf> {
    let rows: Vec<Vec<f64>> = rec
        .samples
        .iter()
        .map(|s| {
            vec![
                s.step as f64,
                s.time,
                s.dt,
                s.strain,
                s.stress,
                s.lateral_strain,
                s.tensile as f64,
                s.shear as f64,
                s.kinetic_energy,
                s.strain_energy,
                s.fracture_energy,
            ]
        })
        .collect();
    let p = dir.join("history.csv");
    write_csv(
        &p,
        &[
            "step",
            "time_s",
            "dt_s",
            "strain",
            "stress",
            "lateral_strain",
            "tensile",
            "shear",
            "kinetic_energy_j_per_m",
            "strain_energy_j_per_m",
            "fracture_energy_j_per_m",
        ],
        &rows,
    )?;
    Ok(p)
}

/// `curve.png` (the curve, with horizontal marks at σci, σcd and the peak when the crack
/// analytics found them) and `failed.png` (failed counts by mode).
pub fn write_curves(dir: &Path, report: &Report<'_>) -> std::io::Result<Vec<PathBuf>> {
    let (rec, labels, title) = (report.record, report.labels, report.title);
    let series = |label: &str, colour: Rgb, y: &dyn Fn(&crate::loading::Sample) -> f64| Series {
        label: label.into(),
        points: rec
            .samples
            .iter()
            .map(|s| (s.strain * labels.x_scale, y(s)))
            .collect(),
        colour,
        markers: false,
    };
    let mut curves = vec![series("IKSPH", [20, 60, 200], &|s| {
        s.stress * labels.y_scale
    })];
    let x_end = rec
        .samples
        .last()
        .map_or(1.0, |s| s.strain * labels.x_scale);
    if let Some(t) = report.cracks.and_then(|c| c.thresholds) {
        for (name, value, colour) in [
            ("sigma_ci", t.sigma_ci_pa, [230, 140, 20]),
            ("sigma_cd", t.sigma_cd_pa, [150, 40, 160]),
            ("peak", Some(t.peak_pa), [30, 140, 60]),
        ] {
            if let Some(v) = value {
                let y = v * labels.y_scale;
                curves.push(Series {
                    label: format!("{name} {y:.3}"),
                    points: vec![(0.0, y), (x_end, y)],
                    colour,
                    markers: false,
                });
            }
        }
    }
    let p = dir.join("curve.png");
    plot(
        &curves,
        title,
        labels.x,
        labels.y,
        (Axis::Linear, Axis::Linear),
        (800, 560),
    )
    .save(&p)?;
    let counts = [
        series("tensile", mode_colour(FailureMode::Tensile), &|s| {
            s.tensile as f64
        }),
        series("shear", mode_colour(FailureMode::Shear), &|s| {
            s.shear as f64
        }),
    ];
    let q = dir.join("failed.png");
    plot(
        &counts,
        &format!("{title}: failed particles"),
        labels.x,
        "failed particles",
        (Axis::Linear, Axis::Linear),
        (800, 560),
    )
    .save(&q)?;
    Ok(vec![p, q])
}

/// One window over all snapshots (their bounds plus Δx).
fn snapshot_view(snapshots: &[Snapshot], dx: f64) -> MapView {
    let (mut lo, mut hi) = (
        Vector::splat(f64::INFINITY),
        Vector::splat(f64::NEG_INFINITY),
    );
    for s in snapshots {
        for &q in &s.positions {
            lo = lo.min(q);
            hi = hi.max(q);
        }
    }
    lo -= Vector::splat(dx);
    hi += Vector::splat(dx);
    let width_px = if hi.x - lo.x > hi.y - lo.y { 820 } else { 420 };
    MapView {
        lo,
        hi,
        width_px,
        dx,
    }
}

/// The legend of a failure map: intact, tensile and shear with their counts.
pub fn mode_legend(modes: &[FailureMode]) -> Vec<(Rgb, String)> {
    let (t, sh) = failure_counts(Some(modes));
    vec![
        (mode_colour(FailureMode::Intact), "intact".to_string()),
        (mode_colour(FailureMode::Tensile), format!("tensile ({t})")),
        (mode_colour(FailureMode::Shear), format!("shear ({sh})")),
    ]
}

/// The decorations of a failure map at a stage: the cracks' numbers at their centroids and the
/// flaw tips.
fn crack_decorations(
    cracks: Option<&CrackReport>,
    label: &str,
    modes: &[FailureMode],
) -> Decorations {
    let mut deco = Decorations {
        legend: mode_legend(modes),
        ..Decorations::default()
    };
    if let Some(c) = cracks {
        deco.marks = c
            .tips
            .iter()
            .map(|t| Vector::from_array(t.position_m))
            .collect();
        if let Some(stage) = c.stages.iter().find(|s| s.label == label) {
            deco.labels = stage
                .cracks
                .iter()
                .filter(|k| !k.blob)
                .map(|k| (Vector::from_array(k.centroid_m), format!("{}", k.id)))
                .collect();
        }
    }
    deco
}

/// `crack_<k>_<stage>.png`: the failure map of each snapshot.
pub fn write_crack_maps(
    dir: &Path,
    report: &Report<'_>,
    view: &MapView,
) -> std::io::Result<Vec<PathBuf>> {
    let (rec, labels) = (report.record, report.labels);
    let mut written = Vec::new();
    for (k, s) in rec.snapshots.iter().enumerate() {
        let name = format!(
            "{}: {} ({} {:.4}, {} {:.4})",
            report.title,
            s.label,
            labels.x,
            s.sample.strain * labels.x_scale,
            labels.y,
            s.sample.stress * labels.y_scale
        );
        let deco = crack_decorations(report.cracks, &s.label, &s.modes);
        let img = particle_map(&s.positions, view, &name, &deco, |i| {
            mode_colour(s.modes[i])
        });
        let p = dir.join(format!(
            "crack_{k}_{}.png",
            s.label.replace([' ', '%'], "_").replace("__", "_")
        ));
        img.save(&p)?;
        written.push(p);
    }
    Ok(written)
}

/// `sigma_max.png`: the maximum principal stress at the peak snapshot (else the last one), on
/// the cool–warm scale with a colour bar in MPa.
pub fn write_stress_map(
    dir: &Path,
    title: &str,
    rec: &Record,
    view: &MapView,
) -> std::io::Result<Option<PathBuf>> {
    let Some(s) = rec
        .snapshots
        .iter()
        .find(|s| s.label == "peak")
        .or(rec.snapshots.last())
    else {
        return Ok(None);
    };
    let scale = s.sigma_max.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let deco = Decorations {
        colour_bar: Some(ColourBar {
            colour: diverging,
            scale: scale / 1e6,
            label: "sigma_max MPa".into(),
        }),
        ..Decorations::default()
    };
    let img = particle_map(
        &s.positions,
        view,
        &format!("{title}: max principal stress at {} (tension +)", s.label),
        &deco,
        |i| diverging(s.sigma_max[i] / scale),
    );
    let p = dir.join("sigma_max.png");
    img.save(&p)?;
    Ok(Some(p))
}

/// `cracks.csv`: one row per crack per stage.
pub fn write_cracks(dir: &Path, cracks: &CrackReport) -> std::io::Result<PathBuf> {
    let mut s = String::from(
        "stage,step,time_s,stress,crack,particles,tensile,shear,length_m,width_dx,orientation_deg,centroid_x_m,centroid_y_m,end1_x_m,end1_y_m,end2_x_m,end2_y_m,blob,appeared_step,appeared_stress,touches,fracture_energy_j_per_m\n",
    );
    for stage in &cracks.stages {
        for c in &stage.cracks {
            let touches: Vec<String> = c.touches.iter().map(|f| f.describe()).collect();
            let (a_step, a_stress) = c.appeared.map_or((String::new(), String::new()), |a| {
                (a.step.to_string(), format!("{:.6e}", a.stress))
            });
            s.push_str(&format!(
                "{},{},{:.6e},{:.6e},{},{},{},{},{:.6e},{:.4},{:.2},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{},{}\n",
                stage.label,
                stage.sample.step,
                stage.sample.time,
                stage.sample.stress,
                c.id,
                c.particles,
                c.tensile,
                c.shear,
                c.length_m,
                c.width_dx,
                c.orientation_deg,
                c.centroid_m[0],
                c.centroid_m[1],
                c.ends_m[0][0],
                c.ends_m[0][1],
                c.ends_m[1][0],
                c.ends_m[1][1],
                c.blob,
                a_step,
                a_stress,
                touches.join(" "),
                c.fracture_energy_j_per_m
                    .map_or(String::new(), |e| format!("{e:.6e}"))
            ));
        }
    }
    let p = dir.join("cracks.csv");
    write_atomic(&p, s.as_bytes())?;
    Ok(p)
}

/// `crack_growth.csv`: each crack's length whenever it gained particles
/// ([`crate::cracks::Growth`]).
pub fn write_crack_growth(dir: &Path, cracks: &CrackReport) -> std::io::Result<PathBuf> {
    let mut s = String::from("crack,step,time_s,stress,particles,length_m\n");
    for g in &cracks.growth {
        s.push_str(&format!(
            "{},{},{:.6e},{:.6e},{},{:.6e}\n",
            g.crack, g.step, g.time, g.load, g.particles, g.length_m
        ));
    }
    let p = dir.join("crack_growth.csv");
    write_atomic(&p, s.as_bytes())?;
    Ok(p)
}

/// Each stage's label, step, load and [`StageEnergy`](crate::cracks::StageEnergy) with its
/// energy per unit crack length \[J/m²\] (stages without a crack band left out).
fn stage_energies(c: &CrackReport) -> Vec<serde_json::Value> {
    c.stages
        .iter()
        .filter_map(|s| {
            let e = s.energy?;
            let mut v = serde_json::to_value(e).ok()?;
            let o = v.as_object_mut()?;
            o.insert("stage".into(), s.label.clone().into());
            o.insert("step".into(), s.sample.step.into());
            o.insert("load".into(), s.sample.stress.into());
            o.insert(
                "per_crack_length_j_per_m2".into(),
                e.per_crack_length().into(),
            );
            Some(v)
        })
        .collect()
}

/// `summary.json`: the record's numbers, the crack analytics and the `extra` fields.
pub fn write_summary(dir: &Path, report: &Report<'_>, extra: Extra) -> std::io::Result<PathBuf> {
    let rec = report.record;
    let peak = rec.peak_sample();
    let mut summary = serde_json::Map::new();
    summary.insert("specimen".into(), report.title.into());
    summary.insert("particles".into(), rec.particles.into());
    summary.insert("peak_stress".into(), peak.stress.into());
    summary.insert("strain_at_peak".into(), peak.strain.into());
    summary.insert("tensile_failures_at_peak".into(), peak.tensile.into());
    summary.insert("shear_failures_at_peak".into(), peak.shear.into());
    let last = rec.samples.last().copied().unwrap_or_default();
    summary.insert("tensile_failures_at_end".into(), last.tensile.into());
    summary.insert(
        "fracture_energy_at_peak_j_per_m".into(),
        peak.fracture_energy.into(),
    );
    summary.insert(
        "fracture_energy_at_end_j_per_m".into(),
        last.fracture_energy.into(),
    );
    summary.insert("shear_failures_at_end".into(), last.shear.into());
    summary.insert(
        "max_kinetic_to_strain_energy_to_peak".into(),
        rec.max_kinetic_ratio_to_peak().into(),
    );
    summary.insert(
        "first_failure".into(),
        serde_json::to_value(rec.first_failure).unwrap_or_default(),
    );
    if let Some(c) = report.cracks {
        for (key, value) in [
            ("cracks", serde_json::to_value(&c.cracks)),
            ("tips", serde_json::to_value(&c.tips)),
            ("coalescence", serde_json::to_value(&c.coalescence)),
            (
                "first_at_flaw_length",
                serde_json::to_value(c.first_at_flaw_length),
            ),
            ("thresholds", serde_json::to_value(c.thresholds)),
            ("stage_energies", serde_json::to_value(stage_energies(c))),
        ] {
            summary.insert(key.into(), value.unwrap_or_default());
        }
    }
    summary.insert("steps".into(), rec.steps.into());
    summary.insert("wall_seconds".into(), rec.wall_seconds.into());
    summary.insert(
        "particle_steps_per_second".into(),
        (rec.steps as f64 * rec.particles as f64 / rec.wall_seconds.max(1e-9)).into(),
    );
    summary.extend(extra);
    let p = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(summary))
        .map_err(std::io::Error::other)?;
    write_atomic(&p, text.as_bytes())?;
    Ok(p)
}
