//! Scene files: a whole test (specimen, material, fissures, boundaries, loading, effects, time,
//! stop conditions, outputs) as TOML, for running without writing Rust (`iksph run SCENE`).
//!
//! Every field carries its unit in its name (`_m`, `_pa`, `_deg`, `_s`, `_m_s`, `_kg_m3`,
//! `_per_s`; no suffix: dimensionless). Unknown fields are rejected, so a typo such as
//! `poissons_ratio` is an error, not a silently ignored line. Every error names the file, the
//! line and the field ([`SceneError`]). `docs/scenes.md` documents each field; `iksph new
//! SPECIMEN` writes a starter scene for every example.
//!
//! | file | job |
//! |---|---|
//! | `spec.rs` | the tables as serde types |
//! | `validate.rs`, `shape.rs`, `fissures.rs`, `checks.rs` | every value checked once, by building the library objects ([`Built`]) |
//! | `locate.rs` | the line and column of a field, and the field at a place (toml's spans) |
//! | `plan.rs`, `memory.rs` | what a run will be ([`Plan`], `iksph check`); the memory it needs and may use |
//! | `examples.rs` | the starter scene of every example |
//! | `dispatch.rs` | one dispatch to the monomorphised simulation |
//! | `run.rs`, `frames.rs` | the run, its checkpoints and outputs (feature `report`) |
//!
//! Only the effects a scene names are run: the simulation is chosen once, at start-up
//! ([`Scene::simulation`]), with exactly the fracture coupling and the effects that change what
//! the solver computes (artificial stress, XSPH) in its type; see `dispatch.rs` for what is
//! chosen at run time (`cargo bench -p iksph-benches --bench scene` measures it).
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

mod checks;
mod dispatch;
mod examples;
mod fissures;
#[cfg(feature = "report")]
mod frames;
mod locate;
mod memory;
mod plan;
#[cfg(feature = "report")]
mod run;
mod shape;
mod spec;
mod validate;

pub use crate::memory::available_memory;
pub use dispatch::SceneSim;
pub use plan::{Plan, human_seconds};
#[cfg(feature = "report")]
pub use run::{
    CHECKPOINT_FILE, Pause, Progress, RunError, RunOptions, RunOutcome, restore_checkpoint, run,
};
pub use spec::*;
pub use validate::{Built, SceneEffects, SceneEos};

