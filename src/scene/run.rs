//! Running a scene: one dispatch to the monomorphised simulation, the loading run, and every
//! output file.

use super::build::{Built, Curve, SceneEos};
use super::{Coupling, Scene, SceneError};
use crate::effects::{ArtificialStress, ArtificialViscosity, CrackContact, Effect, Xsph};
use crate::failure::{FailureCriterion, NoFailure};
use crate::kernel::CubicSpline;
use crate::mask::{KernelMask, NoMask, PairMask, RowMask, StressDegradation};
use crate::material::Material;
use crate::neighbour::CellList;
use crate::output::write_atomic;
use crate::simulation::Simulation;
use crate::specimens::{CurveLabels, Record, Sample, run_loading_with, write_report};
use crate::vtk::{Collection, Frame};
use std::path::{Path, PathBuf};

/// The simulation type of a scene: everything but the failure criterion, the coupling and the
/// effects tuple is fixed.
pub type SceneSim<F, M, X> = Simulation<CubicSpline, SceneEos, F, CellList, M, X>;

/// How to run a scene.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output folder (created).
    pub out: PathBuf,
}

/// Progress of a run, passed to the caller after every sample.
#[derive(Copy, Clone, Debug)]
pub struct Progress {
    /// The sample just taken.
    pub sample: Sample,
    /// Fraction of the run done by the nearest limit (steps, time or curve x), in \[0, 1\].
    pub fraction: f64,
    /// Wall-clock seconds since the start.
    pub elapsed: f64,
}

/// What a finished run produced.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The recorded curve, peak, first failure and snapshots.
    pub record: Record,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// [`Simulation::state_digest`] of the final state.
    pub state_digest: u64,
    /// Particles.
    pub particles: usize,
}

/// Why a run ended without its outputs.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene is invalid (nothing was written).
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// An output file could not be written.
    #[error("cannot write {path}: {message}")]
    Output {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        message: String,
    },
    /// The simulation blew up (non-finite values or a runaway particle). Everything written
    /// before stays valid; `history.csv` and `summary.json` (with the error) are written.
    #[error("the simulation failed: {error} (outputs up to step {last_sample_step} are in {out})")]
    Simulation {
        /// The typed error (names the quantity, the particle and the step).
        error: crate::Error,
        /// Step of the last sample written.
        last_sample_step: u64,
        /// The output folder.
        out: PathBuf,
    },
}

impl RunError {
    fn output(path: &Path, e: std::io::Error) -> Self {
        RunError::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Run `scene` (whose exact text is `text`, read from `file`) and write every output into
/// `opts.out`: `scene.toml` (the exact scene), `series.pvd` + `frames/frame_<step>.vtp`
/// (ParaView), `frames/crack_<step>.png`, the report of [`write_report`] (`history.csv`,
/// `curve.png`, `failed.png`, `crack_<k>_<stage>.png`, `sigma_max.png`) and `summary.json`.
/// `progress` sees every sample.
///
/// Nothing is written when the scene is invalid or the folder cannot be created.
pub fn run(
    scene: &Scene,
    text: &str,
    file: &str,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunOutcome, RunError> {
    let built = super::build::build(scene)
        .map_err(|(field, message)| RunError::Scene(super::located(text, file, &field, message)))?;
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| RunError::output(out, e))?;
    let copy = out.join("scene.toml");
    write_atomic(&copy, text.as_bytes()).map_err(|e| RunError::output(&copy, e))?;
    if scene.output.vtk || scene.output.png {
        let frames = out.join("frames");
        std::fs::create_dir_all(&frames).map_err(|e| RunError::output(&frames, e))?;
    }
    let job = SceneJob {
        scene,
        built: &built,
        out,
        file,
        progress,
    };
    dispatch(scene, &built, job).map_err(|e| RunError::Scene(build_error(e)))?
}

/// Something to do with the simulation a scene dispatches to.
trait Job {
    type Output;
    fn run<F: FailureCriterion, M: KernelMask, X: Effect>(
        self,
        sim: SceneSim<F, M, X>,
    ) -> Self::Output;
}

/// Dispatch once, at start-up: the fracture coupling (with crack contact or without), then
/// viscosity, artificial stress and XSPH each in or out of the effects tuple. 7 × 2 × 2 × 2 = 56
/// monomorphised simulations; gravity is a per-particle `Option`.
fn dispatch<J: Job>(scene: &Scene, b: &Built, job: J) -> crate::Result<J::Output> {
    let contact = match &scene.effects.crack_contact {
        Some(c) => Some(CrackContact::new(c.stiffness)?),
        None => None,
    };
    let l = Levels { scene, b };
    match (b.strength, scene.failure.coupling, contact) {
        (None, _, _) => l.av(NoFailure, NoMask, (), job),
        (Some(mc), Coupling::StressDegradation, Some(c)) => l.av(mc, StressDegradation, c, job),
        (Some(mc), Coupling::StressDegradation, None) => l.av(mc, StressDegradation, (), job),
        (Some(mc), Coupling::PairMask, Some(c)) => l.av(mc, PairMask, c, job),
        (Some(mc), Coupling::PairMask, None) => l.av(mc, PairMask, (), job),
        (Some(mc), Coupling::RowMask, Some(c)) => l.av(mc, RowMask, c, job),
        (Some(mc), Coupling::RowMask, None) => l.av(mc, RowMask, (), job),
    }
}

struct Levels<'a> {
    scene: &'a Scene,
    b: &'a Built,
}

impl Levels<'_> {
    fn av<J, F, M, C>(&self, f: F, m: M, c: C, job: J) -> crate::Result<J::Output>
    where
        J: Job,
        F: FailureCriterion,
        M: KernelMask,
        C: Effect,
    {
        match &self.scene.effects.viscosity {
            Some(v) => self.stress(f, m, ArtificialViscosity::new(v.alpha, v.beta)?, c, job),
            None => self.stress(f, m, (), c, job),
        }
    }

