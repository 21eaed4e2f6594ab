//! From a parsed [`Scene`] to the parts of a simulation: every value checked with the field it
//! came from, the specimen built (and PDSM applied) once.

use super::{
    CriterionKind, EosKind, FissureSetSpec, FissureSpec, PdsmActionKind, Plan, Scene, Shape, Side,
};
use crate::boundary::{Slip, Wall};
use crate::effects::Gravity;
use crate::eos::{EosPoint, EquationOfState, Linear, MieGruneisen};
use crate::failure::MohrCoulomb;
use crate::fissure::{Fissure, Pdsm, PdsmAction};
use crate::material::Elastic;
use crate::math::Vector;
use crate::setup::Specimen;
use crate::simulation::{MAX_COURANT, TimeStep};
use crate::specimens::{Brazilian, Compression, Slope};
use serde::{Deserialize, Serialize};

/// `Err((field, message))`.
pub(super) type Check<T> = std::result::Result<T, (String, String)>;

fn bad<T>(field: impl Into<String>, message: impl Into<String>) -> Check<T> {
    Err((field.into(), message.into()))
}

fn positive(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bad(
            field,
            format!("must be a positive finite number, got {}", fmt(v)),
        )
    }
}

fn non_negative(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        bad(
            field,
            format!("must be zero or positive and finite, got {}", fmt(v)),
        )
    }
}

fn finite(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bad(field, format!("must be finite, got {}", fmt(v)))
    }
}

fn point(field: &str, p: [f64; 2]) -> Check<Vector> {
    finite(field, p[0])?;
    finite(field, p[1])?;
    Ok(Vector::new(p[0], p[1]))
}

fn required<T: Copy>(field: &str, v: Option<T>, why: &str) -> Check<T> {
    v.map_or_else(|| bad(field, format!("is required {why}")), Ok)
}

fn unused<T>(field: &str, v: &Option<T>, why: &str) -> Check<()> {
    if v.is_some() {
        bad(field, format!("is not used {why}; remove it"))
    } else {
        Ok(())
    }
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else {
        v.to_string()
    }
}

/// The equation of state a scene chooses, evaluated by a `match` per particle (an EOS is a
/// per-particle call, so a runtime choice costs one predictable branch; PHYSICS.md A.9).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SceneEos {
    /// Mie–Grüneisen.
    MieGruneisen(MieGruneisen),
    /// Linear.
    Linear(Linear),
}

impl EquationOfState for SceneEos {
    #[inline]
    fn evaluate(&self, rho: f64, e: f64) -> EosPoint {
        match self {
            SceneEos::MieGruneisen(m) => m.evaluate(rho, e),
            SceneEos::Linear(l) => l.evaluate(rho, e),
        }
    }
    fn reference_density(&self) -> f64 {
        match self {
            SceneEos::MieGruneisen(m) => m.reference_density(),
            SceneEos::Linear(l) => l.reference_density(),
        }
    }
}

/// What a run's curve measures: x ("strain") against y ("stress").
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Curve {
    /// Platen closure / height against mean platen reaction / width \[Pa\] (compression-positive).
    AxialStress,
    /// Platen closure / diameter against platen load per thickness \[N/m\] (Brazilian).
    LoadPerThickness,
    /// Overload factor F_o = λ t against the largest particle displacement \[m\] (slopes).
    OverloadDisplacement,
    /// Time \[s\] against the largest particle displacement \[m\].
    TimeDisplacement,
}

impl Curve {
    /// Axis names and plot scales: (x label, y label, x scale, y scale).
    pub fn labels(self) -> (&'static str, &'static str, f64, f64) {
        match self {
            Curve::AxialStress => ("axial strain %", "axial stress MPa", 100.0, 1e-6),
            Curve::LoadPerThickness => ("closure/D %", "load kN/m", 100.0, 1e-3),
            Curve::OverloadDisplacement => ("overload factor", "max displacement m", 1.0, 1.0),
            Curve::TimeDisplacement => ("time s", "max displacement m", 1.0, 1.0),
        }
    }
    /// One line for `iksph check`.
    pub fn describe(self) -> &'static str {
        match self {
            Curve::AxialStress => "axial stress against axial strain (platens)",
            Curve::LoadPerThickness => "load per thickness against closure/D (platens on a disc)",
            Curve::OverloadDisplacement => "largest displacement against overload factor λt",
            Curve::TimeDisplacement => "largest displacement against time",
        }
    }
}

