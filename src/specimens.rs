//! The paper's specimens (IKSPH 2021, Sec. 5) and the strength references, as public builders
//! shared by the examples and the tests, plus the loading runs that record their curves.
//!
//! Paper material unless stated: ρ 2600 kg/m³, E 17 GPa, ν 0.14, Mohr–Coulomb c 5.95 MPa, φ 40°,
//! σ_t 2 MPa (slope: c 6 MPa, σ_t 0.3 MPa). All specimens use the cubic spline with h = 1.2 Δx,
//! the Mie–Grüneisen EOS with C0 = √(K/ρ0), Mohr–Coulomb with tension cut-off, the
//! Benz–Asphaug stress degradation of failed particles ([`StressDegradation`]: a failed particle
//! keeps its compressive pressure, carries no tension or shear), a light artificial viscosity, and
//! the compression-only [`CrackContact`]. Every builder also takes another coupling
//! (`build_with_mask`), e.g. the pair mask ξ_iξ_j or the paper's literal row mask ξ_i.
//!
//! **Why stress degradation by default.** With the pair mask every failed particle becomes a void
//! that carries no compression; under uniaxial compression each void puts tension of the order of
//! the applied stress above and below it (Kirsch), so failure cascades: measured on the single-flaw
//! specimen at Δx = 1.25 mm, α = β = 0.3, the whole specimen failed in tension at 2.9 MPa (peak
//! 7 MPa only as a dynamic spike); with α = β = 1 the peak was 3.6 MPa with a broad damage zone.
//! With stress degradation the same specimen grows two clean tensile wing cracks from the tips that
//! turn parallel to the load and keeps carrying load (8.6 MPa at 0.065 % strain and rising). The
//! intact UCS (24.3 vs 26.4 MPa at Δx = 2.5 mm) and the Brazilian peak agree within a few per cent
//! for both couplings (docs/specimens.md).
//!
//! **Loading rate.** The paper loads at 5 mm/s with dt = 1e-8 s (2.9 × 10⁶ steps to peak). The
//! defaults here use a CFL-limited step (Courant 0.3, ≈ 9× the paper's dt) and a platen closing
//! speed per specimen chosen so that its peak is reached after ≈ 40–50 P-wave transit times:
//! 0.75 H/s for the intact specimen (peak strain 1.47e-3), 0.25 H/s for specimen (1), 0.15 H/s
//! and 0.04 H/s for specimens (2) and (3), whose peaks come at ≈ 0.03 % strain. The run
//! reports E_kin/E_strain to show how quasi-static it stayed (PHYSICS.md F: ≳ 50 transits is
//! usually fine).

use crate::boundary::{Slip, Wall};
use crate::checkpoint::{CheckpointError, Decoder, Encoder, Persist};
use crate::effects::{ArtificialViscosity, CrackContact, Effect, Gravity};
use crate::eos::{EquationOfState, MieGruneisen};
use crate::error::Result;
use crate::failure::{FailureCriterion, FailureMode, MohrCoulomb};
use crate::fissure::{Fissure, Pdsm, PdsmReport};
use crate::kernel::{CubicSpline, Kernel};
use crate::mask::{KernelMask, StressDegradation};
use crate::material::{Elastic, Material};
use crate::math::Vector;
use crate::neighbour::{CellList, NeighbourSearch};
use crate::setup::Specimen;
use crate::simulation::Simulation;

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn paper_rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).expect("valid constants")
}

/// The paper's strength for specimens 1–3: c 5.95 MPa, φ 40°, σ_t 2 MPa (UCS 25.52 MPa).
pub fn paper_strength() -> MohrCoulomb {
    MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).expect("valid strength")
}

/// The paper's slope strength: c 6 MPa, φ 40°, σ_t 0.3 MPa.
pub fn slope_strength() -> MohrCoulomb {
    MohrCoulomb::new(6e6, 40f64.to_radians(), 0.3e6).expect("valid strength")
}

/// Effects every specimen runs with.
pub type SpecimenEffects = (ArtificialViscosity, CrackContact);

/// The fracture coupling the specimens use unless told otherwise.
pub type DefaultCoupling = StressDegradation;

/// The simulation type of the specimens (the mask can be swapped, e.g. for [`RowMask`](crate::mask::RowMask)).
pub type RockSim<M = DefaultCoupling, X = SpecimenEffects> =
    Simulation<CubicSpline, MieGruneisen, MohrCoulomb, CellList, M, X>;

