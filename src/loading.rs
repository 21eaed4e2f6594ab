//! Loading runs: platens on a specimen, what a run measures ([`Curve`]), the samples and records
//! it keeps, when it stops ([`LoadingOptions`]), and the state a checkpoint saves of it
//! ([`Loading`]). Works on any simulation through [`SimulationView`], whatever its plug-ins
//! (a user's own failure criterion included).
//!
//! ```
//! use iksph::loading::{self, Curve, LoadingOptions};
//! use iksph::prelude::*;
//! let rock = Elastic::new(2600.0, 17e9, 0.14)?;
//! let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.02), 1e-3)?;
//! let [bottom, top] = loading::compression_platens(&specimen, 0.02, 1e-6)?;
//! let mut sim = Simulation::builder(specimen)
//!     .material(Material::elastic(rock))
//!     .wall(bottom)
//!     .wall(top)
//!     .build()?;
//! let opts = LoadingOptions { max_steps: 200, sample_every: 50, snapshots: false, ..Default::default() };
//! let size = Vector::new(0.01, 0.02);
//! let rec = loading::run(&mut sim, &opts, &|s| Curve::AxialStress.measure(s, size, 0.0), &mut |_, _| true)?;
//! assert!(rec.samples[3].lateral_strain < 0.0); // it widens
//! assert_eq!(rec.samples.len(), 4);
//! assert!(rec.peak_sample().stress > 0.0);
//! # Ok::<(), iksph::Error>(())
//! ```

use crate::boundary::{Slip, Wall};
use crate::error::{Result, positive};
use crate::failure::FailureMode;
use crate::math::Vector;
use crate::simulation::SimulationView;
use crate::specimen::Specimen;
use serde::{Deserialize, Serialize};

/// Two frictionless rigid platens (Type II mirror walls) on the bottom and top faces of a
/// specimen, closing at a combined speed `speed` \[m/s\] (each moves at `speed/2`), with the
/// velocity ramped up over `ramp_time` \[s\]. Returns `[bottom, top]`.
///
/// The nominal axial strain is `(d_top − d_bottom)·ŷ / H` and the axial stress is
/// `reaction_top · ŷ / W` (compression-positive for both), see [`axial_stress_strain`].
pub fn compression_platens(specimen: &Specimen, speed: f64, ramp_time: f64) -> Result<[Wall; 2]> {
    let (lo, hi) = specimen.bounds();
    platens_between(lo.y, hi.y, speed, ramp_time)
}

/// The platens of [`compression_platens`] on the lines y = `bottom` and y = `top` \[m\] (e.g.
/// the faces of the box a [`Specimen::with_voronoi_areas`] set tiles, when its particles do
/// not reach them).
pub fn platens_between(bottom: f64, top: f64, speed: f64, ramp_time: f64) -> Result<[Wall; 2]> {
    positive("platen_speed", speed)?;
    positive("platen_gap", top - bottom)?;
    let (lo, hi) = (Vector::new(0.0, bottom), Vector::new(0.0, top));
    let half = 0.5 * speed;
    Ok([
        Wall::new(lo, Vector::Y, Slip::Free)
            .moving(Vector::new(0.0, half))
            .with_ramp(ramp_time)?,
        Wall::new(hi, -Vector::Y, Slip::Free)
            .moving(Vector::new(0.0, -half))
            .with_ramp(ramp_time)?,
    ])
}

/// Nominal axial (compressive-positive) stress and strain between two platens
/// `[bottom, top]` of [`compression_platens`], for a specimen of initial `width` and `height`.
/// Stress = mean of the two reactions / width \[Pa\]; strain = closure / height.
pub fn axial_stress_strain(walls: &[Wall], width: f64, height: f64) -> (f64, f64) {
    let (b, t) = (&walls[0], &walls[1]);
    let force = 0.5 * (t.reaction().y - b.reaction().y);
    let closure = b.displacement().y - t.displacement().y;
    (force / width, closure / height)
}

/// Extent of the particle centres along x \[m\] (for the lateral strain of a compressed block).
pub fn x_extent(positions: &[Vector]) -> f64 {
    let (lo, hi) = positions
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    hi - lo
}

