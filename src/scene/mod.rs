//! Scene files: a whole test (specimen, material, fissures, boundaries, loading, effects, time,
//! stop conditions, outputs) as TOML, for running without writing Rust (`iksph run SCENE`).
//!
//! Every field carries its unit in its name (`_m`, `_pa`, `_deg`, `_s`, `_m_s`, `_kg_m3`,
//! `_per_s`; no suffix: dimensionless). Unknown fields are rejected, so a typo such as
//! `poissons_ratio` is an error, not a silently ignored line. Every error names the file, the
//! line and the field ([`SceneError`]). `docs/scenes.md` documents each field; `iksph new
//! SPECIMEN` writes a starter scene for every example.
//!
//! Only the effects a scene names are run: [`run`] dispatches once, at start-up, to the
//! monomorphised simulation type with exactly those pair effects (viscosity, artificial stress,
//! crack contact, XSPH) and that fracture coupling; effects it does not name are not in the type
//! and cost nothing (`cargo bench --bench scene` measures it).
//!
//! ```
//! use iksph::scene::Scene;
//! let text = r#"
//! name = "block"
//! [specimen]
//! shape = "rectangle"
//! width_m = 0.02
//! height_m = 0.04
//! dx_m = 1e-3
//! [material]
//! density_kg_m3 = 2600.0
//! youngs_modulus_pa = 17e9
//! poisson_ratio = 0.14
//! [platens]
//! speed_m_s = 0.01
//! [stop]
//! max_strain = 1e-3
//! "#;
//! let scene = Scene::parse(text, "block.toml")?;
//! let plan = scene.plan()?;
//! assert_eq!(plan.particles, 20 * 40);
//! let bad = text.replace("poisson_ratio = 0.14", "poisson_ratio = 0.5");
//! let err = Scene::parse(&bad, "block.toml").unwrap_err();
//! assert_eq!((err.line, err.field.as_str()), (11, "material.poisson_ratio"));
//! # Ok::<(), iksph::scene::SceneError>(())
//! ```

mod build;
mod run;

pub use build::{Built, Curve, SceneEos, available_memory};
pub use run::{
    CHECKPOINT_FILE, Pause, Progress, RunError, RunOptions as SceneRunOptions, RunOutcome,
    SceneSim, SceneStepper, run, with_simulation,
};

use serde::{Deserialize, Serialize};

/// A scene error: where in which file, which field, and what is wrong. Displayed as
/// `file:line:column: field: message`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: `{field}`: {message}")]
pub struct SceneError {
    /// The scene file as given.
    pub file: String,
    /// 1-based line of the offending field (of its table when the field is missing).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted path of the field, e.g. `material.poisson_ratio` or `fissures[1].length_m`.
    pub field: String,
    /// What is wrong, with the rejected value.
    pub message: String,
}

impl SceneError {
    /// An error about `field` not (yet) located in a file (line and column 0).
    pub fn unlocated(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: String::new(),
            line: 0,
            column: 0,
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A scene as read from TOML. See the module docs and `docs/scenes.md`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name used in titles and file names.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Faces of the specimen's bounding box held by frictionless rollers (fixed mirror walls).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rollers: Vec<Side>,
    /// Geometry and discretisation.
    pub specimen: SpecimenSpec,
    /// Elastic constants and equation of state.
    pub material: MaterialSpec,
    /// Failure criterion and fracture coupling (default: none, elastic).
    #[serde(default)]
    pub failure: FailureSpec,
    /// PDSM settings for the fissures.
    #[serde(default)]
    pub pdsm: PdsmSpec,
    /// Explicit fissures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fissures: Vec<FissureSpec>,
    /// Generated sets of parallel fissures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fissure_sets: Vec<FissureSetSpec>,
    /// Two frictionless rigid platens on the bottom and top faces, closing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platens: Option<PlatenSpec>,
    /// Gravity, optionally ramped from zero as an overload factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravitySpec>,
    /// Optional numerics; absent means off.
    #[serde(default)]
    pub effects: EffectsSpec,
    /// Time step and time limits.
    #[serde(default)]
    pub time: TimeSpec,
    /// Stop conditions.
    #[serde(default)]
    pub stop: StopSpec,
    /// Output schedule.
    #[serde(default)]
    pub output: OutputSpec,
}

/// A face of the specimen's bounding box.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// y = min.
    Bottom,
    /// y = max.
    Top,
    /// x = min.
    Left,
    /// x = max.
    Right,
}