    fn stress<J, F, M, A, C>(&self, f: F, m: M, a: A, c: C, job: J) -> crate::Result<J::Output>
    where
        J: Job,
        F: FailureCriterion,
        M: KernelMask,
        A: Effect,
        C: Effect,
    {
        match &self.scene.effects.artificial_stress {
            Some(s) => self.xsph(
                f,
                m,
                a,
                ArtificialStress::new(s.epsilon, s.exponent)?,
                c,
                job,
            ),
            None => self.xsph(f, m, a, (), c, job),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn xsph<J, F, M, A, S, C>(
        &self,
        f: F,
        m: M,
        a: A,
        s: S,
        c: C,
        job: J,
    ) -> crate::Result<J::Output>
    where
        J: Job,
        F: FailureCriterion,
        M: KernelMask,
        A: Effect,
        S: Effect,
        C: Effect,
    {
        let g = self.b.gravity;
        match &self.scene.effects.xsph {
            Some(x) => self.build(f, m, (a, s, c, Xsph::new(x.epsilon)?, g), job),
            None => self.build(f, m, (a, s, c, (), g), job),
        }
    }

    fn build<J, F, M, X>(&self, f: F, m: M, x: X, job: J) -> crate::Result<J::Output>
    where
        J: Job,
        F: FailureCriterion,
        M: KernelMask,
        X: Effect,
    {
        let b = self.b;
        let mut builder = Simulation::builder(b.specimen.clone())
            .material(Material::new(b.eos, b.rock.shear_modulus(), f)?)
            .mask(m)
            .smoothing_ratio(b.h_over_dx)
            .time_step(b.time_step)
            .gradient_correction(self.scene.effects.gradient_correction);
        for w in &b.walls {
            builder = builder.wall(w.clone());
        }
        Ok(job.run(builder.effects(x).build()?))
    }
}

/// A library error while building a validated scene's simulation (should not happen: the
/// scene checks come first), as a scene error.
fn build_error(e: crate::Error) -> SceneError {
    SceneError::unlocated("(scene)", e.to_string())
}

/// Build the simulation a scene runs with and hand it to `f` behind [`SceneStepper`] (for tests
/// and benches that step exactly what `iksph run` steps).
pub fn with_simulation<R>(
    scene: &Scene,
    f: impl FnOnce(&mut dyn SceneStepper) -> R,
) -> Result<R, SceneError> {
    let built = scene.build()?;
    struct Hand<G>(G);
    impl<R, G: FnOnce(&mut dyn SceneStepper) -> R> Job for Hand<G> {
        type Output = R;
        fn run<F: FailureCriterion, M: KernelMask, X: Effect>(
            self,
            mut sim: SceneSim<F, M, X>,
        ) -> R {
            (self.0)(&mut sim)
        }
    }
    dispatch(scene, &built, Hand(f)).map_err(build_error)
}

/// A scene's simulation behind `dyn` (one call per step is fine): step it and read it.
pub trait SceneStepper {
    /// Advance `n` steps.
    fn run_steps(&mut self, n: u64) -> crate::Result<()>;
    /// Particles.
    fn len(&self) -> usize;
    /// `true` without particles (never).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// [`Simulation::state_digest`].
    fn state_digest(&self) -> u64;
}

impl<F: FailureCriterion, M: KernelMask, X: Effect> SceneStepper for SceneSim<F, M, X> {
    fn run_steps(&mut self, n: u64) -> crate::Result<()> {
        Simulation::run_steps(self, n)
    }
    fn len(&self) -> usize {
        Simulation::len(self)
    }
    fn state_digest(&self) -> u64 {
        Simulation::state_digest(self)
    }
}

struct SceneJob<'a> {
    scene: &'a Scene,
    built: &'a Built,
    out: &'a Path,
    file: &'a str,
    progress: &'a mut dyn FnMut(&Progress),
}

impl Job for SceneJob<'_> {
    type Output = Result<RunOutcome, RunError>;
    fn run<F: FailureCriterion, M: KernelMask, X: Effect>(
        self,
        mut sim: SceneSim<F, M, X>,
    ) -> Self::Output {
        let SceneJob {
            scene,
            built,
            out,
            file,
            progress,
        } = self;
        let clock = std::time::Instant::now();
        let size = built.size;
        let curve = built.curve;
        let lambda = scene
            .gravity
            .as_ref()
            .and_then(|g| g.overload_rate_per_s)
            .unwrap_or(0.0);
        let measure = move |s: &SceneSim<F, M, X>| -> (f64, f64) {
            let max_disp = || {
                s.positions()
                    .iter()
                    .zip(s.initial_positions())
                    .map(|(p, p0)| (*p - *p0).length())
                    .fold(0.0, f64::max)
            };
            match curve {
                Curve::AxialStress => {
                    let (stress, strain) =
                        crate::scenarios::axial_stress_strain(s.walls(), size.x, size.y);
                    (strain, stress)
                }
                Curve::LoadPerThickness => {
                    let (load, strain) =
                        crate::scenarios::axial_stress_strain(s.walls(), 1.0, size.x);
                    (strain, load)
                }
                Curve::OverloadDisplacement => (lambda * s.time(), max_disp()),
                Curve::TimeDisplacement => (s.time(), max_disp()),
            }
        };
        let opts = built.options;
        let frame_every = scene.output.frame_every_steps;
        let frames_dir = out.join("frames");
        let mut collection = Collection::default();
        let mut samples: Vec<Sample> = Vec::new();
        let mut io_error: Option<RunError> = None;
        let (vtk, png) = (scene.output.vtk, scene.output.png);
        let dx = built.specimen.dx();
        let view = frame_view(&built.specimen, dx);
        let mut write_frame = |sim: &SceneSim<F, M, X>, sample: &Sample| -> Result<(), RunError> {
            let step = sim.steps();
            if vtk {
                let name = format!("frame_{step:09}.vtp");
                let path = frames_dir.join(&name);
                Frame::of(sim)
                    .write(&path)
                    .map_err(|e| RunError::output(&path, e))?;
                collection
                    .frames
                    .push((sim.time(), format!("frames/{name}")));
                let pvd = out.join("series.pvd");
                collection
                    .write(&pvd)
                    .map_err(|e| RunError::output(&pvd, e))?;
            }
            if png {
                let modes = sim.failure_modes();
                let (t, s) = crate::specimens::failure_counts(modes);
                let (_, yl, _, ys) = curve.labels();
                let title = format!(
                    "{}  step {step}  {yl} {:.4}",
                    scene.name,
                    sample.stress * ys
                );
                let legend = vec![
                    (
                        crate::output::mode_colour(crate::failure::FailureMode::Intact),
                        "intact".to_string(),
                    ),
                    (
                        crate::output::mode_colour(crate::failure::FailureMode::Tensile),
                        format!("tensile ({t})"),
                    ),
                    (
                        crate::output::mode_colour(crate::failure::FailureMode::Shear),
                        format!("shear ({s})"),
                    ),
                ];
                let img =
                    crate::output::particle_map(sim.positions(), &view, &title, &legend, |i| {
                        crate::output::mode_colour(
                            modes.map_or(crate::failure::FailureMode::Intact, |m| m[i]),
                        )
                    });
                let path = frames_dir.join(format!("crack_{step:09}.png"));
                img.save(&path).map_err(|e| RunError::output(&path, e))?;
            }
            Ok(())
        };
        let limits = (opts.max_steps as f64, opts.max_time, opts.max_strain);
        let result = run_loading_with(&mut sim, &opts, measure, |sample, sim| {
            samples.push(*sample);
            let fraction = [
                sample.step as f64 / limits.0,
                sample.time / limits.1,
                sample.strain / limits.2,
            ]
            .into_iter()
            .filter(|f| f.is_finite())
            .fold(0.0, f64::max)
            .clamp(0.0, 1.0);
            progress(&Progress {
                sample: *sample,
                fraction,
                elapsed: clock.elapsed().as_secs_f64(),
            });
            if frame_every > 0 && sample.step % frame_every == 0 {
                if let Err(e) = write_frame(sim, sample) {
                    io_error = Some(e);
                    return false;
                }
            }
            true
        });
        if let Some(e) = io_error {
            return Err(e);
        }
        let (xl, yl, xs, ys) = curve.labels();
        let labels = CurveLabels {
            x: xl,
            y: yl,
            x_scale: xs,
            y_scale: ys,
        };
        let threads = rayon::current_num_threads();
        let mut extra = serde_json::Map::new();
        extra.insert("scene".into(), file.into());
        extra.insert("curve".into(), format!("{curve:?}").into());
        extra.insert("threads".into(), threads.into());
        extra.insert("simulated_time_s".into(), sim.time().into());
        extra.insert(
            "state_digest".into(),
            format!("{:016x}", sim.state_digest()).into(),
        );
        match result {
            Ok(record) => {
                let last = record.samples.last().copied().unwrap_or_default();
                if frame_every > 0 && last.step % frame_every != 0 {
                    write_frame(&sim, &last)?;
                }
                let mut files = write_report(out, &scene.name, &record, dx, labels, extra)
                    .map_err(|e| RunError::output(out, e))?;
                files.push(out.join("scene.toml"));
                if vtk {
                    files.push(out.join("series.pvd"));
                }
                Ok(RunOutcome {
                    particles: sim.len(),
                    state_digest: sim.state_digest(),
                    record,
                    files,
                })
            }
            Err(error) => {
                // Keep what was recorded: the history and a summary that says what went wrong.
                let peak = samples
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.stress.total_cmp(&b.1.stress))
                    .map_or(0, |p| p.0);
                let record = Record {
                    peak,
                    particles: sim.len(),
                    steps: sim.steps(),
                    wall_seconds: clock.elapsed().as_secs_f64(),
                    samples,
                    ..Record::default()
                };
                extra.insert("error".into(), error.to_string().into());
                write_report(out, &scene.name, &record, dx, labels, extra)
                    .map_err(|e| RunError::output(out, e))?;
                Err(RunError::Simulation {
                    error,
                    last_sample_step: record.samples.last().map_or(0, |s| s.step),
                    out: out.to_path_buf(),
                })
            }
        }
    }
}

/// The picture window of a specimen (its bounds plus two spacings of margin).
fn frame_view(s: &crate::Specimen, dx: f64) -> crate::output::MapView {
    let (lo, hi) = s.bounds();
    let margin = crate::Vector::splat(2.0 * dx + 0.02 * (hi - lo).max_element());
    crate::output::MapView {
        lo: lo - margin,
        hi: hi + margin,
        width_px: if hi.x - lo.x > hi.y - lo.y { 900 } else { 500 },
        dx,
    }
}
