//! What a run will be before it starts ([`Plan`], `iksph check`): particles, time step, steps,
//! memory and time; and the memory this process can get.

use super::Scene;
use super::memory::memory_estimate;
use super::validate::Built;
use crate::loading::Curve;
use crate::simulation::{MAX_COURANT, TimeStep};
use serde::Serialize;

/// What `iksph check` prints: the run before it starts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// Particles after PDSM.
    pub particles: usize,
    /// Particles PDSM deleted or flagged.
    pub pdsm_marked: usize,
    /// Fissures seeded (explicit and generated).
    pub fissures: usize,
    /// Bodies: `[specimen]` and each `[[bodies]]` entry.
    pub bodies: usize,
    /// Smoothing length h \[m\].
    pub smoothing_length_m: f64,
    /// P-wave speed √((K + 4G/3)/ρ) \[m/s\], the largest of the scene's, regions' and bodies'
    /// materials (the one that sets the time step).
    pub p_wave_speed_m_s: f64,
    /// Largest stable time step of the initial state, Courant 0.5 × h/(c_P (1 + 1.2 α)) \[s\]
    /// (α of the artificial viscosity, 0 without).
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
    /// Effects the run has.
    pub effects: Vec<&'static str>,
    /// The checkpoint schedule and size.
    pub checkpoints: String,
    /// The files the run writes.
    pub outputs: Vec<&'static str>,
    /// What looks wrong for a rock test but is not an error ([`Built::warnings`]).
    pub warnings: Vec<String>,
}

impl std::fmt::Display for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "particles        {} ({} removed or flagged by PDSM, {} fissures){}",
            self.particles,
            self.pdsm_marked,
            self.fissures,
            if self.bodies > 1 {
                format!(" in {} bodies", self.bodies)
            } else {
                String::new()
            }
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
        writeln!(f, "outputs          {}", self.outputs.join(", "))?;
        write!(
            f,
            "effects          {}",
            if self.effects.is_empty() {
                "none".to_string()
            } else {
                self.effects.join(", ")
            }
        )?;
        for w in &self.warnings {
            write!(f, "\nwarning          {w}")?;
        }
        Ok(())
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