/// Specimen shapes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `width_m` × `height_m`, lower-left corner at the origin.
    Rectangle,
    /// Disc of `diameter_m` centred at the origin, optionally with two flats (`flat_angle_deg`,
    /// the loading arc 2α of a Brazilian test).
    Disc,
    /// Polygon `vertices_m` (counter-clockwise or clockwise).
    Polygon,
}

/// `[specimen]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenSpec {
    /// `rectangle`, `disc` or `polygon`.
    pub shape: Shape,
    /// Rectangle width \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Rectangle height \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Disc diameter \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Disc loading arc 2α \[°\] (flats at y = ±R cos α); 0 = no flats.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flat_angle_deg: Option<f64>,
    /// Polygon vertices \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices_m: Option<Vec<[f64; 2]>>,
    /// Particle spacing Δx \[m\].
    pub dx_m: f64,
    /// Smoothing length over spacing, h/Δx ∈ \[1, 2\] (default 1.2).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
}

fn default_h_over_dx() -> f64 {
    1.2
}

/// Equation of state.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EosKind {
    /// Mie–Grüneisen with C0 = √(K/ρ0) (PHYSICS.md A.9).
    #[default]
    MieGruneisen,
    /// Linear p = K (ρ/ρ0 − 1).
    Linear,
}

/// `[material]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Density ρ0 \[kg/m³\].
    pub density_kg_m3: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν ∈ (−1, 0.5).
    pub poisson_ratio: f64,
    /// `mie_gruneisen` (default) or `linear`.
    #[serde(default)]
    pub eos: EosKind,
    /// Grüneisen Γ of the Mie–Grüneisen EOS (default 1.5).
    #[serde(default = "default_mg")]
    pub gruneisen_gamma: f64,
    /// Hugoniot slope s of the Mie–Grüneisen EOS (default 1.5).
    #[serde(default = "default_mg")]
    pub hugoniot_slope: f64,
}

fn default_mg() -> f64 {
    1.5
}

/// Failure criterion.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CriterionKind {
    /// Elastic: nothing fails (no failure arrays, no mask).
    #[default]
    None,
    /// Mohr–Coulomb with tension cut-off.
    MohrCoulomb,
}

/// Fracture coupling of failed particles.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coupling {
    /// Failed particles keep compressive pressure only (default; docs/specimens.md says why).
    #[default]
    StressDegradation,
    /// ξ_iξ_j on the kernel gradient (symmetric).
    PairMask,
    /// The paper's ξ_i (Eq. 10; not momentum-conserving).
    RowMask,
}

/// `[failure]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureSpec {
    /// `none` (default) or `mohr_coulomb`.
    #[serde(default)]
    pub criterion: CriterionKind,
    /// Cohesion c \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion_pa: Option<f64>,
    /// Friction angle φ \[°\], in \[0, 90).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<f64>,
    /// Tensile strength σ_t \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength_pa: Option<f64>,
    /// `stress_degradation` (default), `pair_mask` or `row_mask`.
    #[serde(default)]
    pub coupling: Coupling,
}

/// What PDSM does to the particles near a fissure.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PdsmActionKind {
    /// Delete them (an open flaw).
    #[default]
    Delete,
    /// Flag them as pre-existing failures (needs a failure criterion).
    Flag,
    /// Cut the bonds across the fissure (needs a failure criterion).
    Cut,
}

/// `[pdsm]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdsmSpec {
    /// Search radius r_d over h (the paper: 1).
    #[serde(default = "one")]
    pub radius_over_h: f64,
    /// `delete` (default), `flag` or `cut`.
    #[serde(default)]
    pub action: PdsmActionKind,
}