/// Lateral strain of a specimen loaded along y, compression-positive (negative when it widens):
/// `−(w − w0)/w0` with w the x extent now and w0 initially of the particles whose initial y lies
/// in the middle half of the specimen's height (away from the platens' end effects).
pub fn lateral_strain(sim: &dyn SimulationView) -> f64 {
    let x0 = sim.initial_positions();
    let (lo, hi) = x0
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.y), b.max(p.y))
        });
    let band = |y: f64| y >= lo + 0.25 * (hi - lo) && y <= hi - 0.25 * (hi - lo);
    let extent = |x: &[Vector]| {
        let (a, b) = x
            .iter()
            .zip(x0)
            .filter(|(_, p0)| band(p0.y))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (p, _)| {
                (a.min(p.x), b.max(p.x))
            });
        b - a
    };
    let w0 = extent(x0);
    -(extent(sim.positions()) - w0) / w0
}

/// Least-squares slope of y against x over the points (x, y); NaN for fewer than two distinct x.
///
/// ```
/// let pts = [(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)];
/// assert_eq!(iksph::loading::least_squares_slope(&pts), 2.0);
/// ```
pub fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx).powi(2))
    });
    num / den
}

/// Angle \[rad\] of the principal axis of a point set from the y axis (0 = vertical), from the
/// covariance matrix; `None` for fewer than 3 points.
pub fn principal_axis_from_vertical(points: &[Vector]) -> Option<f64> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let m = points.iter().fold(Vector::ZERO, |a, &p| a + p) / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let d = *p - m;
        sxx += d.x * d.x;
        syy += d.y * d.y;
        sxy += d.x * d.y;
    }
    // Major axis angle from x.
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let from_vertical = theta - std::f64::consts::FRAC_PI_2;
    // Fold into (−π/2, π/2].
    let mut a = from_vertical;
    while a <= -std::f64::consts::FRAC_PI_2 {
        a += std::f64::consts::PI;
    }
    while a > std::f64::consts::FRAC_PI_2 {
        a -= std::f64::consts::PI;
    }
    Some(a)
}

/// What a run's curve measures: x ("strain") against y ("stress"), as [`Sample::strain`] and
/// [`Sample::stress`].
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

/// One point of a curve: its x ("strain"), y ("stress") and the specimen's lateral strain.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Point {
    /// The curve's x.
    pub strain: f64,
    /// The curve's y.
    pub stress: f64,
    /// Lateral strain (compression-positive, [`lateral_strain`]) for [`Curve::AxialStress`];
    /// NaN for the other curves.
    pub lateral_strain: f64,
}

