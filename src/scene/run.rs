//! Running a scene: the simulation of [`super::dispatch`], the loading run, checkpoints, and
//! every output file (feature `report`).

use super::frames::Frames;
use super::validate::Built;
use super::{Scene, SceneError};
use crate::checkpoint::{CheckpointError, Decoder, Encoder};
use crate::cracks::FailureMap;
use crate::files::write_atomic;
use crate::loading::Curve;
use crate::loading::{Loading, Record, Sample};
use crate::report::{Extra, Report, write_report};
use crate::simulation::SimulationView;
use crate::vtk::Collection;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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
    /// [`SimulationView::state_digest`] of the final state.
    pub state_digest: u64,
    /// Particles.
    pub particles: usize,
    /// The step this process continued from (`Some` after a resume from a checkpoint).
    pub resumed_from: Option<u64>,
    /// Checkpoints this process wrote.
    pub checkpoints: u64,
    /// The final failure map (reference positions, modes, failure times), for analyses of
    /// one's own ([`crate::cracks::connects`], [`crate::paper::Slope::observations`]); `None`
    /// without a failure criterion.
    pub failures: Option<crate::cracks::FailureState>,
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
    pub(super) fn output(path: &Path, e: std::io::Error) -> Self {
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
    let located =
        |(field, message): (String, String)| super::locate::located(text, file, &field, message);
    let built = super::validate::build(scene, super::available_memory()).map_err(located)?;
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
    let mut sim = super::dispatch::simulation(&built)
        .map_err(|e| located(super::checks::lib("specimen")(e)))?;
    let mut job = Job {
        scene,
        built: &built,
        text,
        file,
        opts,
        progress,
        clock: std::time::Instant::now(),
    };
    let carry = job.start(sim.as_mut(), resume)?;
    job.run(sim.as_mut(), carry)
}

/// What a run carries besides the simulation, and a checkpoint saves with it (field by field,
/// in this order).
#[derive(Clone, Debug)]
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

/// The first part of every scene checkpoint: which build, which scene, how many particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Identity {
    version: String,
    scene_digest: u64,
    particles: usize,
}

impl Identity {
    fn of(text: &str, particles: usize) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            scene_digest: crate::checkpoint::digest(text.as_bytes()),
            particles,
        }
    }
    /// A [`CheckpointError::Mismatch`] naming the first field in which `found` differs.
    fn check(&self, found: &Identity) -> Result<(), CheckpointError> {
        if found.version != self.version {
            return Err(CheckpointError::mismatch(
                "iksph version",
                &self.version,
                &found.version,
            ));
        }
        if found.scene_digest != self.scene_digest {
            return Err(CheckpointError::mismatch(
                "scene digest (FNV-1a of scene.toml)",
                format!("{:016x}", self.scene_digest),
                format!("{:016x}", found.scene_digest),
            ));
        }
        if found.particles != self.particles {
            return Err(CheckpointError::mismatch(
                "particle count",
                self.particles,
                found.particles,
            ));
        }
        Ok(())
    }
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

/// Remove `path` if it exists.
fn remove_if_there(path: &Path) -> Result<(), RunError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(RunError::output(path, e)),
        _ => Ok(()),
    }
}

/// One run of a scene.
struct Job<'a> {
    scene: &'a Scene,
    built: &'a Built,
    text: &'a str,
    file: &'a str,
    opts: &'a RunOptions,
    progress: &'a mut dyn FnMut(&Progress),
    clock: std::time::Instant,
}