impl Default for PdsmSpec {
    fn default() -> Self {
        Self {
            radius_over_h: 1.0,
            action: PdsmActionKind::Delete,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// `[[fissures]]`: either `centre_m` + `length_m` + `angle_deg`, or `from_m` + `to_m`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FissureSpec {
    /// Centre \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_m: Option<[f64; 2]>,
    /// Length \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Angle from the x axis, counter-clockwise \[°\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// One end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_m: Option<[f64; 2]>,
    /// The other end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_m: Option<[f64; 2]>,
}

/// `[[fissure_sets]]`: parallel trace lines `spacing_m` apart (normal distance) at `angle_deg`;
/// along each line, fissures of `trace_length_m` cover the fraction `persistence` of the line
/// (gaps of `trace_length_m (1 − p)/p`), each line shifted by a random offset from `seed`. Only
/// fissures that lie wholly inside the region (default: the specimen's bounding box shrunk by
/// Δx) are kept.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FissureSetSpec {
    /// Orientation from the x axis \[°\].
    pub angle_deg: f64,
    /// Length of each fissure \[m\].
    pub trace_length_m: f64,
    /// Normal spacing between trace lines \[m\].
    pub spacing_m: f64,
    /// Fraction of each trace line that is fissure, in (0, 1\].
    pub persistence: f64,
    /// Random seed of the offsets.
    #[serde(default)]
    pub seed: u64,
    /// Lower-left corner of the region \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region_min_m: Option<[f64; 2]>,
    /// Upper-right corner of the region \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region_max_m: Option<[f64; 2]>,
}

/// `[platens]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatenSpec {
    /// Closing speed of the two platens together \[m/s\].
    pub speed_m_s: f64,
    /// Velocity ramp \[s\] (default: 5 P-wave transit times of the height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_s: Option<f64>,
    /// Initial y of the bottom platen \[m\] (default: the specimen's bottom face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bottom_y_m: Option<f64>,
    /// Initial y of the top platen \[m\] (default: the specimen's top face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_y_m: Option<f64>,
}

/// `[gravity]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    /// Gravity vector \[m/s²\].
    pub g_m_s2: [f64; 2],
    /// Overload rate λ \[1/s\]: gravity ramps from zero, overload factor F_o = λ t. Absent:
    /// constant gravity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overload_rate_per_s: Option<f64>,
}

/// `[effects]`; an absent table means the effect is off (not in the simulation type).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectsSpec {
    /// Monaghan artificial viscosity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<ViscositySpec>,
    /// Monaghan/Gray artificial stress against the tensile instability.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_stress: Option<ArtificialStressSpec>,
    /// XSPH velocity smoothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xsph: Option<XsphSpec>,
    /// Compression-only contact across failed or cut pairs (needs a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack_contact: Option<ContactSpec>,
    /// Bonet–Lok kernel gradient correction of L and dρ/dt (default off).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub gradient_correction: bool,
}

/// Viscosity coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// Linear coefficient α.
    pub alpha: f64,
    /// Quadratic coefficient β.
    pub beta: f64,
}

/// Artificial stress settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressSpec {
    /// ε (default 0.3).
    #[serde(default = "default_as_eps")]
    pub epsilon: f64,
    /// Exponent n (default 4).
    #[serde(default = "default_as_n")]
    pub exponent: i32,
}

fn default_as_eps() -> f64 {
    0.3
}
fn default_as_n() -> i32 {
    4
}

/// XSPH settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct XsphSpec {
    /// ε_X (default 0.5).
    #[serde(default = "default_xsph")]
    pub epsilon: f64,
}

fn default_xsph() -> f64 {
    0.5
}

/// Crack-contact settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Relative stiffness κ (default 1).
    #[serde(default = "one")]
    pub stiffness: f64,
}

/// `[time]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Courant number of the adaptive step, (0, 0.5\] (default 0.3; exclusive with `step_s`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub courant: Option<f64>,
    /// Fixed time step \[s\] (checked against the stability limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_s: Option<f64>,
    /// End time \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time_s: Option<f64>,
    /// Step limit (default 10 000 000).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

