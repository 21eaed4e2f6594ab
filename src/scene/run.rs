//! Running a scene: one dispatch to the monomorphised simulation, the loading run, and every
//! output file.

use super::build::{Built, Curve, SceneEos};
use super::{Coupling, Scene, SceneError};
use crate::checkpoint::{CheckpointError, Decoder, Encoder, Persist};
use crate::effects::{ArtificialStress, ArtificialViscosity, CrackContact, Effect, Xsph};
use crate::failure::{FailureCriterion, NoFailure};
use crate::kernel::CubicSpline;
use crate::mask::{KernelMask, NoMask, PairMask, RowMask, StressDegradation};
use crate::material::Material;
use crate::neighbour::CellList;
use crate::output::write_atomic;
use crate::simulation::Simulation;
use crate::specimens::{CurveLabels, Loading, Record, Sample, write_report};
use crate::vtk::{Collection, Frame};
use std::path::{Path, PathBuf};

/// The simulation type of a scene: everything but the failure criterion, the coupling and the
/// effects tuple is fixed.
pub type SceneSim<F, M, X> = Simulation<CubicSpline, SceneEos, F, CellList, M, X>;

/// The checkpoint file in a run's output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// How to run a scene.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output folder (created).
    pub out: PathBuf,
    /// Continue the run whose outputs are in `out` from its `checkpoint.bin` (from step 0 when
    /// it was stopped before its first checkpoint). The scene must be the copy in
    /// `out/scene.toml`.
    pub resume: bool,
    /// A point at which the run calls `on_pause` (a testing aid for crash safety: the `iksph`
    /// command waits there to be killed; see docs/reliability.md).
    pub pause: Option<Pause>,
    /// Called at `pause` with a description of the point.
    pub on_pause: fn(&str),
}

impl RunOptions {
    /// A fresh run into `out`.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            resume: false,
            pause: None,
            on_pause: |_| {},
        }
    }
}

/// Where a run pauses for a crash test ([`RunOptions::pause`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Pause {
    /// After the first sample at or beyond this step, once its frames and any checkpoint of
    /// that sample are written (`after-step:N`).
    AfterStep(u64),
    /// Half-way through writing this process's k-th checkpoint, k ≥ 1 (`in-checkpoint:K`).
    InCheckpoint(u64),
}

impl std::str::FromStr for Pause {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not after-step:N or in-checkpoint:K");
        let (kind, n) = s.split_once(':').ok_or_else(bad)?;
        let n: u64 = n.parse().map_err(|_| bad())?;
        match kind {
            "after-step" => Ok(Pause::AfterStep(n)),
            "in-checkpoint" if n >= 1 => Ok(Pause::InCheckpoint(n)),
            _ => Err(bad()),
        }
    }
}