use crate::simulation::SimulationView;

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
        let scene: Scene = toml::from_str(text).map_err(|e| locate::toml_error(&e, text, file))?;
        validate::build(&scene, memory)
            .map_err(|(field, message)| locate::located(text, file, &field, message))?;
        Ok(scene)
    }

    /// The largest scene file [`Scene::read`] accepts \[bytes\] (16 MiB: a scene with 10 000
    /// explicit fissures is ≈ 1 MB).
    pub const MAX_BYTES: u64 = 16 << 20;

    /// Read and [`parse`](Scene::parse) a scene file; returns the scene and its exact text. At
    /// most [`Scene::MAX_BYTES`] are read: a larger file (or a device such as `/dev/zero`) is
    /// refused, naming the limit, before more is allocated.
    pub fn read(path: &std::path::Path) -> Result<(Self, String), SceneError> {
        let file = path.display().to_string();
        let unreadable = |message: String| SceneError {
            file: file.clone(),
            line: 0,
            column: 0,
            field: "(file)".into(),
            message,
        };
        let bytes = crate::files::read_bounded(path, Self::MAX_BYTES).map_err(|e| {
            if e.kind() == std::io::ErrorKind::FileTooLarge {
                unreadable(format!(
                    "the scene is larger than the limit of {} bytes (Scene::MAX_BYTES); nothing was read beyond it",
                    Self::MAX_BYTES
                ))
            } else {
                unreadable(format!("cannot read the scene: {e}"))
            }
        })?;
        let text = String::from_utf8(bytes)
            .map_err(|e| unreadable(format!("the scene is not UTF-8 text: {e}")))?;
        Ok((Self::parse(&text, &file)?, text))
    }

    /// The scene as TOML (what `iksph new` writes).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Check every value and build the parts of the simulation (specimen after PDSM, walls,
    /// material, effects, stop options) without running it.
    pub fn build(&self) -> Result<Built, SceneError> {
        validate::build(self, available_memory())
            .map_err(|(field, message)| SceneError::unlocated(field, message))
    }

    /// The simulation the scene runs, built as `iksph run` builds it (for tests, benches and
    /// programs that step a scene themselves); `Err` also for what only the whole particle set
    /// shows (coincident particles).
    ///
    /// ```
    /// use iksph::scene::Scene;
    /// let mut scene = Scene::example("intact_ucs").unwrap();
    /// scene.specimen.dx_m = 5e-3;
    /// let mut sim = scene.simulation()?;
    /// sim.run_steps(10)?;
    /// assert_eq!(sim.steps(), 10);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn simulation(&self) -> Result<Box<dyn SimulationView>, SceneError> {
        let built = self.build()?;
        Self::simulation_of(&built)
    }

    /// The simulation of an already checked scene.
    pub fn simulation_of(built: &Built) -> Result<Box<dyn SimulationView>, SceneError> {
        dispatch::simulation(built).map_err(|e| {
            let (field, message) = checks::lib("specimen")(e);
            SceneError::unlocated(field, message)
        })
    }

    /// What the run will be: particle count, h, wave speed, time step, steps, memory and time.
    /// `Err` as for [`Scene::parse`] (with the file name empty).
    pub fn plan(&self) -> Result<Plan, SceneError> {
        Ok(self.build()?.plan(self, rayon::current_num_threads()))
    }

    /// [`Scene::plan`] after building the simulation as a run would, so that `iksph check`
    /// refuses exactly what `iksph run` refuses; errors are located in `text` (read from
    /// `file`).
    pub fn check(&self, text: &str, file: &str) -> Result<Plan, SceneError> {
        let located =
            |(field, message): (String, String)| locate::located(text, file, &field, message);
        let built = validate::build(self, available_memory()).map_err(located)?;
        dispatch::simulation(&built).map_err(|e| located(checks::lib("specimen")(e)))?;
        Ok(built.plan(self, rayon::current_num_threads()))
    }

    /// The starter scene of an example (`iksph new NAME`): `single_flaw`, `two_flaws`,
    /// `flaw_array`, `intact_ucs`, `brazilian_disc`, `jointed_slope`, `elastic_compression`,
    /// `biaxial`, `tunnel_breakout`, `layered_slope` or `rubber_rings`.
    /// `None` for another name.
    pub fn example(name: &str) -> Option<Self> {
        examples::example(name)
    }

    /// The starter scene of example `name` at spacing `dx` \[m\]: the scene of
    /// [`Scene::example`] with `dx_m` replaced, and, where its geometry is set in Δx, that
    /// geometry rebuilt (`layered_slope`: the seam 3 Δx thick; `tunnel_breakout`: the block a
    /// whole number of Δx). `None` for another name.
    pub fn example_at(name: &str, dx: f64) -> Option<Self> {
        examples::example_at(name, dx)
    }

    /// The `biaxial` scene at Δx `dx` \[m\] and confinement `sigma3` \[Pa\] (σ3 = 0: the
    /// uniaxial test; `Scene::example("biaxial")` is Δx 1.25 mm, 5 MPa): the scene of
    /// [`crate::paper::Compression::biaxial`], field for field, its stop strain scaled with
    /// Mohr–Coulomb's peak.
    pub fn biaxial(dx: f64, sigma3: f64) -> Self {
        examples::biaxial(dx, sigma3)
    }

    /// The `tunnel_breakout` scene at σ_max/σ_c `ratio` and `radius_over_dx` particles across
    /// the radius ([`crate::tunnel::Breakout::granite`]; the shipped scene is 0.8 at 20).
    pub fn tunnel_breakout(ratio: f64, radius_over_dx: f64) -> Self {
        examples::tunnel_scene(ratio, radius_over_dx)
    }

    /// The `layered_slope` scene at spacing `dx` \[m\] (the seam 3 Δx thick;
    /// [`crate::paper::WeakSeam::default_for`]).
    pub fn layered_slope(dx: f64) -> Self {
        examples::layered_slope_scene(dx)
    }

    /// Names accepted by [`Scene::example`].
    pub const EXAMPLES: [&'static str; 11] = [
        "single_flaw",
        "two_flaws",
        "flaw_array",
        "intact_ucs",
        "brazilian_disc",
        "jointed_slope",
        "elastic_compression",
        "biaxial",
        "tunnel_breakout",
        "layered_slope",
        "rubber_rings",
    ];
}