/// A rectangular specimen with pre-existing fissures under uniaxial compression between two
/// frictionless rigid platens (paper specimens 1–3 and the intact UCS reference).
#[derive(Clone, Debug)]
pub struct Compression {
    /// Name used for output files.
    pub name: &'static str,
    /// Width W \[m\].
    pub width: f64,
    /// Height H \[m\].
    pub height: f64,
    /// Particle spacing Δx \[m\].
    pub dx: f64,
    /// Fissures, seeded by PDSM.
    pub fissures: Vec<Fissure>,
    /// PDSM search radius as a multiple of h (the paper: 1).
    pub pdsm_radius_over_h: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength.
    pub strength: MohrCoulomb,
    /// Platen closing speed (both platens together) \[m/s\].
    pub platen_speed: f64,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
}

/// h/Δx of every specimen.
pub const H_OVER_DX: f64 = 1.2;

impl Compression {
    fn base(name: &'static str, width: f64, height: f64, dx: f64) -> Self {
        Self {
            name,
            width,
            height,
            dx,
            fissures: Vec::new(),
            pdsm_radius_over_h: 1.0,
            rock: paper_rock(),
            strength: paper_strength(),
            platen_speed: 0.75 * height,
            viscosity: (0.3, 0.3),
        }
    }

    /// Intact 50 × 100 mm specimen: the UCS reference (Mohr–Coulomb: 25.52 MPa).
    pub fn intact(dx: f64) -> Self {
        Self::base("intact_ucs", 0.05, 0.1, dx)
    }

    /// Specimen (1), paper Fig. 4–5: 50 × 100 mm, one 15 mm flaw at 45° through the centre.
    /// Platens close at 0.25 H/s (≈ 50 transits to its peak near 0.05 % strain).
    pub fn single_flaw(dx: f64) -> Self {
        let mut s = Self::base("single_flaw", 0.05, 0.1, dx);
        s.platen_speed = 0.25 * s.height;
        s.fissures = vec![
            Fissure::centred(Vector::new(0.025, 0.05), 0.015, 45f64.to_radians()).expect("valid"),
        ];
        s
    }

    /// Specimen (2), paper Fig. 6–7 (Bobet & Einstein 1998 geometry): 76.2 × 152.4 mm, two
    /// 12.7 mm flaws at 45°, stepped: the inner tips are 12.7 mm apart on a vertical ligament
    /// (bridging angle 90°; our reconstruction, the paper gives no ligament).
    /// Platens close at 0.15 H/s (≈ 40 transits to its peak near 0.035 % strain).
    pub fn two_flaws(dx: f64) -> Self {
        let mut s = Self::base("two_flaws", 0.0762, 0.1524, dx);
        s.platen_speed = 0.15 * s.height;
        let (a, lig) = (0.0127, 0.0127);
        let d = Vector::from_angle(45f64.to_radians()) * (0.5 * a);
        let c = Vector::new(0.0381, 0.0762);
        // Inner tips at c ∓ (0, lig/2).
        let lower = c - Vector::new(0.0, 0.5 * lig) - d;
        let upper = c + Vector::new(0.0, 0.5 * lig) + d;
        s.fissures = vec![
            Fissure::centred(lower, a, 45f64.to_radians()).expect("valid"),
            Fissure::centred(upper, a, 45f64.to_radians()).expect("valid"),
        ];
        s
    }

    /// Specimen (3), paper Fig. 8–9: 150 × 300 mm, 15 flaws of L = 40 mm at 45° in an echelon
    /// array of 3 columns (transverse spacing C = 45 mm) × 5 rows (longitudinal spacing
    /// S = 40 mm), centred (PHYSICS.md C6: our reading of the figure).
    /// Platens close at 0.04 H/s (≈ 60 transits to its peak near 0.03 % strain).
    pub fn flaw_array(dx: f64) -> Self {
        let mut s = Self::base("flaw_array", 0.15, 0.3, dx);
        s.platen_speed = 0.04 * s.height;
        let (c, sp) = (0.045, 0.04);
        for row in 0..5 {
            for col in 0..3 {
                let centre = Vector::new(
                    0.075 + (col as f64 - 1.0) * c,
                    0.15 + (row as f64 - 2.0) * sp,
                );
                s.fissures
                    .push(Fissure::centred(centre, 0.04, 45f64.to_radians()).expect("valid"));
            }
        }
        s
    }

    /// One P-wave transit time H/c_P \[s\].
    pub fn transit_time(&self) -> f64 {
        self.height / self.rock.p_wave_speed()
    }