impl Curve {
    /// The curve's point now, for a specimen of nominal `size` (width and height, or the
    /// diameter in both) and an overload rate λ \[1/s\] (for [`Curve::OverloadDisplacement`]).
    /// The first two walls must be the platens `[bottom, top]` for the platen curves.
    pub fn measure(self, sim: &dyn SimulationView, size: Vector, overload_rate: f64) -> Point {
        let max_displacement = || {
            sim.positions()
                .iter()
                .zip(sim.initial_positions())
                .map(|(p, p0)| (*p - *p0).length())
                .fold(0.0, f64::max)
        };
        let point = |strain, stress| Point {
            strain,
            stress,
            lateral_strain: f64::NAN,
        };
        match self {
            Curve::AxialStress => {
                let (stress, strain) = axial_stress_strain(sim.walls(), size.x, size.y);
                Point {
                    lateral_strain: lateral_strain(sim),
                    ..point(strain, stress)
                }
            }
            Curve::LoadPerThickness => {
                // Unit width: the "stress" is the load per thickness.
                let (load, strain) = axial_stress_strain(sim.walls(), 1.0, size.x);
                point(strain, load)
            }
            Curve::OverloadDisplacement => point(overload_rate * sim.time(), max_displacement()),
            Curve::TimeDisplacement => point(sim.time(), max_displacement()),
        }
    }
    /// Axis names and plot scales.
    pub fn labels(self) -> CurveLabels {
        let (x, y, x_scale, y_scale) = match self {
            Curve::AxialStress => ("axial strain %", "axial stress MPa", 100.0, 1e-6),
            Curve::LoadPerThickness => ("closure/D %", "load kN/m", 100.0, 1e-3),
            Curve::OverloadDisplacement => ("overload factor", "max displacement m", 1.0, 1.0),
            Curve::TimeDisplacement => ("time s", "max displacement m", 1.0, 1.0),
        };
        CurveLabels {
            x,
            y,
            x_scale,
            y_scale,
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

/// Labels of a curve's axes.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CurveLabels {
    /// x axis label.
    pub x: &'static str,
    /// y axis label.
    pub y: &'static str,
    /// Scale applied to `strain` for plotting.
    pub x_scale: f64,
    /// Scale applied to `stress` for plotting.
    pub y_scale: f64,
}

/// One sample of a loading run: the curve's point ([`Curve`]) and the state's counts and
/// energies.
///
/// Two samples are equal when every field is bit for bit the same (so the NaN
/// [`lateral_strain`](Self::lateral_strain) of a curve that has none compares equal to itself,
/// and a rerun that reproduces a record compares equal to it).
#[derive(Copy, Clone, Debug, Default, Serialize, Deserialize)]
pub struct Sample {
    /// Steps completed.
    pub step: u64,
    /// Time \[s\].
    pub time: f64,
    /// The last time step \[s\].
    pub dt: f64,
    /// The curve's x: nominal axial strain (compression-positive), closure/D, the overload
    /// factor or the time (see [`Curve`]).
    pub strain: f64,
    /// The curve's y: nominal axial stress (compression-positive) \[Pa\], the load per thickness
    /// \[N/m\] or the largest displacement \[m\] (see [`Curve`]).
    pub stress: f64,
    /// Lateral strain of a compression specimen, compression-positive ([`lateral_strain`]);
    /// NaN for the other curves.
    pub lateral_strain: f64,
    /// Particles failed in tension.
    pub tensile: usize,
    /// Particles failed in shear.
    pub shear: usize,
    /// Kinetic energy \[J/m\].
    pub kinetic_energy: f64,
    /// Elastic strain energy \[J/m\].
    pub strain_energy: f64,
    /// Energy the crack band has dissipated \[J/m\] (0 without one;
    /// [`Simulation::fracture_dissipation`](crate::Simulation::fracture_dissipation)).
    #[serde(default)]
    pub fracture_energy: f64,
}

impl PartialEq for Sample {
    fn eq(&self, o: &Self) -> bool {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        self.step == o.step
            && same(self.time, o.time)
            && same(self.dt, o.dt)
            && same(self.strain, o.strain)
            && same(self.stress, o.stress)
            && same(self.lateral_strain, o.lateral_strain)
            && self.tensile == o.tensile
            && self.shear == o.shear
            && same(self.kinetic_energy, o.kinetic_energy)
            && same(self.strain_energy, o.strain_energy)
            && same(self.fracture_energy, o.fracture_energy)
    }
}

/// A picture of the particle state at one loading stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Stage name (e.g. "first failure", "peak").
    pub label: String,
    /// Sample at the stage.
    pub sample: Sample,
    /// Positions \[m\].
    pub positions: Vec<Vector>,
    /// Failure modes.
    pub modes: Vec<FailureMode>,
    /// Maximum in-plane principal stress \[Pa\] (tension-positive).
    pub sigma_max: Vec<f64>,
    /// Energy each particle's crack band has dissipated \[J per m of thickness\]
    /// ([`Simulation::fracture_dissipation_by_particle`](crate::Simulation::fracture_dissipation_by_particle));
    /// empty without a crack band.
    pub dissipated: Vec<f64>,
}

/// The first particle to fail.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FirstFailure {
    /// Sample at which it was seen.
    pub sample: Sample,
    /// Particle index.
    pub particle: usize,
    /// Its initial position \[m\].
    pub position: [f64; 2],
    /// Its mode.
    pub mode: FailureMode,
}

/// Everything a loading run recorded.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// All samples in time order.
    pub samples: Vec<Sample>,
    /// Index of the peak sample.
    pub peak: usize,
    /// The first failure, if any.
    pub first_failure: Option<FirstFailure>,
    /// Snapshots at first failure, peak, post-peak and end.
    pub snapshots: Vec<Snapshot>,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Steps taken.
    pub steps: u64,
    /// Particles.
    pub particles: usize,
}

impl Record {
    /// The peak sample.
    pub fn peak_sample(&self) -> Sample {
        self.samples.get(self.peak).copied().unwrap_or_default()
    }
    /// Largest E_kin/E_strain up to the peak (the quasi-static check).
    pub fn max_kinetic_ratio_to_peak(&self) -> f64 {
        let peak = self.peak_sample().stress;
        self.samples
            .iter()
            .take(self.peak + 1)
            .filter(|s| s.strain_energy > 0.0 && s.stress > 0.05 * peak)
            .map(|s| s.kinetic_energy / s.strain_energy)
            .fold(0.0, f64::max)
    }
}