impl Job<'_> {
    /// Restore the simulation and the run from the checked checkpoint payload, or start
    /// afresh (creating the folder, copying the scene, removing what an earlier run left).
    /// Nothing is written before a resume has decoded completely.
    fn start(
        &mut self,
        sim: &mut dyn SimulationView,
        resume: Option<Vec<u8>>,
    ) -> Result<Carry, RunError> {
        let out = &self.opts.out;
        let carry = match resume {
            Some(payload) => {
                let ck = out.join(CHECKPOINT_FILE);
                let carry = restore(self.text, sim, &payload)
                    .map_err(|e| RunError::Checkpoint(e.at(&ck)))?;
                remove_partials(out);
                remove_partials(&out.join("frames"));
                carry
            }
            None => {
                std::fs::create_dir_all(out).map_err(|e| RunError::output(out, e))?;
                remove_if_there(&out.join(CHECKPOINT_FILE))?;
                remove_if_there(&out.join("summary.json"))?;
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
}

/// Decode the payload of a scene run's checkpoint (`checkpoint.bin` without its header and
/// checksum: [`crate::checkpoint::decode_file`]) into `sim`, a simulation of the scene whose
/// exact text is `text` (built with [`Scene::simulation`]), as `iksph run --resume` does;
/// returns the step the run continues from. Every check of a resume is made (the identity,
/// the run record's consistency, the state's health and counts); after an `Err`, do not step
/// `sim` on (it may hold part of the checkpoint). The checkpoint fuzz target calls this with
/// arbitrary bytes.
pub fn restore_checkpoint(
    text: &str,
    sim: &mut dyn SimulationView,
    payload: &[u8],
) -> Result<u64, CheckpointError> {
    restore(text, sim, payload).map(|_| sim.steps())
}

/// The run's carry and the simulation from a checkpoint payload.
fn restore(
    text: &str,
    sim: &mut dyn SimulationView,
    payload: &[u8],
) -> Result<Carry, CheckpointError> {
    let mut d = Decoder::new(payload);
    let identity: Identity = d.get()?;
    Identity::of(text, sim.len()).check(&identity)?;
    let loading: Loading = d.get()?;
    loading.validate().map_err(|what| d.malformed(what))?;
    let mut carry = Carry {
        loading,
        frames: Collection { frames: d.get()? },
        earlier_seconds: d.get()?,
        resumes: d.get()?,
        scene_file: d.get()?,
    };
    sim.restore_state(&mut d)?;
    d.finish()?;
    let last = carry.loading.record.samples.last().map_or(0, |s| s.step);
    if last != sim.steps() || carry.loading.record.particles != sim.len() {
        return Err(CheckpointError::mismatch(
            "last sample step",
            sim.steps(),
            last,
        ));
    }
    carry.resumes.push(sim.steps());
    Ok(carry)
}

impl Job<'_> {
    /// Write `checkpoint.bin` (atomically; pausing half-way when asked to).
    fn checkpoint(
        &self,
        sim: &dyn SimulationView,
        carry: &Carry,
        seconds: f64,
        pause_halfway: bool,
    ) -> Result<(), RunError> {
        let path = self.opts.out.join(CHECKPOINT_FILE);
        let fail = |e: CheckpointError| RunError::Output {
            path: path.clone(),
            message: e.to_string(),
        };
        let mut e = Encoder::default();
        e.put(&Identity::of(self.text, sim.len()))
            .and_then(|e| e.put(&carry.loading))
            .and_then(|e| e.put(&carry.frames.frames))
            .and_then(|e| e.put(&seconds))
            .and_then(|e| e.put(&carry.resumes))
            .and_then(|e| e.put(&carry.scene_file))
            .map_err(fail)?;
        sim.save_state(&mut e).map_err(fail)?;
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
        .map_err(fail)
    }

    /// Fraction of the run done by the nearest limit (steps, time or curve x).
    fn fraction(&self, s: &Sample) -> f64 {
        let o = &self.built.options;
        [
            s.step as f64 / o.max_steps as f64,
            s.time / o.max_time,
            s.strain / o.max_strain,
        ]
        .into_iter()
        .filter(|f| f.is_finite())
        .fold(0.0, f64::max)
        .clamp(0.0, 1.0)
    }

    /// Sample, write frames and checkpoints by the schedule, until a stop condition or a
    /// blow-up; then write the report.
    fn run(self, sim: &mut dyn SimulationView, mut carry: Carry) -> Result<RunOutcome, RunError> {
        let resumed_from = carry.resumes.last().copied();
        let start_step = sim.steps();
        let (scene, built) = (self.scene, self.built);
        let (size, curve, rate) = (built.size, built.curve, built.overload_rate);
        let measure = move |s: &dyn SimulationView| curve.measure(s, size, rate);
        let frames = Frames::new(scene, &self.opts.out, built);
        let frame_every = scene.output.frame_every_steps;
        let every_steps = scene.output.checkpoint_every_steps;
        let every_seconds = 60.0 * scene.output.checkpoint_every_minutes;
        let (mut last_step, mut last_time) = (sim.steps(), 0.0);
        let mut checkpoints = 0u64;
        let mut paused = false;
        let result = loop {
            let (sample, stop) = match carry.loading.sample(sim, &built.options, &measure) {
                Ok(s) => s,
                Err(e) => break Err(e),
            };
            let elapsed = self.clock.elapsed().as_secs_f64();
            let fraction = self.fraction(&sample);
            (self.progress)(&Progress {
                sample,
                fraction,
                elapsed,
                start_step,
            });
            if frame_every > 0 && sample.step % frame_every == 0 {
                frames
                    .write(sim, &sample, &mut carry.frames)
                    .map_err(|(p, e)| RunError::output(&p, e))?;
            }
            if stop {
                break Ok(());
            }
            let due = (every_steps > 0 && sim.steps() - last_step >= every_steps)
                || (every_seconds > 0.0 && elapsed - last_time >= every_seconds);
            if due {
                let halfway = self.opts.pause == Some(Pause::InCheckpoint(checkpoints + 1));
                self.checkpoint(sim, &carry, carry.earlier_seconds + elapsed, halfway)?;
                checkpoints += 1;
                (last_step, last_time) = (sim.steps(), elapsed);
            }
            if let Some(Pause::AfterStep(n)) = self.opts.pause
                && !paused
                && sample.step >= n
            {
                paused = true;
                (self.opts.on_pause)(&format!("after the sample at step {}", sample.step));
            }
        };
        let outcome = self.finish(sim, carry, result, &frames, (resumed_from, checkpoints));
        // The run is over (its summary is written): its checkpoint is of no further use.
        remove_if_there(&self.opts.out.join(CHECKPOINT_FILE))?;
        outcome
    }

    /// The report after the loop: the outcome of a finished run, or the history and a summary
    /// naming the error of a blown-up one.
    fn finish(
        &self,
        sim: &dyn SimulationView,
        mut carry: Carry,
        result: crate::Result<()>,
        frames: &Frames<'_>,
        (resumed_from, checkpoints): (Option<u64>, u64),
    ) -> Result<RunOutcome, RunError> {
        let (scene, built, out) = (self.scene, self.built, self.opts.out.as_path());
        let dx = built.specimen.dx();
        let labels = built.curve.labels();
        let mut extra = Extra::new();
        extra.insert("scene".into(), carry.scene_file.clone().into());
        extra.insert("curve".into(), format!("{:?}", built.curve).into());
        extra.insert("threads".into(), rayon::current_num_threads().into());
        extra.insert("simulated_time_s".into(), sim.time().into());
        extra.insert(
            "state_digest".into(),
            format!("{:016x}", sim.state_digest()).into(),
        );
        extra.insert("resumed_at_steps".into(), carry.resumes.clone().into());
        let wall = carry.earlier_seconds + self.clock.elapsed().as_secs_f64();
        let map = FailureMap::of(sim);
        let report = |record: &Record, extra: Extra| {
            let cracks = map.as_ref().map(|m| {
                crate::cracks::analyse(
                    m,
                    &built.fissures,
                    record,
                    &built.crack_options,
                    built.curve == Curve::AxialStress,
                )
            });
            let r = Report {
                title: &scene.name,
                record,
                dx,
                labels,
                cracks: cracks.as_ref(),
                map,
            };
            write_report(out, &r, extra).map_err(|e| RunError::output(out, e))
        };
        match result {
            Ok(()) => {
                let record = carry.loading.finish(sim, &built.options, wall);
                let last = record.samples.last().copied().unwrap_or_default();
                let frame_every = scene.output.frame_every_steps;
                if frame_every > 0 && last.step % frame_every != 0 {
                    frames
                        .write(sim, &last, &mut carry.frames)
                        .map_err(|(p, e)| RunError::output(&p, e))?;
                }
                let mut files = report(&record, extra)?;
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
                    failures: crate::cracks::FailureState::of(sim),
                })
            }
            Err(error) => {
                // Keep what was recorded: the history and a summary that says what went wrong.
                let mut record = carry.loading.record;
                record.steps = sim.steps();
                record.wall_seconds = wall;
                extra.insert("error".into(), error.to_string().into());
                report(&record, extra)?;
                Err(RunError::Simulation {
                    error,
                    last_sample_step: record.samples.last().map_or(0, |s| s.step),
                    out: out.to_path_buf(),
                })
            }
        }
    }
}