/// Everything a run needs, checked and built from a scene.
#[derive(Clone, Debug)]
pub struct Built {
    /// The particles after PDSM, in Morton order.
    pub specimen: Specimen,
    /// Particles PDSM removed or flagged.
    pub pdsm_marked: usize,
    /// Every fissure (explicit, then generated).
    pub fissures: Vec<Fissure>,
    /// Elastic constants.
    pub rock: Elastic,
    /// Equation of state.
    pub eos: SceneEos,
    /// Strength, when failure is on.
    pub strength: Option<MohrCoulomb>,
    /// Platens first (bottom, top), then rollers.
    pub walls: Vec<Wall>,
    /// Gravity, if any.
    pub gravity: Option<Gravity>,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// The time-step rule.
    pub time_step: TimeStep,
    /// What the curve measures.
    pub curve: Curve,
    /// Width and height (rectangle; for the axial stress) or diameter (disc) \[m\].
    pub size: Vector,
    /// The run's stop options.
    pub options: crate::specimens::RunOptions,
}

impl Built {
    /// The plan shown by `iksph check` for `threads` threads.
    pub fn plan(&self, scene: &Scene, threads: usize) -> Plan {
        let n = self.specimen.len();
        let h = self.h_over_dx * self.specimen.dx();
        let c = self.rock.p_wave_speed();
        let stable = h / c;
        let dt = match self.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Courant(k) => k * stable,
        };
        let o = &self.options;
        let mut bounds: Vec<(f64, &'static str)> =
            vec![(o.max_steps as f64, "the step limit time.max_steps")];
        if o.max_time.is_finite() {
            bounds.push((o.max_time / dt, "time.end_time_s"));
        }
        if o.max_strain.is_finite() {
            // Time at which the curve's x reaches max_strain. The platens close at the scene's
            // speed together, each wall travelling half the closure, through its velocity ramp.
            let platen = self.walls.first().filter(|_| scene.platens.is_some());
            let time = match (self.curve, platen, &self.gravity) {
                (Curve::AxialStress, Some(w), _) => {
                    w.time_to_travel(0.5 * o.max_strain * self.size.y)
                }
                (Curve::LoadPerThickness, Some(w), _) => {
                    w.time_to_travel(0.5 * o.max_strain * self.size.x)
                }
                (Curve::OverloadDisplacement, _, Some(_)) => scene
                    .gravity
                    .as_ref()
                    .and_then(|g| g.overload_rate_per_s)
                    .map_or(f64::INFINITY, |rate| o.max_strain / rate),
                (Curve::TimeDisplacement, _, _) => o.max_strain,
                _ => f64::INFINITY,
            };
            if time.is_finite() {
                bounds.push((time / dt, "stop.max_strain at the loading rate"));
            }
        }
        let (steps, from) = bounds
            .into_iter()
            .fold((f64::INFINITY, ""), |a, b| if b.0 < a.0 { b } else { a });
        let steps = steps.ceil() as u64;
        let mut effects = Vec::new();
        let e = &scene.effects;
        for (on, name) in [
            (e.viscosity.is_some(), "artificial viscosity"),
            (e.artificial_stress.is_some(), "artificial stress"),
            (e.crack_contact.is_some(), "crack contact"),
            (e.xsph.is_some(), "XSPH"),
            (e.gradient_correction, "kernel gradient correction"),
            (self.gravity.is_some(), "gravity"),
            (self.strength.is_some(), "Mohr–Coulomb failure"),
        ] {
            if on {
                effects.push(name);
            }
        }
        Plan {
            particles: n,
            pdsm_marked: self.pdsm_marked,
            fissures: self.fissures.len(),
            smoothing_length_m: h,
            p_wave_speed_m_s: c,
            stable_time_step_s: MAX_COURANT * stable,
            time_step_s: dt,
            estimated_steps: steps,
            steps_from: from,
            estimated_memory_bytes: memory_estimate(n as f64) as u64,
            estimated_seconds: steps as f64 * n as f64
                / (PARTICLE_STEPS_PER_THREAD * threads.max(1) as f64),
            threads,
            curve: self.curve,
            effects,
            checkpoints: checkpoint_schedule(&scene.output, n),
        }
    }
}