impl Default for TimeSpec {
    fn default() -> Self {
        Self {
            courant: None,
            step_s: None,
            end_time_s: None,
            max_steps: default_max_steps(),
        }
    }
}

fn default_max_steps() -> u64 {
    10_000_000
}

/// `[stop]`: the run stops at the first condition met (or at the time and step limits).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Stop once the curve's x (strain, closure/D, overload factor, or time) reaches this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_strain: Option<f64>,
    /// Stop once, after the peak, the curve's y has fallen below this fraction of the peak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_peak_fraction: Option<f64>,
    /// Stop once the curve's y (stress, load, or displacement) reaches this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_measure: Option<f64>,
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Steps between samples of the curve and the history (default 50).
    #[serde(default = "default_sample")]
    pub sample_every_steps: u64,
    /// Steps between VTK/PNG frames, a multiple of `sample_every_steps` (default 1000; 0 = none).
    #[serde(default = "default_frames")]
    pub frame_every_steps: u64,
    /// Write the ParaView series (default true).
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Write PNG pictures (default true).
    #[serde(default = "yes")]
    pub png: bool,
    /// What the curve measures (default: chosen from the loading).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<Curve>,
    /// Write `checkpoint.bin` at the first sample after this many steps since the last one
    /// (default 0: by wall time only). `iksph run --resume DIR` continues from it.
    #[serde(default)]
    pub checkpoint_every_steps: u64,
    /// Write `checkpoint.bin` at the first sample after this many minutes of wall time since
    /// the last one (default 10; 0: by steps only). Checkpoints never change the results.
    #[serde(default = "default_checkpoint_minutes")]
    pub checkpoint_every_minutes: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            sample_every_steps: default_sample(),
            frame_every_steps: default_frames(),
            vtk: true,
            png: true,
            curve: None,
            checkpoint_every_steps: 0,
            checkpoint_every_minutes: default_checkpoint_minutes(),
        }
    }
}

fn default_checkpoint_minutes() -> f64 {
    10.0
}
fn default_sample() -> u64 {
    50
}
fn default_frames() -> u64 {
    1000
}
fn yes() -> bool {
    true
}

/// What `iksph check` prints: the run before it starts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// Particles after PDSM.
    pub particles: usize,
    /// Particles PDSM deleted or flagged.
    pub pdsm_marked: usize,
    /// Fissures seeded (explicit and generated).
    pub fissures: usize,
    /// Smoothing length h \[m\].
    pub smoothing_length_m: f64,
    /// P-wave speed √((K + 4G/3)/ρ) \[m/s\].
    pub p_wave_speed_m_s: f64,
    /// Largest stable time step of the initial state, Courant 0.5 × h/c_P \[s\].
    pub stable_time_step_s: f64,
    /// The time step the run starts with \[s\].
    pub time_step_s: f64,
    /// Estimated steps: the least of the stop bounds (`time.max_steps`; `time.end_time_s`;
    /// `stop.max_strain` at the loading rate, through the platens' velocity ramp), at the
    /// initial time step. A Courant-limited step that shrinks during the run (fast or
    /// compressed particles) takes more steps to a time or strain bound; never more than
    /// `time.max_steps`.
    pub estimated_steps: u64,
    /// What bounds that estimate.
    pub steps_from: &'static str,
    /// Estimated peak memory \[bytes\] (1.2 KB per particle, measured ≈ 1.1 KB).
    pub estimated_memory_bytes: u64,
    /// Estimated wall time on this many threads \[s\] (3 × 10⁶ particle-steps/s on 2 threads,
    /// measured at 39 200 particles with fracture, scaled by the thread count).
    pub estimated_seconds: f64,
    /// Threads the estimate assumes.
    pub threads: usize,
    /// The curve the run records.
    pub curve: Curve,
    /// Effects in the simulation type.
    pub effects: Vec<&'static str>,
    /// The checkpoint schedule and size.
    pub checkpoints: String,
}