    /// The particles, after PDSM (deleting the particles within r_d = radius·h of each fissure),
    /// in Morton order ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<(Specimen, PdsmReport)> {
        let mut s =
            Specimen::rectangle(Vector::ZERO, Vector::new(self.width, self.height), self.dx)?;
        let report = if self.fissures.is_empty() {
            PdsmReport::default()
        } else {
            let r = self.pdsm_radius_over_h * H_OVER_DX * self.dx;
            s.seed_fissures(&self.fissures, &Pdsm::new(r))?
        };
        s.sort_spatially();
        Ok((s, report))
    }

    /// Build the simulation with the default coupling ([`DefaultCoupling`]).
    pub fn build(&self) -> Result<(RockSim, PdsmReport)> {
        self.build_with_mask(StressDegradation)
    }

    /// Build the simulation with another fracture coupling.
    pub fn build_with_mask<M: KernelMask>(&self, mask: M) -> Result<(RockSim<M>, PdsmReport)> {
        let (specimen, report) = self.specimen()?;
        Ok((self.build_from(specimen, mask)?, report))
    }

    /// Build the simulation of this test around a specimen you prepared yourself (for example
    /// [`Compression::specimen`] reordered, or with extra fissures), with coupling `mask`.
    pub fn build_from<M: KernelMask>(&self, specimen: Specimen, mask: M) -> Result<RockSim<M>> {
        platen_sim(
            specimen,
            self.rock,
            self.strength,
            mask,
            self.platen_speed,
            5.0 * self.transit_time(),
            self.viscosity,
        )
    }
}

/// A specimen between two frictionless rigid platens (its bottom and top faces), closing at
/// `speed` \[m/s\] after a ramp of `ramp` \[s\], with the specimens' numerics: cubic spline,
/// h = 1.2 Δx, Mie–Grüneisen, `strength`, the coupling `mask`, viscosity (α, β) and crack contact.
fn platen_sim<M: KernelMask>(
    specimen: Specimen,
    rock: Elastic,
    strength: MohrCoulomb,
    mask: M,
    speed: f64,
    ramp: f64,
    viscosity: (f64, f64),
) -> Result<RockSim<M>> {
    let [bottom, top] = crate::scenarios::compression_platens(&specimen, speed, ramp)?;
    Simulation::builder(specimen)
        .material(Material::elastic(rock).with_failure(strength))
        .mask(mask)
        .smoothing_ratio(H_OVER_DX)
        .wall(bottom)
        .wall(top)
        .effects((
            ArtificialViscosity::new(viscosity.0, viscosity.1)?,
            CrackContact::default(),
        ))
        .build()
}

/// One sample of a loading run.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Steps completed.
    pub step: u64,
    /// Time \[s\].
    pub time: f64,
    /// The last time step \[s\].
    pub dt: f64,
    /// Nominal axial strain (compression-positive) or, for the slope, the overload factor.
    pub strain: f64,
    /// Nominal axial stress (compression-positive) \[Pa\], or the load per thickness \[N/m\] for
    /// the Brazilian disc, or the largest displacement \[m\] for the slope.
    pub stress: f64,
    /// Particles failed in tension.
    pub tensile: usize,
    /// Particles failed in shear.
    pub shear: usize,
    /// Kinetic energy \[J/m\].
    pub kinetic_energy: f64,
    /// Elastic strain energy \[J/m\].
    pub strain_energy: f64,
}

/// A picture of the particle state at one loading stage.
#[derive(Clone, Debug)]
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
}

/// The first particle to fail.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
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
#[derive(Clone, Debug, Default)]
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

/// When a loading run stops.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RunOptions {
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

impl Default for RunOptions {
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
pub fn snapshot<K, E, F, N, M, X>(
    sim: &Simulation<K, E, F, N, M, X>,
    label: &str,
    sample: Sample,
) -> Snapshot
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    M: KernelMask,
    X: Effect,
{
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
    }
}

/// Run a loading test: step, sample every `opts.sample_every` steps with `measure(sim) ->
/// (strain, stress)`, track the peak and the first failure, take snapshots, and stop by `opts`.
/// `observe` sees every sample (progress output).
pub fn run_loading<K, E, F, N, M, X>(
    sim: &mut Simulation<K, E, F, N, M, X>,
    opts: &RunOptions,
    measure: impl Fn(&Simulation<K, E, F, N, M, X>) -> (f64, f64),
    mut observe: impl FnMut(&Sample),
) -> Result<Record>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    M: KernelMask,
    X: Effect,
{
    run_loading_with(sim, opts, measure, |s, _| {
        observe(s);
        true
    })
}