impl Built {
    /// The plan shown by `iksph check` for `threads` threads.
    pub fn plan(&self, scene: &Scene, threads: usize) -> Plan {
        let n = self.specimen.len() - self.excavated;
        let h = self.h_over_dx * self.specimen.dx();
        let fastest = super::validate::fastest(&self.rock, &self.materials);
        let c = fastest.p_wave_speed();
        let stable = h / self.effects.signal_speed(fastest);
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
            let time = match (self.curve, platen, &self.effects.gravity) {
                (Curve::AxialStress, Some(w), _) => {
                    w.time_to_travel(0.5 * o.max_strain * self.size.y)
                }
                (Curve::LoadPerThickness, Some(w), _) => {
                    w.time_to_travel(0.5 * o.max_strain * self.size.x)
                }
                (Curve::OverloadDisplacement, _, Some(_)) if self.overload_rate > 0.0 => {
                    o.max_strain / self.overload_rate
                }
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
        let seconds = steps as f64 * n as f64 / (PARTICLE_STEPS_PER_THREAD * threads.max(1) as f64);
        let mut effects = Vec::new();
        let e = &self.effects;
        for (on, name) in [
            (e.viscosity.is_some(), "artificial viscosity"),
            (e.artificial_stress.is_some(), "artificial stress"),
            (e.crack_contact.is_some(), "crack contact"),
            (e.xsph.is_some(), "XSPH"),
            (
                e.gradient_correction || e.corrected_momentum,
                "kernel gradient correction",
            ),
            (e.corrected_momentum, "corrected momentum"),
            (e.gravity.is_some(), "gravity"),
            (e.damping.is_some(), "velocity damping"),
            (self.strength.is_some(), "Mohr–Coulomb failure"),
            (!self.crack_bands.is_empty(), "crack band"),
            (self.nonlocal_failure, "nonlocal failure check"),
            (
                self.band_onset == crate::damage::BandOnset::Checked,
                "band onset at the checked stress",
            ),
            (
                self.nonlocal_radius.is_some(),
                "nonlocal check over a fixed radius",
            ),
            (self.crack_shielding, "crack shielding"),
            (self.weibull.is_some(), "Weibull strengths"),
            (self.friction.is_some(), "residual friction"),
            (!self.excavations.is_empty(), "excavation during the run"),
        ] {
            if on {
                effects.push(name);
            }
        }
        Plan {
            particles: n,
            pdsm_marked: self.pdsm_marked,
            fissures: self.fissures.len(),
            bodies: 1 + scene.bodies.len(),
            smoothing_length_m: h,
            p_wave_speed_m_s: c,
            stable_time_step_s: MAX_COURANT * stable,
            time_step_s: dt,
            estimated_steps: steps,
            steps_from: from,
            estimated_memory_bytes: (memory_estimate(n as f64)
                + self.nonlocal_radius.map_or(0.0, |l| {
                    crate::simulation::wide_average_bytes(n as f64, l, self.specimen.dx)
                })) as u64,
            estimated_seconds: seconds,
            threads,
            curve: self.curve,
            effects,
            checkpoints: checkpoint_schedule(&scene.output, n),
            outputs: outputs(scene, self.strength.is_some()),
            warnings: self.warnings(scene, seconds, threads),
        }
    }

    /// Scene sanity warnings (`iksph check`; warnings, not errors — each of these can be
    /// meant):
    /// - platens closing faster than 1 % of the P-wave speed: an impact,
    ///   not a quasi-static test;
    /// - gravity overloaded faster than the quasi-static criterion of
    ///   [`crate::paper::Slope`], `λ W/c_P ≤ 1/40` (W the larger extent of the specimen): the
    ///   response is dynamic (the slope at Δx 0.7 m and λ = 10 /s is 67.7 % failed when it
    ///   mobilises, at 1 /s 24.8 %; docs/specimens.md);
    /// - ν ≥ 0.45: K/G = 2(1 + ν)/(3(1 − 2ν)) grows without bound, and the
    ///   time step shrinks with c_P;
    /// - an estimated run time above a day;
    /// - an opening excavated during the run in a body without an initial stress: its
    ///   support is zero, so the excavation time changes nothing.
    pub fn warnings(&self, scene: &Scene, seconds: f64, threads: usize) -> Vec<String> {
        let mut out = Vec::new();
        let c = self.rock.p_wave_speed();
        if let Some(p) = &scene.platens
            && p.speed_m_s > QUASI_STATIC_PLATEN * c
        {
            out.push(format!(
                "platens.speed_m_s = {} is {:.2} % of the P-wave speed {c:.0} m/s: an impact, \
                 not a quasi-static test (keep it below {:.0} % of c_P)",
                p.speed_m_s,
                100.0 * p.speed_m_s / c,
                100.0 * QUASI_STATIC_PLATEN
            ));
        }
        if self.overload_rate > 0.0 {
            let extent = self.specimen_extent();
            let per_transit = self.overload_rate * extent / c;
            if per_transit > 1.0 / 40.0 {
                out.push(format!(
                    "gravity.overload_rate_per_s = {} raises the overload factor by {per_transit:.3} \
                     per P-wave transit across the specimen ({extent:.1} m at {c:.0} m/s): \
                     dynamic, not quasi-static (keep it below 1/40 per transit, \
                     λ ≤ {:.3} /s)",
                    self.overload_rate,
                    c / (40.0 * extent)
                ));
            }
        }
        let nu = self.rock.poisson_ratio();
        if nu >= NEAR_INCOMPRESSIBLE {
            out.push(format!(
                "material.poisson_ratio = {nu} is close to 0.5: K/G = {:.1} and the time step \
                 shrinks with the P-wave speed",
                2.0 * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu))
            ));
        }
        if !self.excavations.is_empty() && scene.in_situ.is_none() {
            out.push(
                "an opening has excavate_at_s or relaxation_s, but the body starts without \
                 [in_situ] stress: its support is zero, so the excavation time changes nothing"
                    .to_string(),
            );
        }
        if seconds > 86_400.0 {
            out.push(format!(
                "the run is estimated to take {} on {threads} thread(s): more than a day",
                human_seconds(seconds)
            ));
        }
        out
    }

    /// The larger side of the specimen's bounding box \[m\].
    fn specimen_extent(&self) -> f64 {
        let (lo, hi) = self.specimen.bounds();
        (hi - lo).max_element()
    }
}

/// Platen speed above which `iksph check` warns, as a fraction of c_P (1 %; the specimens run
/// at 25 mm/s, 10⁻⁵ c_P; fuzzing found blow-ups from 0.6 c_P).
pub const QUASI_STATIC_PLATEN: f64 = 0.01;

/// Poisson ratio from which `iksph check` warns of near-incompressibility.
pub const NEAR_INCOMPRESSIBLE: f64 = 0.45;

/// The files a run of `scene` writes (`failure`: a failure criterion is on).
fn outputs(scene: &Scene, failure: bool) -> Vec<&'static str> {
    let o = &scene.output;
    let mut out = vec!["scene.toml", "history.csv"];
    if o.png {
        out.extend([
            "curve.png",
            "failed.png",
            "crack_<k>_<stage>.png",
            "sigma_max.png",
        ]);
        if failure {
            out.push("failure.gif");
        }
    }
    if failure {
        out.push("cracks.csv");
        out.push("crack_growth.csv");
    }
    out.push("summary.json (with cracks, tips, coalescence and thresholds when failure is on)");
    if o.frame_every_steps > 0 {
        if o.vtk {
            out.push("series.pvd + frames/frame_<step>.vtp");
        }
        if o.png {
            out.push("frames/crack_<step>.png");
        }
    }
    out
}

/// Checkpoint bytes per particle: 105 for the state (measured, benches/checkpoint.rs) and up
/// to four snapshots of 25.
const CHECKPOINT_BYTES_PER_PARTICLE: f64 = 205.0;

/// What `iksph check` says of the checkpoints.
fn checkpoint_schedule(out: &super::spec::OutputSpec, particles: usize) -> String {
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

/// Throughput per thread for the estimate (3.0 × 10⁶ particle-steps/s on 2 threads measured).
const PARTICLE_STEPS_PER_THREAD: f64 = 1.5e6;