impl std::fmt::Display for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "particles        {} ({} removed or flagged by PDSM, {} fissures)",
            self.particles, self.pdsm_marked, self.fissures
        )?;
        writeln!(f, "h                {:.4e} m", self.smoothing_length_m)?;
        writeln!(f, "P-wave speed     {:.1} m/s", self.p_wave_speed_m_s)?;
        writeln!(
            f,
            "time step        {:.4e} s (stability limit {:.4e} s)",
            self.time_step_s, self.stable_time_step_s
        )?;
        writeln!(
            f,
            "steps            ≈ {} ({})",
            self.estimated_steps, self.steps_from
        )?;
        writeln!(
            f,
            "memory           ≈ {:.1} MB",
            self.estimated_memory_bytes as f64 / 1e6
        )?;
        writeln!(
            f,
            "run time         ≈ {} on {} thread(s)",
            human_seconds(self.estimated_seconds),
            self.threads
        )?;
        writeln!(f, "curve            {}", self.curve.describe())?;
        writeln!(f, "checkpoints      {}", self.checkpoints)?;
        write!(
            f,
            "effects          {}",
            if self.effects.is_empty() {
                "none".to_string()
            } else {
                self.effects.join(", ")
            }
        )
    }
}

/// `93 s`, `12 min`, `2.5 h`.
pub fn human_seconds(s: f64) -> String {
    if !s.is_finite() {
        "unknown".into()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

impl Scene {
    /// Parse and validate a scene. `file` is only used in error messages.
    ///
    /// # Errors
    /// A [`SceneError`] naming the line and field for a TOML syntax error, an unknown, missing
    /// or mistyped field, or any invalid value (zero, negative or NaN where a positive value is
    /// needed, ν ≥ 0.5, a fissure outside the specimen, a platen not touching the specimen, a
    /// time step above the stability limit, …).
    ///
    /// A specimen whose run would need more than 80 % of the memory this process can get
    /// ([`available_memory`]) is refused (`specimen.dx_m`) before anything is allocated.
    pub fn parse(text: &str, file: &str) -> Result<Self, SceneError> {
        Self::parse_within(text, file, available_memory())
    }

    /// [`parse`](Scene::parse) with a memory budget of `memory` bytes instead of what the
    /// machine has: a service that accepts scenes from others, or a test, bounds what one scene
    /// may build. A specimen whose run would need more than 80 % of the budget is refused
    /// (`specimen.dx_m`), with the estimate, before its lattice is allocated.
    ///
    /// ```
    /// use iksph::scene::Scene;
    /// let text = Scene::example("single_flaw").unwrap().to_toml();
    /// let e = Scene::parse_within(&text, "s.toml", 1e6).unwrap_err();
    /// assert_eq!(e.field, "specimen.dx_m");
    /// assert!(Scene::parse_within(&text, "s.toml", 1e9).is_ok());
    /// ```
    pub fn parse_within(text: &str, file: &str, memory: f64) -> Result<Self, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| toml_error(&e, text, file))?;
        build::build(&scene, memory)
            .map_err(|(field, message)| located(text, file, &field, message))?;
        Ok(scene)
    }

    /// Read and [`parse`](Scene::parse) a scene file; returns the scene and its exact text.
    pub fn read(path: &std::path::Path) -> Result<(Self, String), SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: file.clone(),
            line: 0,
            column: 0,
            field: "(file)".into(),
            message: format!("cannot read the scene: {e}"),
        })?;
        Ok((Self::parse(&text, &file)?, text))
    }

    /// The scene as TOML (what `iksph new` writes).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Check every value and build the parts of the simulation (specimen after PDSM, walls,
    /// material, effects settings, stop options) without running it.
    pub fn build(&self) -> Result<Built, SceneError> {
        build::build(self, available_memory())
            .map_err(|(field, message)| SceneError::unlocated(field, message))
    }

    /// What the run will be: particle count, h, wave speed, time step, steps, memory and time.
    /// `Err` as for [`Scene::parse`] (with the file name empty).
    pub fn plan(&self) -> Result<Plan, SceneError> {
        Ok(self.build()?.plan(self, rayon::current_num_threads()))
    }

    /// The starter scene of an example (`iksph new NAME`): `single_flaw`, `two_flaws`,
    /// `flaw_array`, `intact_ucs`, `brazilian_disc`, `jointed_slope` or `elastic_compression`.
    /// `None` for another name.
    pub fn example(name: &str) -> Option<Self> {
        build::example(name)
    }

    /// Names accepted by [`Scene::example`].
    pub const EXAMPLES: [&'static str; 7] = [
        "single_flaw",
        "two_flaws",
        "flaw_array",
        "intact_ucs",
        "brazilian_disc",
        "jointed_slope",
        "elastic_compression",
    ];
}