/// [`run_loading`] with an observer that also sees the simulation after each sample (to write
/// frames) and returns `false` to stop the run there (e.g. after an output error it keeps).
pub fn run_loading_with<K, E, F, N, M, X>(
    sim: &mut Simulation<K, E, F, N, M, X>,
    opts: &RunOptions,
    measure: impl Fn(&Simulation<K, E, F, N, M, X>) -> (f64, f64),
    mut observe: impl FnMut(&Sample, &Simulation<K, E, F, N, M, X>) -> bool,
) -> Result<Record>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    M: KernelMask,
    X: Effect,
{
    let clock = std::time::Instant::now();
    let mut run = Loading::new(sim.len());
    loop {
        let (s, stop) = run.sample(sim, opts, &measure)?;
        if !observe(&s, sim) || stop {
            break;
        }
    }
    Ok(run.finish(sim, opts, clock.elapsed().as_secs_f64()))
}

/// The state of a loading run between two samples: what [`run_loading_with`] keeps from one
/// sample to the next, and what a checkpoint saves of the run (with the simulation itself).
#[derive(Clone, Debug, Default)]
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
    /// it with `measure(sim) -> (strain, stress)`, track the first failure and the peak, take
    /// the snapshots `opts` asks for, and say whether a stop condition of `opts` now holds.
    pub fn sample<K, E, F, N, M, X>(
        &mut self,
        sim: &mut Simulation<K, E, F, N, M, X>,
        opts: &RunOptions,
        measure: impl Fn(&Simulation<K, E, F, N, M, X>) -> (f64, f64),
    ) -> Result<(Sample, bool)>
    where
        K: Kernel,
        E: EquationOfState,
        F: FailureCriterion,
        N: NeighbourSearch,
        M: KernelMask,
        X: Effect,
    {
        let rec = &mut self.record;
        let left = opts.max_steps.saturating_sub(sim.steps());
        sim.run_steps(opts.sample_every.min(left))?;
        let (strain, stress) = measure(sim);
        let (tensile, shear) = failure_counts(sim.failure_modes());
        let s = Sample {
            step: sim.steps(),
            time: sim.time(),
            dt: sim.last_time_step(),
            strain,
            stress,
            tensile,
            shear,
            kinetic_energy: sim.kinetic_energy(),
            strain_energy: sim.strain_energy(),
        };
        rec.samples.push(s);
        if rec.first_failure.is_none() && tensile + shear > 0 {
            let (modes, times) = (
                sim.failure_modes().unwrap_or(&[]),
                sim.failure_times().unwrap_or(&[]),
            );
            let first = (0..modes.len())
                .filter(|&i| matches!(modes[i], FailureMode::Tensile | FailureMode::Shear))
                .min_by(|&a, &b| times[a].total_cmp(&times[b]).then(a.cmp(&b)));
            if let Some(i) = first {
                let p = sim.initial_positions()[i];
                rec.first_failure = Some(FirstFailure {
                    sample: s,
                    particle: i,
                    position: [p.x, p.y],
                    mode: modes[i],
                });
                if opts.snapshots {
                    rec.snapshots.push(snapshot(sim, "first failure", s));
                }
            }
        }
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

    /// The finished record: the peak snapshot (the state at the highest stress of the whole
    /// run) and the end snapshot added, snapshots in time order, `wall_seconds` and the step
    /// count set.
    pub fn finish<K, E, F, N, M, X>(
        self,
        sim: &Simulation<K, E, F, N, M, X>,
        opts: &RunOptions,
        wall_seconds: f64,
    ) -> Record
    where
        K: Kernel,
        E: EquationOfState,
        F: FailureCriterion,
        N: NeighbourSearch,
        M: KernelMask,
        X: Effect,
    {
        let mut rec = self.record;
        if let Some(p) = self.peak_snapshot {
            rec.snapshots.push(p);
        }
        if opts.snapshots {
            if let Some(&last) = rec.samples.last() {
                rec.snapshots.push(snapshot(sim, "end", last));
            }
        }
        rec.snapshots
            .sort_by(|a, b| a.sample.time.total_cmp(&b.sample.time));
        rec.wall_seconds = wall_seconds;
        rec.steps = sim.steps();
        rec
    }
}

crate::checkpoint::persist_struct!(Sample {
    step: u64,
    time: f64,
    dt: f64,
    strain: f64,
    stress: f64,
    tensile: usize,
    shear: usize,
    kinetic_energy: f64,
    strain_energy: f64,
});