/// Checkpoint bytes per particle: 105 for the state (measured, benches/checkpoint.rs) and up
/// to four snapshots of 25.
const CHECKPOINT_BYTES_PER_PARTICLE: f64 = 205.0;

/// What `iksph check` says of the checkpoints.
fn checkpoint_schedule(out: &super::OutputSpec, particles: usize) -> String {
    let by_steps = (out.checkpoint_every_steps > 0)
        .then(|| format!("every {} steps", out.checkpoint_every_steps));
    let by_time = (out.checkpoint_every_minutes > 0.0)
        .then(|| format!("every {} min of wall time", out.checkpoint_every_minutes));
    match (by_steps, by_time) {
        (None, None) => "none".into(),
        (a, b) => format!(
            "{} (≤ {:.1} MB each; resume with iksph run --resume DIR)",
            [a, b]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(" or "),
            particles as f64 * CHECKPOINT_BYTES_PER_PARTICLE / 1e6
        ),
    }
}

/// Memory estimate per particle (measured 1.0–1.1 KB peak RSS, docs/performance.md).
pub(super) const BYTES_PER_PARTICLE: u64 = 1200;
/// Estimated peak memory \[bytes\] of a run of `n` particles: [`BYTES_PER_PARTICLE`] each and
/// 20 MB for the process.
fn memory_estimate(n: f64) -> f64 {
    n * BYTES_PER_PARTICLE as f64 + 20e6
}
/// Throughput per thread for the estimate (3.0 × 10⁶ particle-steps/s on 2 threads measured).
const PARTICLE_STEPS_PER_THREAD: f64 = 1.5e6;