/// When a loading run samples and stops.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LoadingOptions {
    /// Steps between samples.
    pub sample_every: u64,
    /// Stop once the loading measure (`strain`) exceeds this.
    pub max_strain: f64,
    /// Stop once, after the peak, the stress has fallen below this fraction of the peak.
    pub stop_below: f64,
    /// Stop once the stress measure exceeds this (e.g. the slope's displacement).
    pub max_stress: f64,
    /// Take snapshots (costs a copy of the state per stage).
    pub snapshots: bool,
    /// Stop after this many steps in total.
    pub max_steps: u64,
    /// Stop once the simulated time reaches this \[s\].
    pub max_time: f64,
}

impl Default for LoadingOptions {
    fn default() -> Self {
        Self {
            sample_every: 50,
            max_strain: 4e-3,
            stop_below: 0.6,
            max_stress: f64::INFINITY,
            snapshots: true,
            max_steps: u64::MAX,
            max_time: f64::INFINITY,
        }
    }
}

/// Counts of (tensile, shear) failures.
pub fn failure_counts(modes: Option<&[FailureMode]>) -> (usize, usize) {
    modes.map_or((0, 0), |m| {
        m.iter().fold((0, 0), |(t, s), m| match m {
            FailureMode::Tensile => (t + 1, s),
            FailureMode::Shear => (t, s + 1),
            _ => (t, s),
        })
    })
}

/// Take a snapshot of `sim`.
pub fn snapshot(sim: &dyn SimulationView, label: &str, sample: Sample) -> Snapshot {
    Snapshot {
        label: label.to_string(),
        sample,
        positions: sim.positions().to_vec(),
        modes: sim
            .failure_modes()
            .map(|m| m.to_vec())
            .unwrap_or_else(|| vec![FailureMode::Intact; sim.len()]),
        sigma_max: (0..sim.len())
            .map(|i| sim.stress(i).principal().major)
            .collect(),
        dissipated: sim.fracture_dissipation_by_particle(),
    }
}

/// The point of a run's curve now ([`Curve::measure`] or your own).
pub type Measure<'a> = &'a dyn Fn(&dyn SimulationView) -> Point;

/// Run a loading test: step, sample every `opts.sample_every` steps with `measure`, track the
/// peak and the first failure, take snapshots, and stop by `opts`. `observe` sees every sample
/// and the simulation after it (progress output, frames) and returns `false` to stop the run
/// there (e.g. after an output error it keeps).
pub fn run(
    sim: &mut dyn SimulationView,
    opts: &LoadingOptions,
    measure: Measure<'_>,
    observe: &mut dyn FnMut(&Sample, &dyn SimulationView) -> bool,
) -> Result<Record> {
    let clock = std::time::Instant::now();
    let mut run = Loading::new(sim.len());
    loop {
        let (s, stop) = run.sample(sim, opts, measure)?;
        if !observe(&s, sim) || stop {
            break;
        }
    }
    Ok(run.finish(sim, opts, clock.elapsed().as_secs_f64()))
}

/// [`run`] with the curve's own measure ([`Curve::measure`] for a specimen of `size` and an
/// overload rate λ \[1/s\]) and an observer of the samples only.
pub fn run_curve(
    sim: &mut dyn SimulationView,
    opts: &LoadingOptions,
    (curve, size, overload_rate): (Curve, Vector, f64),
    observe: &mut dyn FnMut(&Sample),
) -> Result<Record> {
    run(
        sim,
        opts,
        &|s| curve.measure(s, size, overload_rate),
        &mut |s, _| {
            observe(s);
            true
        },
    )
}

/// The state of a loading run between two samples: what [`run`] keeps from one sample to the
/// next, and what a checkpoint saves of the run (with the simulation itself).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Loading {
    /// What has been recorded so far (snapshots of the peak and the end come with
    /// [`Loading::finish`]).
    pub record: Record,
    peak_snapshot: Option<Snapshot>,
    post_taken: bool,
}

impl Loading {
    /// A run that has recorded nothing yet, of a simulation of `particles` particles.
    pub fn new(particles: usize) -> Self {
        Self {
            record: Record {
                particles,
                ..Record::default()
            },
            ..Self::default()
        }
    }