crate::checkpoint::persist_struct!(FirstFailure {
    sample: Sample,
    particle: usize,
    position: [f64; 2],
    mode: FailureMode,
});

crate::checkpoint::persist_struct!(Snapshot {
    label: String,
    sample: Sample,
    positions: Vec<Vector>,
    modes: Vec<FailureMode>,
    sigma_max: Vec<f64>,
});

impl Persist for Loading {
    const MIN_SIZE: usize = 8 * 6 + 1 + 1 + 1;
    fn put(&self, e: &mut Encoder) {
        let r = &self.record;
        e.put(&r.samples)
            .put(&r.peak)
            .put(&r.first_failure)
            .put(&r.snapshots)
            .put(&r.wall_seconds)
            .put(&r.steps)
            .put(&r.particles)
            .put(&self.peak_snapshot)
            .put(&self.post_taken);
    }
    fn get(d: &mut Decoder) -> std::result::Result<Self, CheckpointError> {
        let record = Record {
            samples: d.get()?,
            peak: d.get()?,
            first_failure: d.get()?,
            snapshots: d.get()?,
            wall_seconds: d.get()?,
            steps: d.get()?,
            particles: d.get()?,
        };
        if record.peak >= record.samples.len().max(1) {
            return Err(d.malformed(format!(
                "peak sample {} of {} samples",
                record.peak,
                record.samples.len()
            )));
        }
        let loading = Loading {
            record,
            peak_snapshot: d.get()?,
            post_taken: d.get()?,
        };
        let n = loading.record.particles;
        let short = loading
            .record
            .snapshots
            .iter()
            .chain(&loading.peak_snapshot)
            .find(|s| s.positions.len() != n || s.modes.len() != n || s.sigma_max.len() != n);
        if let Some(s) = short {
            return Err(d.malformed(format!(
                "snapshot {:?} does not hold {n} particles",
                s.label
            )));
        }
        Ok(loading)
    }
}

impl Compression {
    /// Run the compression test: sample (strain, stress) from the platens, stop after the peak.
    /// Works for any simulation whose first two walls are this specimen's bottom and top platens
    /// (e.g. one built with a user's own failure criterion, `examples/custom_failure.rs`).
    pub fn run<K, E, F, N, M, X>(
        &self,
        sim: &mut Simulation<K, E, F, N, M, X>,
        opts: &RunOptions,
        observe: impl FnMut(&Sample),
    ) -> Result<Record>
    where
        K: Kernel,
        E: EquationOfState,
        F: FailureCriterion,
        N: NeighbourSearch,
        M: KernelMask,
        X: Effect,
    {
        let (w, h) = (self.width, self.height);
        run_loading(
            sim,
            opts,
            |s| {
                let (stress, strain) = crate::scenarios::axial_stress_strain(s.walls(), w, h);
                (strain, stress)
            },
            observe,
        )
    }
}

/// Brazilian disc (indirect tension, PHYSICS.md C5): a disc of diameter D with two flats cut at
/// `y = ±R cos α`, so that two frictionless flat platens load it over an arc 2α (Hondros).
#[derive(Clone, Debug)]
pub struct Brazilian {
    /// Diameter D \[m\].
    pub diameter: f64,
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Loading arc 2α \[rad\].
    pub arc: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength.
    pub strength: MohrCoulomb,
    /// Platen closing speed \[m/s\].
    pub platen_speed: f64,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
}