/// Progress of a run, passed to the caller after every sample.
#[derive(Copy, Clone, Debug)]
pub struct Progress {
    /// The sample just taken.
    pub sample: Sample,
    /// Fraction of the run done by the nearest limit (steps, time or curve x), in \[0, 1\].
    pub fraction: f64,
    /// Wall-clock seconds since the start (of this process).
    pub elapsed: f64,
    /// Steps done when this process started (non-zero after a resume).
    pub start_step: u64,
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
    /// The step this process continued from (`Some` after a resume from a checkpoint).
    pub resumed_from: Option<u64>,
    /// Checkpoints this process wrote.
    pub checkpoints: u64,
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
    /// The checkpoint to resume from is unusable (nothing was written or changed).
    #[error("cannot resume: {0}; nothing was written")]
    Checkpoint(#[from] CheckpointError),
    /// `--resume` on a folder whose run has finished (it has a `summary.json` and no
    /// checkpoint).
    #[error("{out} holds a finished run (summary.json, no checkpoint): nothing to resume")]
    Finished {
        /// The output folder.
        out: PathBuf,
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
/// `curve.png`, `failed.png`, `crack_<k>_<stage>.png`, `sigma_max.png`) and `summary.json`;
/// `checkpoint.bin` while it runs, by the scene's checkpoint schedule (removed at the end).
/// `progress` sees every sample.
///
/// With `opts.resume` the run continues from `opts.out/checkpoint.bin`, and every output is
/// bitwise what the uninterrupted run writes, but for the wall-clock fields of
/// `summary.json` (docs/reliability.md).
///
/// Nothing is written when the scene is invalid, the folder cannot be created, or the
/// checkpoint to resume from is unusable.
pub fn run(
    scene: &Scene,
    text: &str,
    file: &str,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunOutcome, RunError> {
    let built = super::build::build(scene, super::available_memory())
        .map_err(|(field, message)| RunError::Scene(super::located(text, file, &field, message)))?;
    let out = &opts.out;
    let ck = out.join(CHECKPOINT_FILE);
    let resume = if !opts.resume {
        None
    } else if ck.exists() {
        Some(crate::checkpoint::read(&ck)?)
    } else if out.join("summary.json").exists() {
        return Err(RunError::Finished { out: out.clone() });
    } else {
        None
    };
    let job = SceneJob {
        scene,
        built: &built,
        text,
        file,
        opts,
        resume,
        progress,
    };
    dispatch(scene, &built, job).map_err(|e| RunError::Scene(build_error(e)))?
}

/// The first part of every scene checkpoint: which build, which scene, how many particles.
fn put_identity(e: &mut Encoder, text: &str, particles: usize) {
    e.put(&env!("CARGO_PKG_VERSION").to_string())
        .put(&crate::checkpoint::digest(text.as_bytes()))
        .put(&particles);
}

fn check_identity(d: &mut Decoder, text: &str, particles: usize) -> Result<(), CheckpointError> {
    let version: String = d.get()?;
    if version != env!("CARGO_PKG_VERSION") {
        return Err(CheckpointError::mismatch(
            "iksph version",
            env!("CARGO_PKG_VERSION"),
            version,
        ));
    }
    let scene: u64 = d.get()?;
    let here = crate::checkpoint::digest(text.as_bytes());
    if scene != here {
        return Err(CheckpointError::mismatch(
            "scene digest (FNV-1a of scene.toml)",
            format!("{here:016x}"),
            format!("{scene:016x}"),
        ));
    }
    let n: usize = d.get()?;
    if n != particles {
        return Err(CheckpointError::mismatch("particle count", particles, n));
    }
    Ok(())
}

/// Remove the temporary files a killed run may have left in `dir` (ours only: `.NAME.tmpPID`
/// of [`write_atomic`] and `.NAME.partial` of [`crate::checkpoint::write`]).
fn remove_partials(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && (name.contains(".tmp") || name.ends_with(".partial")) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Something to do with the simulation a scene dispatches to.
trait Job {
    type Output;
    fn run<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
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
        F: FailureCriterion<History: Persist>,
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
        F: FailureCriterion<History: Persist>,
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
        F: FailureCriterion<History: Persist>,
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
        F: FailureCriterion<History: Persist>,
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
        fn run<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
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

impl<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect> SceneStepper
    for SceneSim<F, M, X>
{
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
    text: &'a str,
    file: &'a str,
    opts: &'a RunOptions,
    /// The checked checkpoint payload to resume from.
    resume: Option<Vec<u8>>,
    progress: &'a mut dyn FnMut(&Progress),
}

/// What a run carries besides the simulation, and a checkpoint saves with it.
struct Carry {
    loading: Loading,
    /// ParaView frames written so far.
    frames: Collection,
    /// Wall-clock seconds of the earlier processes of this run.
    earlier_seconds: f64,
    /// Steps at which the run was resumed.
    resumes: Vec<u64>,
    /// The scene file the run was started from (named in the summary).
    scene_file: String,
}

/// Frame writing: VTK files with their `.pvd` collection, and crack-map PNGs.
struct Frames<'a> {
    scene: &'a Scene,
    out: &'a Path,
    curve: Curve,
    view: crate::output::MapView,
}

impl Frames<'_> {
    fn write<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
        &self,
        sim: &SceneSim<F, M, X>,
        sample: &Sample,
        collection: &mut Collection,
    ) -> Result<(), RunError> {
        let step = sim.steps();
        let frames_dir = self.out.join("frames");
        if self.scene.output.vtk {
            let name = format!("frame_{step:09}.vtp");
            let path = frames_dir.join(&name);
            Frame::of(sim)
                .write(&path)
                .map_err(|e| RunError::output(&path, e))?;
            collection
                .frames
                .push((sim.time(), format!("frames/{name}")));
            let pvd = self.out.join("series.pvd");
            collection
                .write(&pvd)
                .map_err(|e| RunError::output(&pvd, e))?;
        }
        if self.scene.output.png {
            use crate::failure::FailureMode;
            use crate::output::mode_colour;
            let modes = sim.failure_modes();
            let (t, s) = crate::specimens::failure_counts(modes);
            let (_, yl, _, ys) = self.curve.labels();
            let title = format!(
                "{}  step {step}  {yl} {:.4}",
                self.scene.name,
                sample.stress * ys
            );
            let legend = vec![
                (mode_colour(FailureMode::Intact), "intact".to_string()),
                (mode_colour(FailureMode::Tensile), format!("tensile ({t})")),
                (mode_colour(FailureMode::Shear), format!("shear ({s})")),
            ];
            let img =
                crate::output::particle_map(sim.positions(), &self.view, &title, &legend, |i| {
                    mode_colour(modes.map_or(FailureMode::Intact, |m| m[i]))
                });
            let path = frames_dir.join(format!("crack_{step:09}.png"));
            img.save(&path).map_err(|e| RunError::output(&path, e))?;
        }
        Ok(())
    }
}

impl SceneJob<'_> {
    /// Restore the simulation and the run from the checked checkpoint payload, or start
    /// afresh (creating the folder, copying the scene, removing what an earlier run left).
    /// Nothing is written before a resume has decoded completely.
    fn start<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
        &mut self,
        sim: &mut SceneSim<F, M, X>,
    ) -> Result<Carry, RunError> {
        let out = &self.opts.out;
        let ck = out.join(CHECKPOINT_FILE);
        let carry = match self.resume.take() {
            Some(payload) => {
                let at = |e: CheckpointError| RunError::Checkpoint(e.at(&ck));
                let mut d = Decoder::new(&payload);
                check_identity(&mut d, self.text, sim.len()).map_err(at)?;
                let loading: Loading = d.get().map_err(at)?;
                let frames = Collection {
                    frames: d.get().map_err(at)?,
                };
                let earlier_seconds = d.get().map_err(at)?;
                let mut resumes: Vec<u64> = d.get().map_err(at)?;
                let scene_file = d.get().map_err(at)?;
                sim.restore_state(&mut d).map_err(at)?;
                d.finish().map_err(at)?;
                let last = loading.record.samples.last().map_or(0, |s| s.step);
                if last != sim.steps() || loading.record.particles != sim.len() {
                    return Err(at(CheckpointError::mismatch(
                        "last sample step",
                        sim.steps(),
                        last,
                    )));
                }
                resumes.push(sim.steps());
                remove_partials(out);
                remove_partials(&out.join("frames"));
                Carry {
                    loading,
                    frames,
                    earlier_seconds,
                    resumes,
                    scene_file,
                }
            }
            None => {
                std::fs::create_dir_all(out).map_err(|e| RunError::output(out, e))?;
                for stale in [CHECKPOINT_FILE, "summary.json"] {
                    let p = out.join(stale);
                    match std::fs::remove_file(&p) {
                        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                            return Err(RunError::output(&p, e));
                        }
                        _ => {}
                    }
                }
                let copy = out.join("scene.toml");
                write_atomic(&copy, self.text.as_bytes())
                    .map_err(|e| RunError::output(&copy, e))?;
                Carry {
                    loading: Loading::new(sim.len()),
                    frames: Collection::default(),
                    earlier_seconds: 0.0,
                    resumes: Vec::new(),
                    scene_file: self.file.to_string(),
                }
            }
        };
        if self.scene.output.vtk || self.scene.output.png {
            let frames = out.join("frames");
            std::fs::create_dir_all(&frames).map_err(|e| RunError::output(&frames, e))?;
        }
        Ok(carry)
    }