    /// Step to the next sample (`opts.sample_every` steps, fewer at the step limit), record
    /// it with `measure`, track the first failure and the peak, take the snapshots `opts` asks
    /// for, and say whether a stop condition of `opts` now holds.
    pub fn sample(
        &mut self,
        sim: &mut dyn SimulationView,
        opts: &LoadingOptions,
        measure: Measure<'_>,
    ) -> Result<(Sample, bool)> {
        let left = opts.max_steps.saturating_sub(sim.steps());
        sim.run_steps(opts.sample_every.min(left))?;
        let Point {
            strain,
            stress,
            lateral_strain,
        } = measure(sim);
        let (tensile, shear) = failure_counts(sim.failure_modes());
        let s = Sample {
            step: sim.steps(),
            time: sim.time(),
            dt: sim.last_time_step(),
            strain,
            stress,
            lateral_strain,
            tensile,
            shear,
            kinetic_energy: sim.kinetic_energy(),
            strain_energy: sim.strain_energy(),
            fracture_energy: sim.fracture_dissipation(),
        };
        self.record.samples.push(s);
        if self.record.first_failure.is_none() && tensile + shear > 0 {
            self.first_failure(sim, opts, s);
        }
        let rec = &mut self.record;
        let n = rec.samples.len() - 1;
        if stress > rec.samples[rec.peak].stress {
            rec.peak = n;
            if opts.snapshots {
                self.peak_snapshot = Some(snapshot(sim, "peak", s));
            }
        }
        let peak = rec.samples[rec.peak].stress;
        let past_peak = n > rec.peak && peak > 0.0;
        if opts.snapshots && past_peak && !self.post_taken && stress < 0.85 * peak {
            rec.snapshots.push(snapshot(sim, "post-peak 85 %", s));
            self.post_taken = true;
        }
        let stop = (past_peak && stress < opts.stop_below * peak)
            || strain >= opts.max_strain
            || stress >= opts.max_stress
            || sim.steps() >= opts.max_steps
            || sim.time() >= opts.max_time;
        Ok((s, stop))
    }

    /// Record the earliest failed particle (by failure time, then index) at sample `s`.
    fn first_failure(&mut self, sim: &dyn SimulationView, opts: &LoadingOptions, s: Sample) {
        let (modes, times) = (
            sim.failure_modes().unwrap_or(&[]),
            sim.failure_times().unwrap_or(&[]),
        );
        let first = (0..modes.len())
            .filter(|&i| matches!(modes[i], FailureMode::Tensile | FailureMode::Shear))
            .min_by(|&a, &b| times[a].total_cmp(&times[b]).then(a.cmp(&b)));
        if let Some(i) = first {
            let p = sim.initial_positions()[i];
            self.record.first_failure = Some(FirstFailure {
                sample: s,
                particle: i,
                position: [p.x, p.y],
                mode: modes[i],
            });
            if opts.snapshots {
                self.record
                    .snapshots
                    .push(snapshot(sim, "first failure", s));
            }
        }
    }

    /// The finished record: the peak snapshot (the state at the highest stress of the whole
    /// run) and the end snapshot added, snapshots in time order, `wall_seconds` and the step
    /// count set.
    pub fn finish(
        self,
        sim: &dyn SimulationView,
        opts: &LoadingOptions,
        wall_seconds: f64,
    ) -> Record {
        let mut rec = self.record;
        if let Some(p) = self.peak_snapshot {
            rec.snapshots.push(p);
        }
        if opts.snapshots
            && let Some(&last) = rec.samples.last()
        {
            rec.snapshots.push(snapshot(sim, "end", last));
        }
        rec.snapshots
            .sort_by(|a, b| a.sample.time.total_cmp(&b.sample.time));
        rec.wall_seconds = wall_seconds;
        rec.steps = sim.steps();
        rec
    }

    /// Check a decoded run (from a checkpoint) for consistency: the peak is one of the samples,
    /// and every snapshot holds one value per particle. `Err` says what is wrong.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let r = &self.record;
        if r.peak >= r.samples.len().max(1) {
            return Err(format!(
                "peak sample {} of {} samples",
                r.peak,
                r.samples.len()
            ));
        }
        let n = r.particles;
        let short = r.snapshots.iter().chain(&self.peak_snapshot).find(|s| {
            s.positions.len() != n
                || s.modes.len() != n
                || s.sigma_max.len() != n
                || !(s.dissipated.is_empty() || s.dissipated.len() == n)
        });
        match short {
            Some(s) => Err(format!(
                "snapshot {:?} does not hold {n} particles",
                s.label
            )),
            None => Ok(()),
        }
    }
}