/// Check every field and build the specimen, walls and settings, refusing a lattice whose run
/// would need more than 80 % of `memory` bytes.
pub(super) fn build(scene: &Scene, memory: f64) -> Check<Built> {
    if scene.name.trim().is_empty()
        || scene
            .name
            .chars()
            .any(|c| !(c.is_alphanumeric() || "_-.".contains(c)))
    {
        return bad(
            "name",
            format!(
                "must be a non-empty file-name-safe word (letters, digits, _ - .), got {:?}",
                scene.name
            ),
        );
    }
    let sp = &scene.specimen;
    let dx = positive("specimen.dx_m", sp.dx_m)?;
    let h_over_dx = positive("specimen.h_over_dx", sp.h_over_dx)?;
    if !(1.0..=2.0).contains(&h_over_dx) {
        return bad(
            "specimen.h_over_dx",
            format!("must lie in [1, 2], got {h_over_dx}"),
        );
    }
    // Material.
    let m = &scene.material;
    let rho = positive("material.density_kg_m3", m.density_kg_m3)?;
    let e = positive("material.youngs_modulus_pa", m.youngs_modulus_pa)?;
    let nu = finite("material.poisson_ratio", m.poisson_ratio)?;
    if !(nu > -1.0 && nu < 0.5) {
        return bad(
            "material.poisson_ratio",
            format!(
                "must lie in the open interval (-1, 0.5), got {nu} (0.5 is incompressible: infinite bulk modulus)"
            ),
        );
    }
    let rock = Elastic::new(rho, e, nu).map_err(|e| ("material".to_string(), e.to_string()))?;
    let eos = match m.eos {
        EosKind::MieGruneisen => {
            let g = non_negative("material.gruneisen_gamma", m.gruneisen_gamma)?;
            let s = non_negative("material.hugoniot_slope", m.hugoniot_slope)?;
            SceneEos::MieGruneisen(
                MieGruneisen::from_elastic(&rock, g, s)
                    .map_err(|e| ("material".to_string(), e.to_string()))?,
            )
        }
        EosKind::Linear => SceneEos::Linear(Linear::from_elastic(&rock)),
    };
    // Failure.
    let f = &scene.failure;
    let strength = match f.criterion {
        CriterionKind::None => {
            for (field, v) in [
                ("failure.cohesion_pa", f.cohesion_pa),
                ("failure.friction_angle_deg", f.friction_angle_deg),
                ("failure.tensile_strength_pa", f.tensile_strength_pa),
            ] {
                unused(
                    field,
                    &v,
                    "without a failure criterion (criterion = \"none\")",
                )?;
            }
            None
        }
        CriterionKind::MohrCoulomb => {
            let why = "for criterion = \"mohr_coulomb\"";
            let c = required("failure.cohesion_pa", f.cohesion_pa, why)?;
            let c = non_negative("failure.cohesion_pa", c)?;
            let phi = required("failure.friction_angle_deg", f.friction_angle_deg, why)?;
            let phi = finite("failure.friction_angle_deg", phi)?;
            if !(0.0..90.0).contains(&phi) {
                return bad(
                    "failure.friction_angle_deg",
                    format!("must lie in [0, 90), got {phi}"),
                );
            }
            let t = required("failure.tensile_strength_pa", f.tensile_strength_pa, why)?;
            let t = positive("failure.tensile_strength_pa", t)?;
            Some(
                MohrCoulomb::new(c, phi.to_radians(), t)
                    .map_err(|e| ("failure".to_string(), e.to_string()))?,
            )
        }
    };
    // Geometry.
    let (mut specimen, size) = shape(scene, dx, memory)?;
    // Fissures and PDSM.
    let mut fissures = Vec::new();
    for (k, fs) in scene.fissures.iter().enumerate() {
        fissures.push(fissure(&format!("fissures[{k}]"), fs)?);
    }
    let (lo, hi) = specimen.bounds();
    for (k, set) in scene.fissure_sets.iter().enumerate() {
        fissures.extend(fissure_set(&format!("fissure_sets[{k}]"), set, lo, hi, dx)?);
    }
    let p = &scene.pdsm;
    let r = positive("pdsm.radius_over_h", p.radius_over_h)? * h_over_dx * dx;
    if strength.is_none() && p.action != PdsmActionKind::Delete && !fissures.is_empty() {
        return bad(
            "pdsm.action",
            "flag and cut need a failure criterion (failure.criterion = \"mohr_coulomb\"); without one they would have no effect",
        );
    }
    let mut pdsm_marked = 0;
    if !fissures.is_empty() {
        let action = match p.action {
            PdsmActionKind::Delete => PdsmAction::Delete,
            PdsmActionKind::Flag => PdsmAction::Flag,
            PdsmActionKind::Cut => PdsmAction::Cut,
        };
        let report = specimen
            .seed_fissures(&fissures, &Pdsm::new(r).with_action(action))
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
        pdsm_marked = report.marked;
    }
    if specimen.is_empty() {
        return bad("specimen", "holds no particles after PDSM");
    }
    specimen.sort_spatially();
    let (lo, hi) = specimen.bounds();
    // Boundaries.
    let mut walls = Vec::new();
    if let Some(pl) = &scene.platens {
        let speed = positive("platens.speed_m_s", pl.speed_m_s)?;
        let ramp = match pl.ramp_s {
            Some(r) => non_negative("platens.ramp_s", r)?,
            None => 5.0 * (hi.y - lo.y) / rock.p_wave_speed(),
        };
        let touch = 0.5 * dx;
        for (field, y, face) in [
            ("platens.bottom_y_m", pl.bottom_y_m, lo.y),
            ("platens.top_y_m", pl.top_y_m, hi.y),
        ] {
            if let Some(y) = y {
                let y = finite(field, y)?;
                if (y - face).abs() > touch {
                    return bad(
                        field,
                        format!(
                            "the platen at y = {y} m does not touch the specimen: its face is at y = {face:.6} m (tolerance Δx/2 = {touch:.3e} m)"
                        ),
                    );
                }
            }
        }
        let [mut b, mut t] = crate::scenarios::compression_platens(&specimen, speed, ramp)
            .map_err(|e| ("platens".to_string(), e.to_string()))?;
        if let Some(y) = pl.bottom_y_m {
            b = Wall::new(Vector::new(lo.x, y), Vector::Y, Slip::Free)
                .moving(Vector::new(0.0, 0.5 * speed))
                .with_ramp(ramp)
                .map_err(|e| ("platens.ramp_s".to_string(), e.to_string()))?;
        }
        if let Some(y) = pl.top_y_m {
            t = Wall::new(Vector::new(hi.x, y), -Vector::Y, Slip::Free)
                .moving(Vector::new(0.0, -0.5 * speed))
                .with_ramp(ramp)
                .map_err(|e| ("platens.ramp_s".to_string(), e.to_string()))?;
        }
        walls.push(b);
        walls.push(t);
    }
    for (k, side) in scene.rollers.iter().enumerate() {
        let field = format!("rollers[{k}]");
        if scene.rollers[..k].contains(side) {
            return bad(field, format!("{side:?} is listed twice"));
        }
        if scene.platens.is_some() && matches!(side, Side::Bottom | Side::Top) {
            return bad(
                field,
                "the bottom and top faces are held by the platens already",
            );
        }
        walls.push(match side {
            Side::Bottom => Wall::new(lo, Vector::Y, Slip::Free),
            Side::Left => Wall::new(lo, Vector::X, Slip::Free),
            Side::Right => Wall::new(hi, -Vector::X, Slip::Free),
            Side::Top => Wall::new(hi, -Vector::Y, Slip::Free),
        });
    }
    // Effects.
    let ef = &scene.effects;
    if let Some(v) = &ef.viscosity {
        non_negative("effects.viscosity.alpha", v.alpha)?;
        non_negative("effects.viscosity.beta", v.beta)?;
    }
    if let Some(a) = &ef.artificial_stress {
        positive("effects.artificial_stress.epsilon", a.epsilon)?;
        if a.exponent < 1 {
            return bad(
                "effects.artificial_stress.exponent",
                format!("must be at least 1, got {}", a.exponent),
            );
        }
    }
    if let Some(x) = &ef.xsph {
        let eps = positive("effects.xsph.epsilon", x.epsilon)?;
        if eps > 1.0 {
            return bad(
                "effects.xsph.epsilon",
                format!("must lie in (0, 1], got {eps}"),
            );
        }
    }
    if let Some(c) = &ef.crack_contact {
        positive("effects.crack_contact.stiffness", c.stiffness)?;
        if strength.is_none() {
            return bad(
                "effects.crack_contact",
                "needs a failure criterion (failure.criterion = \"mohr_coulomb\"): without failed particles it never acts",
            );
        }
    }
    let gravity = match &scene.gravity {
        None => None,
        Some(g) => {
            let v = point("gravity.g_m_s2", g.g_m_s2)?;
            Some(
                match g.overload_rate_per_s {
                    Some(rate) => {
                        Gravity::ramped(v, positive("gravity.overload_rate_per_s", rate)?)
                    }
                    None => Gravity::new(v),
                }
                .map_err(|e| ("gravity".to_string(), e.to_string()))?,
            )
        }
    };
    // Time.
    let tm = &scene.time;
    let stable = h_over_dx * dx / rock.p_wave_speed();
    let time_step = match (tm.courant, tm.step_s) {
        (Some(_), Some(_)) => {
            return bad(
                "time.step_s",
                "give either time.courant or time.step_s, not both",
            );
        }
        (Some(c), None) => {
            let c = positive("time.courant", c)?;
            if c > MAX_COURANT {
                return bad(
                    "time.courant",
                    format!("must be at most {MAX_COURANT} (stability), got {c}"),
                );
            }
            TimeStep::Courant(c)
        }
        (None, Some(dt)) => {
            let dt = positive("time.step_s", dt)?;
            if dt > MAX_COURANT * stable {
                return bad(
                    "time.step_s",
                    format!(
                        "{dt:e} s is above the stability limit {:.4e} s (Courant {:.3} > {MAX_COURANT}; h = {:.3e} m, c_P = {:.1} m/s)",
                        MAX_COURANT * stable,
                        dt / stable,
                        h_over_dx * dx,
                        rock.p_wave_speed()
                    ),
                );
            }
            TimeStep::Fixed(dt)
        }
        (None, None) => TimeStep::Courant(0.3),
    };
    let max_time = match tm.end_time_s {
        Some(t) => positive("time.end_time_s", t)?,
        None => f64::INFINITY,
    };
    if tm.max_steps == 0 {
        return bad("time.max_steps", "must be at least 1");
    }
    // Curve and stop.
    let curve = match scene.output.curve {
        Some(c) => c,
        None => match (sp.shape, &scene.platens, &scene.gravity) {
            (Shape::Disc, Some(_), _) => Curve::LoadPerThickness,
            (_, Some(_), _) => Curve::AxialStress,
            (_, None, Some(g)) if g.overload_rate_per_s.is_some() => Curve::OverloadDisplacement,
            _ => Curve::TimeDisplacement,
        },
    };
    if matches!(curve, Curve::AxialStress | Curve::LoadPerThickness) && scene.platens.is_none() {
        return bad(
            "output.curve",
            format!("{curve:?} needs [platens] to measure the load"),
        );
    }
    if curve == Curve::OverloadDisplacement
        && scene
            .gravity
            .as_ref()
            .and_then(|g| g.overload_rate_per_s)
            .is_none()
    {
        return bad(
            "output.curve",
            "overload_displacement needs gravity.overload_rate_per_s",
        );
    }
    let st = &scene.stop;
    let out = &scene.output;
    if out.sample_every_steps == 0 {
        return bad("output.sample_every_steps", "must be at least 1");
    }
    if out.frame_every_steps % out.sample_every_steps != 0 {
        return bad(
            "output.frame_every_steps",
            format!(
                "must be a multiple of output.sample_every_steps = {}, got {}",
                out.sample_every_steps, out.frame_every_steps
            ),
        );
    }
    non_negative(
        "output.checkpoint_every_minutes",
        out.checkpoint_every_minutes,
    )?;
    let options = crate::specimens::RunOptions {
        sample_every: out.sample_every_steps,
        max_strain: match st.max_strain {
            Some(v) => positive("stop.max_strain", v)?,
            None => f64::INFINITY,
        },
        stop_below: match st.post_peak_fraction {
            Some(v) => {
                let v = non_negative("stop.post_peak_fraction", v)?;
                if v >= 1.0 {
                    return bad(
                        "stop.post_peak_fraction",
                        format!("must lie in [0, 1), got {v}"),
                    );
                }
                v
            }
            None => 0.0,
        },
        max_stress: match st.max_measure {
            Some(v) => positive("stop.max_measure", v)?,
            None => f64::INFINITY,
        },
        snapshots: out.png,
        max_steps: tm.max_steps,
        max_time,
    };
    if options.max_strain.is_infinite()
        && options.max_stress.is_infinite()
        && max_time.is_infinite()
        && st.post_peak_fraction.is_none()
        && tm.max_steps == super::default_max_steps()
    {
        return bad(
            "stop",
            "the run has no end: give stop.max_strain, stop.post_peak_fraction, stop.max_measure, time.end_time_s or time.max_steps",
        );
    }
    Ok(Built {
        specimen,
        pdsm_marked,
        fissures,
        rock,
        eos,
        strength,
        walls,
        gravity,
        h_over_dx,
        time_step,
        curve,
        size,
        options,
    })
}