/// A `toml` error as a [`SceneError`]: line and column from the span, the field from the key at
/// the span and the table it is in.
fn toml_error(e: &toml::de::Error, text: &str, file: &str) -> SceneError {
    let (line, column, field) = match e.span() {
        Some(span) => {
            let (line, column) = line_col(text, span.start);
            (line, column, field_at(text, line))
        }
        None => (1, 1, String::new()),
    };
    SceneError {
        file: file.into(),
        line,
        column,
        field,
        message: e.message().trim().to_string(),
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
    (line, column)
}

/// The dotted field path of the key on `line` (1-based), or of the table header on it.
fn field_at(text: &str, line: usize) -> String {
    let mut path = String::new();
    for (k, (header, key)) in keys(text).enumerate() {
        if k + 1 == line {
            return match key {
                Some(key) if header.is_empty() => key,
                Some(key) => format!("{header}.{key}"),
                None => header,
            };
        }
        path = header;
    }
    path
}

/// Per line: the table path in force (`material`, `fissures[1]`) and the key defined on the line.
fn keys(text: &str) -> impl Iterator<Item = (String, Option<String>)> + '_ {
    let mut header = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    text.lines().map(move |raw| {
        let l = raw.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let name = name.trim().to_string();
            let k = counts.entry(name.clone()).or_insert(0);
            header = format!("{name}[{k}]");
            *k += 1;
            (header.clone(), None)
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.split(']').next()) {
            header = name.trim().to_string();
            (header.clone(), None)
        } else if !l.starts_with('#') && l.contains('=') {
            let key = l.split('=').next().unwrap_or("").trim().trim_matches('"');
            (header.clone(), Some(key.to_string()))
        } else {
            (header.clone(), None)
        }
    })
}

/// Locate `field` (dotted path) in the text: its key line, else the longest matching prefix
/// (an inline table, or the table header when the field is missing), else line 1.
fn located(text: &str, file: &str, field: &str, message: String) -> SceneError {
    let mut best = (0usize, 1usize);
    for (k, (header, key)) in keys(text).enumerate() {
        let path = match &key {
            Some(key) if header.is_empty() => key.clone(),
            Some(key) => format!("{header}.{key}"),
            None => header.clone(),
        };
        let matches = field == path
            || field.starts_with(&format!("{path}."))
            || field.starts_with(&format!("{path}["));
        if !path.is_empty() && matches && path.len() > best.0 {
            best = (path.len(), k + 1);
        }
    }
    let line = best.1;
    let column = text
        .lines()
        .nth(line - 1)
        .map_or(1, |l| l.len() - l.trim_start().len() + 1);
    SceneError {
        file: file.into(),
        line,
        column,
        field: field.into(),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locator_finds_keys_arrays_and_inline_tables() {
        let text = "name = \"x\"\n[material]\npoisson_ratio = 0.6\n[[fissures]]\nlength_m = 1\n[[fissures]]\nlength_m = 2\n[effects]\nviscosity = { alpha = 1, beta = 1 }\n";
        assert_eq!(
            located(text, "f", "material.poisson_ratio", "m".into()).line,
            3
        );
        assert_eq!(
            located(text, "f", "fissures[1].length_m", "m".into()).line,
            7
        );
        assert_eq!(
            located(text, "f", "fissures[0].centre_m", "m".into()).line,
            4
        );
        assert_eq!(
            located(text, "f", "effects.viscosity.alpha", "m".into()).line,
            9
        );
        assert_eq!(located(text, "f", "name", "m".into()).line, 1);
        assert_eq!(field_at(text, 5), "fissures[0].length_m");
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }
}