impl Brazilian {
    /// D = 50 mm, 2α = 20°, paper rock and strength.
    pub fn new(dx: f64) -> Self {
        Self {
            diameter: 0.05,
            dx,
            arc: 20f64.to_radians(),
            rock: paper_rock(),
            strength: paper_strength(),
            platen_speed: 0.012,
            viscosity: (0.3, 0.3),
        }
    }
    /// Hondros factor for the centre tensile stress, `(sin 2α − α)/α` (0.960 at 2α = 20°).
    pub fn hondros_factor(&self) -> f64 {
        let a = 0.5 * self.arc;
        ((2.0 * a).sin() - a) / a
    }
    /// Expected peak load per thickness `σ_t π D / (2 · Hondros factor)` \[N/m\].
    pub fn expected_peak_load(&self) -> f64 {
        self.strength.tensile_strength() * std::f64::consts::PI * self.diameter
            / (2.0 * self.hondros_factor())
    }
    /// One P-wave transit across the disc \[s\].
    pub fn transit_time(&self) -> f64 {
        self.diameter / self.rock.p_wave_speed()
    }
    /// The flattened disc, in Morton order ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<Specimen> {
        let r = 0.5 * self.diameter;
        let flat = r * (0.5 * self.arc).cos();
        let mut s = Specimen::disc(Vector::ZERO, r, self.dx)?;
        s.retain(|x| x.y.abs() < flat);
        s.sort_spatially();
        Ok(s)
    }
    /// Build the simulation with the default coupling.
    pub fn build(&self) -> Result<RockSim> {
        self.build_with_mask(StressDegradation)
    }
    /// Build the simulation with another fracture coupling.
    pub fn build_with_mask<M: KernelMask>(&self, mask: M) -> Result<RockSim<M>> {
        platen_sim(
            self.specimen()?,
            self.rock,
            self.strength,
            mask,
            self.platen_speed,
            5.0 * self.transit_time(),
            self.viscosity,
        )
    }
    /// Run: `strain` = platen closure / D, `stress` = load per thickness P' \[N/m\].
    pub fn run<M: KernelMask>(
        &self,
        sim: &mut RockSim<M>,
        opts: &RunOptions,
        observe: impl FnMut(&Sample),
    ) -> Result<Record> {
        let d = self.diameter;
        run_loading(
            sim,
            opts,
            |s| {
                // Unit width: the "stress" is the load per thickness.
                let (load, strain) = crate::scenarios::axial_stress_strain(s.walls(), 1.0, d);
                (strain, load)
            },
            observe,
        )
    }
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

/// The slope's simulation type.
pub type SlopeSim = RockSim<DefaultCoupling, (ArtificialViscosity, CrackContact, Gravity)>;

/// Jointed rock slope under gravity overloading (paper Sec. 5.4; our reconstruction of the
/// geometry, PHYSICS.md E): base layer 10 m, slope height 30 m at 60°, crest and toe benches
/// 20 m (57.3 m wide); joint set J1 dipping 35° out of the face, trace 6 m, rock bridges 3 m,
/// normal spacing 5 m, rows staggered by half a period, starting 2 m behind the face; joints
/// opened by PDSM deletion (r_d = h). Bottom and sides on rollers (frictionless mirror walls; a
/// no-slip base produced spurious tensile failures along the base row at F_o ≈ 0.3, so it is not
/// used); gravity ramped from zero, `g_eff = g λ t`, so the overload factor is `F_o = λ t`.
#[derive(Clone, Debug)]
pub struct Slope {
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength (c 6 MPa, φ 40°, σ_t 0.3 MPa).
    pub strength: MohrCoulomb,
    /// Overload rate λ \[1/s\].
    pub overload_rate: f64,
    /// Joint segments.
    pub joints: Vec<Fissure>,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
}

impl Slope {
    /// Slope outline, counter-clockwise \[m\].
    pub fn outline() -> Vec<Vector> {
        let run = 30.0 / 60f64.to_radians().tan();
        vec![
            Vector::new(0.0, 0.0),
            Vector::new(40.0 + run, 0.0),
            Vector::new(40.0 + run, 40.0),
            Vector::new(20.0 + run, 40.0),
            Vector::new(20.0, 10.0),
            Vector::new(0.0, 10.0),
        ]
    }

    /// Joint set J1 clipped to the slope region behind the face.
    pub fn joint_set() -> Vec<Fissure> {
        let outline = Self::outline();
        let run = 30.0 / 60f64.to_radians().tan();
        let dip = 35f64.to_radians();
        // Direction down-dip, out of the face (towards −x).
        let t = Vector::new(-dip.cos(), -dip.sin());
        // Rows are offset up and towards the face, so that each daylights on the face.
        let n = Vector::new(t.y, -t.x);
        let (trace, bridge, spacing) = (6.0, 3.0, 5.0);
        let period = trace + bridge;
        // Face from toe (20, 10) to crest edge (20 + run, 40); joints start 2 m behind it.
        let face_dir = Vector::new(run, 30.0).normalize();
        let face_in = Vector::new(face_dir.y, -face_dir.x); // into the rock (towards +x)
        let origin = Vector::new(20.0, 10.0) + face_in * 2.0;
        let inside = |p: Vector| crate::setup::point_in_polygon(p, &outline) && p.y > 11.0;
        let behind = |p: Vector| (p - Vector::new(20.0, 10.0)).dot(face_in) > 1.9;
        let mut out = Vec::new();
        for row in 0..8 {
            let base = origin + n * (spacing * row as f64) + t * (-40.0);
            let stagger = if row % 2 == 0 { 0.0 } else { 0.5 * period };
            let mut s = stagger;
            while s < 80.0 {
                let a = base + t * s;
                let b = a + t * trace;
                if inside(a)
                    && inside(b)
                    && behind(a)
                    && behind(b)
                    && a.x.max(b.x) < 52.0
                    && a.y.max(b.y) < 39.0
                {
                    out.push(Fissure { a, b });
                }
                s += period;
            }
        }
        out
    }