    /// Write `checkpoint.bin` (atomically; pausing half-way when asked to).
    fn checkpoint<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
        &self,
        sim: &SceneSim<F, M, X>,
        carry: &Carry,
        seconds: f64,
        pause_halfway: bool,
    ) -> Result<(), RunError> {
        let mut e = Encoder::default();
        put_identity(&mut e, self.text, sim.len());
        e.put(&carry.loading)
            .put(&carry.frames.frames)
            .put(&seconds)
            .put(&carry.resumes)
            .put(&carry.scene_file);
        sim.save_state(&mut e);
        let path = self.opts.out.join(CHECKPOINT_FILE);
        let stop = if pause_halfway {
            crate::checkpoint::WriteStop::Halfway
        } else {
            crate::checkpoint::WriteStop::Never
        };
        let on_pause = self.opts.on_pause;
        crate::checkpoint::write(&path, e.as_bytes(), stop, || {
            on_pause(&format!(
                "half-way through writing {} at step {}",
                path.display(),
                sim.steps()
            ));
        })
        .map_err(|e| RunError::Output {
            path: path.clone(),
            message: e.to_string(),
        })
    }
}

impl Job for SceneJob<'_> {
    type Output = Result<RunOutcome, RunError>;
    fn run<F: FailureCriterion<History: Persist>, M: KernelMask, X: Effect>(
        mut self,
        mut sim: SceneSim<F, M, X>,
    ) -> Self::Output {
        let clock = std::time::Instant::now();
        let mut carry = self.start(&mut sim)?;
        let resumed_from = carry.resumes.last().copied();
        let start_step = sim.steps();
        let (scene, built, opts) = (self.scene, self.built, self.opts);
        let out = opts.out.as_path();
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
        let run_opts = built.options;
        let frame_every = scene.output.frame_every_steps;
        let dx = built.specimen.dx();
        let frames = Frames {
            scene,
            out,
            curve,
            view: frame_view(&built.specimen, dx),
        };
        let every_steps = scene.output.checkpoint_every_steps;
        let every_seconds = 60.0 * scene.output.checkpoint_every_minutes;
        let (mut last_checkpoint_step, mut last_checkpoint_time) = (sim.steps(), 0.0);
        let mut checkpoints = 0u64;
        let mut paused = false;
        let limits = (
            run_opts.max_steps as f64,
            run_opts.max_time,
            run_opts.max_strain,
        );
        let result = loop {
            let (sample, stop) = match carry.loading.sample(&mut sim, &run_opts, measure) {
                Ok(s) => s,
                Err(e) => break Err(e),
            };
            let fraction = [
                sample.step as f64 / limits.0,
                sample.time / limits.1,
                sample.strain / limits.2,
            ]
            .into_iter()
            .filter(|f| f.is_finite())
            .fold(0.0, f64::max)
            .clamp(0.0, 1.0);
            let elapsed = clock.elapsed().as_secs_f64();
            (self.progress)(&Progress {
                sample,
                fraction,
                elapsed,
                start_step,
            });
            if frame_every > 0 && sample.step % frame_every == 0 {
                frames.write(&sim, &sample, &mut carry.frames)?;
            }
            if stop {
                break Ok(());
            }
            let due = (every_steps > 0 && sim.steps() - last_checkpoint_step >= every_steps)
                || (every_seconds > 0.0 && elapsed - last_checkpoint_time >= every_seconds);
            if due {
                let halfway = opts.pause == Some(Pause::InCheckpoint(checkpoints + 1));
                self.checkpoint(&sim, &carry, carry.earlier_seconds + elapsed, halfway)?;
                checkpoints += 1;
                (last_checkpoint_step, last_checkpoint_time) = (sim.steps(), elapsed);
            }
            if let Some(Pause::AfterStep(n)) = opts.pause {
                if !paused && sample.step >= n {
                    paused = true;
                    (opts.on_pause)(&format!("after the sample at step {}", sample.step));
                }
            }
        };
        let (xl, yl, xs, ys) = curve.labels();
        let labels = CurveLabels {
            x: xl,
            y: yl,
            x_scale: xs,
            y_scale: ys,
        };
        let threads = rayon::current_num_threads();
        let mut extra = serde_json::Map::new();
        extra.insert("scene".into(), carry.scene_file.clone().into());
        extra.insert("curve".into(), format!("{curve:?}").into());
        extra.insert("threads".into(), threads.into());
        extra.insert("simulated_time_s".into(), sim.time().into());
        extra.insert(
            "state_digest".into(),
            format!("{:016x}", sim.state_digest()).into(),
        );
        extra.insert("resumed_at_steps".into(), carry.resumes.clone().into());
        let wall = carry.earlier_seconds + clock.elapsed().as_secs_f64();
        let outcome = match result {
            Ok(()) => {
                let record = carry.loading.finish(&sim, &run_opts, wall);
                let last = record.samples.last().copied().unwrap_or_default();
                if frame_every > 0 && last.step % frame_every != 0 {
                    frames.write(&sim, &last, &mut carry.frames)?;
                }
                let mut files = write_report(out, &scene.name, &record, dx, labels, extra)
                    .map_err(|e| RunError::output(out, e))?;
                files.push(out.join("scene.toml"));
                if scene.output.vtk {
                    files.push(out.join("series.pvd"));
                }
                Ok(RunOutcome {
                    particles: sim.len(),
                    state_digest: sim.state_digest(),
                    record,
                    files,
                    resumed_from,
                    checkpoints,
                })
            }
            Err(error) => {
                // Keep what was recorded: the history and a summary that says what went wrong.
                let mut record = carry.loading.record;
                record.steps = sim.steps();
                record.wall_seconds = wall;
                extra.insert("error".into(), error.to_string().into());
                write_report(out, &scene.name, &record, dx, labels, extra)
                    .map_err(|e| RunError::output(out, e))?;
                Err(RunError::Simulation {
                    error,
                    last_sample_step: record.samples.last().map_or(0, |s| s.step),
                    out: out.to_path_buf(),
                })
            }
        };
        // The run is over (its summary is written): its checkpoint is of no further use.
        let ck = out.join(CHECKPOINT_FILE);
        match std::fs::remove_file(&ck) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(RunError::output(&ck, e));
            }
            _ => {}
        }
        outcome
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