/// The specimen of `[specimen]` and its nominal size (width, height) or (D, D).
fn shape(scene: &Scene, dx: f64, memory: f64) -> Check<(Specimen, Vector)> {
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
            Ok((s, Vector::new(w, h)))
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
            if let Some(a) = sp.flat_angle_deg {
                let a = non_negative("specimen.flat_angle_deg", a)?;
                if a >= 180.0 {
                    return bad(
                        "specimen.flat_angle_deg",
                        format!("must lie in [0, 180), got {a}"),
                    );
                }
                if a > 0.0 {
                    let flat = r * (0.5 * a.to_radians()).cos();
                    s.retain(|x| x.y.abs() < flat);
                }
            }
            Ok((s, Vector::new(d, d)))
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
            Ok((s, hi - lo))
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

/// Bytes of memory a new run can get: the least of
/// - `MemAvailable` of /proc/meminfo;
/// - `CommitLimit − Committed_AS` where the kernel refuses to overcommit
///   (`/proc/sys/vm/overcommit_memory` = 2: a larger allocation fails outright);
/// - the cgroup's limit less its usage (`memory.max − memory.current`, cgroup v2, or
///   `memory.limit_in_bytes − memory.usage_in_bytes`, v1), where one is set;
///
/// 16 GB where none of these can be read (not Linux).
pub fn available_memory() -> f64 {
    let read = |path: &str| std::fs::read_to_string(path).ok();
    let number = |path: &str| read(path).and_then(|s| s.trim().parse::<f64>().ok());
    let meminfo = read("/proc/meminfo").unwrap_or_default();
    let kib = |key: &str| {
        let line = meminfo.lines().find(|l| l.starts_with(key))?;
        let v: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(v * 1024.0)
    };
    let strict = read("/proc/sys/vm/overcommit_memory")
        .as_deref()
        .map(str::trim)
        == Some("2");
    let commit = kib("CommitLimit:")
        .zip(kib("Committed_AS:"))
        .filter(|_| strict)
        .map(|(limit, used)| limit - used);
    // `memory.max` reads "max" where no limit is set: no number, no bound.
    let cgroup_v2 = number("/sys/fs/cgroup/memory.max")
        .zip(number("/sys/fs/cgroup/memory.current"))
        .map(|(limit, used)| limit - used);
    let cgroup_v1 = number("/sys/fs/cgroup/memory/memory.limit_in_bytes")
        .zip(number("/sys/fs/cgroup/memory/memory.usage_in_bytes"))
        .map(|(limit, used)| limit - used);
    [kib("MemAvailable:"), commit, cgroup_v2, cgroup_v1]
        .into_iter()
        .flatten()
        .filter(|v| v.is_finite())
        .reduce(f64::min)
        .unwrap_or(16e9)
        .max(0.0)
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

/// SplitMix64: a small, well-mixed deterministic generator for fissure offsets.
struct SplitMix(u64);

impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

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

/// Round a derived value in degrees to 9 decimals, so that `40°` written by [`example`] reads
/// back as exactly 40.
fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

fn material_of(rock: &Elastic) -> super::MaterialSpec {
    super::MaterialSpec {
        density_kg_m3: rock.density(),
        youngs_modulus_pa: rock.youngs_modulus(),
        poisson_ratio: rock.poisson_ratio(),
        eos: EosKind::MieGruneisen,
        gruneisen_gamma: 1.5,
        hugoniot_slope: 1.5,
    }
}

fn failure_of(s: &MohrCoulomb) -> super::FailureSpec {
    super::FailureSpec {
        criterion: CriterionKind::MohrCoulomb,
        cohesion_pa: Some(s.cohesion()),
        friction_angle_deg: Some(deg(s.friction_angle())),
        tensile_strength_pa: Some(s.tensile_strength()),
        coupling: super::Coupling::StressDegradation,
    }
}

fn segment(f: &Fissure) -> FissureSpec {
    FissureSpec {
        from_m: Some([f.a.x, f.a.y]),
        to_m: Some([f.b.x, f.b.y]),
        ..FissureSpec::default()
    }
}

fn base_scene(name: &str, description: &str, specimen: super::SpecimenSpec) -> Scene {
    Scene {
        name: name.into(),
        description: description.into(),
        rollers: Vec::new(),
        specimen,
        material: material_of(&crate::specimens::paper_rock()),
        failure: super::FailureSpec::default(),
        pdsm: super::PdsmSpec::default(),
        fissures: Vec::new(),
        fissure_sets: Vec::new(),
        platens: None,
        gravity: None,
        effects: super::EffectsSpec::default(),
        time: super::TimeSpec::default(),
        stop: super::StopSpec::default(),
        output: super::OutputSpec::default(),
    }
}

fn rectangle(w: f64, h: f64, dx: f64) -> super::SpecimenSpec {
    super::SpecimenSpec {
        shape: Shape::Rectangle,
        width_m: Some(w),
        height_m: Some(h),
        diameter_m: None,
        flat_angle_deg: None,
        vertices_m: None,
        dx_m: dx,
        h_over_dx: crate::specimens::H_OVER_DX,
    }
}

fn viscosity(v: (f64, f64)) -> Option<super::ViscositySpec> {
    Some(super::ViscositySpec {
        alpha: v.0,
        beta: v.1,
    })
}

/// The scene of a compression specimen of the library (the example's set-up, field for field).
pub(super) fn compression_scene(c: &Compression, description: &str) -> Scene {
    let mut s = base_scene(c.name, description, rectangle(c.width, c.height, c.dx));
    s.material = material_of(&c.rock);
    s.failure = failure_of(&c.strength);
    s.pdsm.radius_over_h = c.pdsm_radius_over_h;
    s.fissures = c.fissures.iter().map(segment).collect();
    s.platens = Some(super::PlatenSpec {
        speed_m_s: c.platen_speed,
        ramp_s: Some(5.0 * c.transit_time()),
        bottom_y_m: None,
        top_y_m: None,
    });
    s.effects.viscosity = viscosity(c.viscosity);
    s.effects.crack_contact = Some(super::ContactSpec { stiffness: 1.0 });
    s.stop.max_strain = Some(2e-3);
    s.stop.post_peak_fraction = Some(0.6);
    s
}

pub(super) fn example(name: &str) -> Option<Scene> {
    let dx = 0.625e-3;
    Some(match name {
        "single_flaw" => compression_scene(
            &Compression::single_flaw(dx),
            "Paper specimen (1), Fig. 4-5: 50 x 100 mm, one 15 mm flaw at 45 deg, uniaxial compression between frictionless platens.",
        ),
        "two_flaws" => compression_scene(
            &Compression::two_flaws(dx),
            "Paper specimen (2), Fig. 6-7: 76.2 x 152.4 mm, two stepped 12.7 mm flaws at 45 deg (Bobet & Einstein geometry).",
        ),
        "flaw_array" => compression_scene(
            &Compression::flaw_array(1.5e-3),
            "Paper specimen (3), Fig. 8-9: 150 x 300 mm, 3 x 5 echelon array of 40 mm flaws at 45 deg.",
        ),
        "intact_ucs" => compression_scene(
            &Compression::intact(dx),
            "Intact 50 x 100 mm specimen: the UCS reference (Mohr-Coulomb 25.52 MPa).",
        ),
        "brazilian_disc" => {
            let b = Brazilian::new(0.5e-3);
            let mut s = base_scene(
                "brazilian_disc",
                "Brazilian disc (indirect tension): D = 50 mm, flats over a 20 deg loading arc, frictionless platens.",
                super::SpecimenSpec {
                    shape: Shape::Disc,
                    width_m: None,
                    height_m: None,
                    diameter_m: Some(b.diameter),
                    flat_angle_deg: Some(deg(b.arc)),
                    vertices_m: None,
                    dx_m: b.dx,
                    h_over_dx: crate::specimens::H_OVER_DX,
                },
            );
            s.material = material_of(&b.rock);
            s.failure = failure_of(&b.strength);
            s.platens = Some(super::PlatenSpec {
                speed_m_s: b.platen_speed,
                ramp_s: Some(5.0 * b.transit_time()),
                bottom_y_m: None,
                top_y_m: None,
            });
            s.effects.viscosity = viscosity(b.viscosity);
            s.effects.crack_contact = Some(super::ContactSpec { stiffness: 1.0 });
            s.stop.max_strain = Some(3e-3);
            s.stop.post_peak_fraction = Some(0.6);
            s
        }
        "jointed_slope" => {
            let sl = Slope::new(0.35);
            let mut s = base_scene(
                "jointed_slope",
                "Jointed rock slope under gravity overloading (paper Sec. 5.4, our reconstruction): 30 m at 60 deg, joint set J1 dipping 35 deg out of the face.",
                super::SpecimenSpec {
                    shape: Shape::Polygon,
                    width_m: None,
                    height_m: None,
                    diameter_m: None,
                    flat_angle_deg: None,
                    vertices_m: Some(Slope::outline().iter().map(|p| [p.x, p.y]).collect()),
                    dx_m: sl.dx,
                    h_over_dx: crate::specimens::H_OVER_DX,
                },
            );
            s.material = material_of(&sl.rock);
            s.failure = failure_of(&sl.strength);
            s.fissures = sl.joints.iter().map(segment).collect();
            s.rollers = vec![Side::Bottom, Side::Left, Side::Right];
            s.gravity = Some(super::GravitySpec {
                g_m_s2: [0.0, -9.81],
                overload_rate_per_s: Some(sl.overload_rate),
            });
            s.effects.viscosity = viscosity(sl.viscosity);
            s.effects.crack_contact = Some(super::ContactSpec { stiffness: 1.0 });
            s.stop.max_strain = Some(40.0);
            s.stop.max_measure = Some(3.0 * sl.dx);
            s.output.sample_every_steps = 100;
            s
        }
        "elastic_compression" => {
            let rock = crate::specimens::paper_rock();
            let (w, h) = (0.025, 0.05);
            let t_load = 100.0 * h / rock.p_wave_speed();
            let mut s = base_scene(
                "elastic_compression",
                "Elastic block between frictionless platens to 0.04 % strain in 100 P-wave transits: the plane-strain modulus (17.34 GPa).",
                rectangle(w, h, dx),
            );
            s.specimen.h_over_dx = 1.2;
            s.platens = Some(super::PlatenSpec {
                speed_m_s: 4e-4 * h / t_load,
                ramp_s: Some(0.1 * t_load),
                bottom_y_m: None,
                top_y_m: None,
            });
            s.effects.viscosity = viscosity((0.2, 0.0));
            s.effects.gradient_correction = true;
            s.time.end_time_s = Some(t_load);
            s.output.sample_every_steps = 25;
            s.output.frame_every_steps = 1000;
            s
        }
        _ => return None,
    })
}