    /// Default slope at spacing dx (0.35 m ≈ 11.7 k particles): overload rate 10 /s.
    pub fn new(dx: f64) -> Self {
        Self {
            dx,
            rock: paper_rock(),
            strength: slope_strength(),
            overload_rate: 10.0,
            joints: Self::joint_set(),
            viscosity: (1.0, 0.5),
        }
    }

    /// Wave transit across the width \[s\].
    pub fn transit_time(&self) -> f64 {
        Self::outline()[1].x / self.rock.p_wave_speed()
    }

    /// The particles after PDSM, in Morton order ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<(Specimen, PdsmReport)> {
        let mut s = Specimen::polygon(&Self::outline(), self.dx)?;
        let r = H_OVER_DX * self.dx;
        let rep = s.seed_fissures(&self.joints, &Pdsm::new(r))?;
        s.sort_spatially();
        Ok((s, rep))
    }

    /// Build the simulation (effects: viscosity, crack contact, ramped gravity).
    pub fn build(&self) -> Result<(SlopeSim, PdsmReport)> {
        let (s, rep) = self.specimen()?;
        let (lo, hi) = s.bounds();
        let sim = Simulation::builder(s)
            .material(Material::elastic(self.rock).with_failure(self.strength))
            .mask(StressDegradation)
            .smoothing_ratio(H_OVER_DX)
            .wall(Wall::new(lo, Vector::Y, Slip::Free))
            .wall(Wall::new(lo, Vector::X, Slip::Free))
            .wall(Wall::new(hi, -Vector::X, Slip::Free))
            .effects((
                ArtificialViscosity::new(self.viscosity.0, self.viscosity.1)?,
                CrackContact::default(),
                Gravity::ramped(Vector::new(0.0, -9.81), self.overload_rate)?,
            ))
            .build()?;
        Ok((sim, rep))
    }

    /// Run: `strain` = overload factor F_o = λ t, `stress` = the largest particle displacement
    /// \[m\] (mobilisation when it exceeds Δx).
    pub fn run(
        &self,
        sim: &mut SlopeSim,
        opts: &RunOptions,
        observe: impl FnMut(&Sample),
    ) -> Result<Record> {
        let lambda = self.overload_rate;
        run_loading(
            sim,
            opts,
            |s| {
                let disp = s
                    .positions()
                    .iter()
                    .zip(s.initial_positions())
                    .map(|(p, p0)| (*p - *p0).length())
                    .fold(0.0, f64::max);
                (lambda * s.time(), disp)
            },
            observe,
        )
    }
}

/// Labels of a report's curve.
#[derive(Copy, Clone, Debug)]
pub struct CurveLabels<'a> {
    /// x axis label.
    pub x: &'a str,
    /// y axis label.
    pub y: &'a str,
    /// Scale applied to `strain` for plotting.
    pub x_scale: f64,
    /// Scale applied to `stress` for plotting.
    pub y_scale: f64,
}

/// Write a run's pictures and tables into `dir`: `history.csv` (step, time, Δt, strain,
/// stress, failed counts by mode, kinetic and strain energy per sample), `curve.png`, `failed.png` (failed
/// counts by mode), one `crack_<k>.png` per snapshot coloured by failure mode, `sigma_max.png`
/// (maximum principal stress at the peak, like paper Fig. 11b) and `summary.json` with the given
/// extra fields. Every file is written atomically. Returns the paths written.
pub fn write_report(
    dir: &std::path::Path,
    title: &str,
    rec: &Record,
    dx: f64,
    labels: CurveLabels<'_>,
    extra: serde_json::Map<String, serde_json::Value>,
) -> std::io::Result<Vec<std::path::PathBuf>> {
    use crate::output::{
        Axis, MapView, Series, diverging, mode_colour, particle_map, plot, write_atomic, write_csv,
    };
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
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
                s.tensile as f64,
                s.shear as f64,
                s.kinetic_energy,
                s.strain_energy,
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
            "tensile",
            "shear",
            "kinetic_energy_j_per_m",
            "strain_energy_j_per_m",
        ],
        &rows,
    )?;
    written.push(p);
    let curve = Series {
        label: "IKSPH".into(),
        points: rec
            .samples
            .iter()
            .map(|s| (s.strain * labels.x_scale, s.stress * labels.y_scale))
            .collect(),
        colour: [20, 60, 200],
        markers: false,
    };
    let p = dir.join("curve.png");
    plot(
        &[curve],
        title,
        labels.x,
        labels.y,
        (Axis::Linear, Axis::Linear),
        (800, 560),
    )
    .save(&p)?;
    written.push(p);
    let counts = [
        Series {
            label: "tensile".into(),
            points: rec
                .samples
                .iter()
                .map(|s| (s.strain * labels.x_scale, s.tensile as f64))
                .collect(),
            colour: mode_colour(FailureMode::Tensile),
            markers: false,
        },
        Series {
            label: "shear".into(),
            points: rec
                .samples
                .iter()
                .map(|s| (s.strain * labels.x_scale, s.shear as f64))
                .collect(),
            colour: mode_colour(FailureMode::Shear),
            markers: false,
        },
    ];
    let p = dir.join("failed.png");
    plot(
        &counts,
        &format!("{title}: failed particles"),
        labels.x,
        "failed particles",
        (Axis::Linear, Axis::Linear),
        (800, 560),
    )
    .save(&p)?;
    written.push(p);
    // Common window over all snapshots.
    let (mut lo, mut hi) = (
        Vector::splat(f64::INFINITY),
        Vector::splat(f64::NEG_INFINITY),
    );
    for s in &rec.snapshots {
        for &q in &s.positions {
            lo = lo.min(q);
            hi = hi.max(q);
        }
    }
    lo -= Vector::splat(dx);
    hi += Vector::splat(dx);
    let width_px = if hi.x - lo.x > hi.y - lo.y { 900 } else { 500 };
    let view = MapView {
        lo,
        hi,
        width_px,
        dx,
    };
    let legend = |s: &Snapshot| {
        let (t, sh) = failure_counts(Some(&s.modes));
        vec![
            (mode_colour(FailureMode::Intact), "intact".to_string()),
            (mode_colour(FailureMode::Tensile), format!("tensile ({t})")),
            (mode_colour(FailureMode::Shear), format!("shear ({sh})")),
        ]
    };
    for (k, s) in rec.snapshots.iter().enumerate() {
        let name = format!(
            "{title}: {} (x {:.3e}, y {:.3e})",
            s.label,
            s.sample.strain * labels.x_scale,
            s.sample.stress * labels.y_scale
        );
        let img = particle_map(&s.positions, &view, &name, &legend(s), |i| {
            mode_colour(s.modes[i])
        });
        let p = dir.join(format!(
            "crack_{k}_{}.png",
            s.label.replace([' ', '%'], "_").replace("__", "_")
        ));
        img.save(&p)?;
        written.push(p);
    }
    if let Some(s) = rec
        .snapshots
        .iter()
        .find(|s| s.label == "peak")
        .or(rec.snapshots.last())
    {
        let scale = s.sigma_max.iter().map(|v| v.abs()).fold(1.0, f64::max);
        let legend = vec![
            (
                diverging(-1.0),
                format!("{:.2} MPa (compression)", -scale / 1e6),
            ),
            (diverging(0.0), "0".to_string()),
            (diverging(1.0), format!("{:.2} MPa (tension)", scale / 1e6)),
        ];
        let img = particle_map(
            &s.positions,
            &view,
            &format!("{title}: max principal stress at {}", s.label),
            &legend,
            |i| diverging(s.sigma_max[i] / scale),
        );
        let p = dir.join("sigma_max.png");
        img.save(&p)?;
        written.push(p);
    }
    let peak = rec.peak_sample();
    let mut summary = serde_json::Map::new();
    summary.insert("specimen".into(), title.into());
    summary.insert("particles".into(), rec.particles.into());
    summary.insert("peak_stress".into(), peak.stress.into());
    summary.insert("strain_at_peak".into(), peak.strain.into());
    summary.insert("tensile_failures_at_peak".into(), peak.tensile.into());
    summary.insert("shear_failures_at_peak".into(), peak.shear.into());
    let last = rec.samples.last().copied().unwrap_or_default();
    summary.insert("tensile_failures_at_end".into(), last.tensile.into());
    summary.insert("shear_failures_at_end".into(), last.shear.into());
    summary.insert(
        "max_kinetic_to_strain_energy_to_peak".into(),
        rec.max_kinetic_ratio_to_peak().into(),
    );
    summary.insert(
        "first_failure".into(),
        serde_json::to_value(rec.first_failure).unwrap_or_default(),
    );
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
    written.push(p);
    Ok(written)
}
