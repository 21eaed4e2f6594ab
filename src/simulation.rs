//! The solver: [`Simulation`], its type-changing [`Builder`], and the step.
//!
//! Pass order of one step (leapfrog of PHYSICS.md A.14; see `docs/architecture.md`):
//!
//! 1. time step (fixed, or Courant-limited from the signal speeds);
//! 2. neighbour list at x^n, kernel gradients per slot (and W per slot when an effect needs it);
//! 3. **particle pass**: EOS → p_i, signal speed c_i; P_i = σ_i/ρ_i² with σ = −pI + S; effect
//!    `prepare`;
//! 4. **momentum pass**: a_i^n (stress divergence + effect pair terms + mirror ghosts), XSPH,
//!    wall reactions; effect `finish` (gravity, Type I boundaries);
//! 5. kick `v^{n+1/2} = v^{n−1/2} + ½(dt_{n−1} + dt_n) a^n`; velocity constraints;
//! 6. **energy pass** (only with the energy equation);
//! 7. **gradient pass** with v^{n+1/2}: kernel correction B_i (optional), velocity gradient L_i,
//!    continuity dρ_i/dt;
//! 8. drift: ρ to t_{n+1}, S by the objective Jaumann update; `x^{n+1} = x^n + dt (v^{n+1/2} + XSPH)`; walls move;
//! 9. failure pass (if the criterion is active): irreversible mode change;
//! 10. numerical-health check.
//!
//! This is the staggered (Störmer–Verlet) leapfrog: velocities live at half steps, positions,
//! densities and stresses at whole steps. PHYSICS.md A.14 describes the Liu & Liu variant, which
//! advances v and S together with a half-step predictor; for the undamped elastic wave system that
//! variant is an Adams–Bashforth-2-like scheme and amplifies oscillations (measured: total energy
//! ×17 in 2000 steps of a vibrating block), so it is not used (docs/architecture.md).
//!
//! Every pass is a rayon gather over particle rows: a task writes only its own rows, so the
//! result is bitwise independent of the thread count.

use crate::boundary::{Wall, WallGeometry};
use crate::checkpoint::Fnv1a;
use crate::effects::{Effect, PairAcc, PairCtx, ParticleCtx};
use crate::eos::{EquationOfState, MieGruneisen};
use crate::error::{Error, Result, in_range};
use crate::failure::{FailureCriterion, FailureInput, FailureMode, MohrCoulomb, NoFailure};
use crate::fissure::Fissure;
use crate::kernel::{CubicSpline, Kernel};
use crate::mask::{KernelMask, NoMask, PairMask, PairState};
use crate::material::Material;
use crate::math::{Matrix, Stress, Vector, outer};
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch, for_each_row_mut};
use crate::physics::jaumann_update;
use crate::setup::Specimen;
use rayon::iter::Either;
use rayon::prelude::*;

mod persist;

/// Largest accepted Courant number `dt · max_i (c_i + |v_i|)/h` of a fixed time step.
pub const MAX_COURANT: f64 = 0.5;
/// Rows per parallel task.
const CHUNK: usize = 256;
/// Below this many particles every pass runs on the calling worker thread.
pub(crate) const SERIAL_BELOW: usize = 1024;

/// How the time step is chosen.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum TimeStep {
    /// A fixed step \[s\]; refused at build if its Courant number exceeds [`MAX_COURANT`].
    Fixed(f64),
    /// Adaptive `dt = C · min_i h/(c_i + |v_i|)` each step (PHYSICS.md A.12), `0 < C ≤ MAX_COURANT`.
    Courant(f64),
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep::Courant(0.3)
    }
}

/// Builder of a [`Simulation`]. Each plug-in setter changes one type parameter; all validation
/// happens in [`Builder::build`].
#[must_use]
pub struct Builder<K, E, F, N, M, X> {
    specimen: Specimen,
    kernel: K,
    search: N,
    mask: M,
    effects: X,
    materials: Vec<Material<E, F>>,
    h_over_dx: f64,
    time_step: TimeStep,
    walls: Vec<Wall>,
    correction: bool,
    domain: Option<(Vector, Vector)>,
    skin_over_h: f64,
    clump: Option<f64>,
}

/// The IKSPH solver: a 2-D plane-strain updated-Lagrangian SPH simulation of elastic–brittle
/// solids, generic over the kernel `K`, the equation of state `E`, the failure criterion `F`,
/// the neighbour search `N`, the kernel mask `M` and the effects tuple `X`.
///
/// The defaults name the paper's method: cubic spline, Mie–Grüneisen, Mohr–Coulomb, cell list,
/// the momentum-conserving pair mask, no optional effects. Build one with
/// [`Simulation::builder`]:
///
/// ```
/// use iksph::prelude::*;
/// let rock = Elastic::new(2600.0, 17e9, 0.14)?;
/// let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.02), 1e-3)?;
/// let mut sim = Simulation::builder(specimen)
///     .material(Material::elastic(rock))
///     .effects((ArtificialViscosity::new(0.5, 0.5)?,))
///     .build()?;
/// sim.run_steps(10)?;
/// assert_eq!(sim.steps(), 10);
/// # Ok::<(), iksph::Error>(())
/// ```
pub struct Simulation<
    K = CubicSpline,
    E = MieGruneisen,
    F = MohrCoulomb,
    N = CellList,
    M = PairMask,
    X = (),
> where
    F: FailureCriterion,
    X: Effect,
{
    kernel: K,
    search: N,
    mask: M,
    effects: X,
    materials: Vec<Material<E, F>>,
    walls: Vec<Wall>,
    h: f64,
    dx: f64,
    support: f64,
    w_ref: f64,
    time_step: TimeStep,
    correction: bool,
    domain: (Vector, Vector),
    time: f64,
    step: u64,
    last_dt: f64,
    st: State,
    fr: Fracture<F::History>,
    de: Derived<X::Scratch>,
    ra: Rates,
    /// v^{n-1/2} during the energy pass (empty unless `ENERGY`).
    v_old: Vec<Vector>,
    nl: NeighbourList,
    grad: Vec<Vector>,
    wslot: Vec<f64>,
    geometry: Vec<WallGeometry>,
    /// Accumulated wall time per pass, when profiling is on.
    profile: Option<PassTimes>,
    /// Verlet skin \[m\] and the positions at the last neighbour build.
    skin: f64,
    x_build: Vec<Vector>,
    rebuilds: u64,
    /// Zero-thickness fissures, and per particle the ones within 2.5 h (CSR; empty without cuts).
    cuts: Vec<Fissure>,
    cut_offsets: Vec<u32>,
    cut_ids: Vec<u32>,
    /// Clumping limit \[m\] (monitor off when `None`).
    clump: Option<f64>,
    /// Neighbours within the support of each particle at build time.
    n0: Vec<u32>,
}

/// What [`Simulation::pair_statistics`] measures over the current neighbour pairs.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
pub struct PairStatistics {
    /// Smallest distance between two particles \[m\] (∞ without pairs).
    pub min_distance: f64,
    /// The closest pair `(i, j)`, `i < j`.
    pub closest: (usize, usize),
    /// Smallest ratio, over particles that had neighbours at build time, of the neighbours
    /// now within the kernel support to those at build time.
    pub min_neighbour_ratio: f64,
    /// The particle with that ratio.
    pub fewest: usize,
}
#[derive(Clone, Debug, Default)]
struct State {
    position: Vec<Vector>,
    velocity: Vec<Vector>,
    density: Vec<f64>,
    stress: Vec<Stress>,
    /// Empty unless an effect sets `ENERGY`.
    energy: Vec<f64>,
}

/// Failure state; all empty unless the criterion or the mask is active.
#[derive(Clone, Debug, Default)]
struct Fracture<H> {
    mode: Vec<FailureMode>,
    time: Vec<f64>,
    history: Vec<H>,
}

/// Quantities derived from the state at each rate evaluation.
#[derive(Clone, Debug, Default)]
struct Derived<S> {
    mass: Vec<f64>,
    material: Vec<u16>,
    initial_position: Vec<Vector>,
    pressure: Vec<f64>,
    signal_speed: Vec<f64>,
    velocity_gradient: Vec<Matrix>,
    /// P_i = σ_i / ρ_i² (in-plane).
    pmat: Vec<Matrix>,
    /// Empty unless an effect sets `PREPARE`.
    scratch: Vec<S>,
}

/// Time derivatives.
#[derive(Clone, Debug, Default)]
struct Rates {
    density: Vec<f64>,
    acceleration: Vec<Vector>,
    /// Empty unless `XSPH`.
    xsph: Vec<Vector>,
    /// Force on particle i from the ghosts of each wall, `n × walls` (empty without walls).
    wall_force: Vec<Vector>,
}

impl Simulation {
    /// Start building a simulation of `specimen`. The builder starts with the cubic spline,
    /// Mie–Grüneisen (type only: give a [`Material`]), no failure, the cell list, no mask and
    /// no effects.
    pub fn builder(
        specimen: Specimen,
    ) -> Builder<CubicSpline, MieGruneisen, NoFailure, CellList, NoMask, ()> {
        Builder {
            specimen,
            kernel: CubicSpline,
            search: CellList::default(),
            mask: NoMask,
            effects: (),
            materials: Vec::new(),
            h_over_dx: 1.2,
            time_step: TimeStep::default(),
            walls: Vec::new(),
            correction: false,
            domain: None,
            skin_over_h: 0.1,
            clump: None,
        }
    }
}

impl<K, E, F, N, M, X> Builder<K, E, F, N, M, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    M: KernelMask,
    X: Effect,
{
    /// Use another smoothing kernel.
    pub fn kernel<K2: Kernel>(self, kernel: K2) -> Builder<K2, E, F, N, M, X> {
        Builder {
            kernel,
            specimen: self.specimen,
            search: self.search,
            mask: self.mask,
            effects: self.effects,
            materials: self.materials,
            h_over_dx: self.h_over_dx,
            time_step: self.time_step,
            walls: self.walls,
            correction: self.correction,
            domain: self.domain,
            skin_over_h: self.skin_over_h,
            clump: self.clump,
        }
    }
    /// Use another neighbour search.
    pub fn search<N2: NeighbourSearch>(self, search: N2) -> Builder<K, E, F, N2, M, X> {
        Builder {
            search,
            specimen: self.specimen,
            kernel: self.kernel,
            mask: self.mask,
            effects: self.effects,
            materials: self.materials,
            h_over_dx: self.h_over_dx,
            time_step: self.time_step,
            walls: self.walls,
            correction: self.correction,
            domain: self.domain,
            skin_over_h: self.skin_over_h,
            clump: self.clump,
        }
    }
    /// Use another kernel mask (fracture coupling).
    pub fn mask<M2: KernelMask>(self, mask: M2) -> Builder<K, E, F, N, M2, X> {
        Builder {
            mask,
            specimen: self.specimen,
            kernel: self.kernel,
            search: self.search,
            effects: self.effects,
            materials: self.materials,
            h_over_dx: self.h_over_dx,
            time_step: self.time_step,
            walls: self.walls,
            correction: self.correction,
            domain: self.domain,
            skin_over_h: self.skin_over_h,
            clump: self.clump,
        }
    }
    /// Set the optional effects (a tuple, e.g. `(ArtificialViscosity::new(1.0, 1.0)?, Gravity::new(g)?)`).
    pub fn effects<X2: Effect>(self, effects: X2) -> Builder<K, E, F, N, M, X2> {
        Builder {
            effects,
            specimen: self.specimen,
            kernel: self.kernel,
            search: self.search,
            mask: self.mask,
            materials: self.materials,
            h_over_dx: self.h_over_dx,
            time_step: self.time_step,
            walls: self.walls,
            correction: self.correction,
            domain: self.domain,
            skin_over_h: self.skin_over_h,
            clump: self.clump,
        }
    }
    /// Use a single material (id 0) for every particle.
    pub fn material<E2: EquationOfState, F2: FailureCriterion>(
        self,
        material: Material<E2, F2>,
    ) -> Builder<K, E2, F2, N, M, X> {
        self.materials(vec![material])
    }
    /// Materials indexed by the specimen's material ids.
    pub fn materials<E2: EquationOfState, F2: FailureCriterion>(
        self,
        materials: Vec<Material<E2, F2>>,
    ) -> Builder<K, E2, F2, N, M, X> {
        Builder {
            materials,
            specimen: self.specimen,
            kernel: self.kernel,
            search: self.search,
            mask: self.mask,
            effects: self.effects,
            h_over_dx: self.h_over_dx,
            time_step: self.time_step,
            walls: self.walls,
            correction: self.correction,
            domain: self.domain,
            skin_over_h: self.skin_over_h,
            clump: self.clump,
        }
    }
    /// Smoothing length as a multiple of the particle spacing, `h = ratio · Δx`, in \[1, 2\]
    /// (default 1.2).
    pub fn smoothing_ratio(mut self, ratio: f64) -> Self {
        self.h_over_dx = ratio;
        self
    }
    /// Time-step rule (default `Courant(0.3)`).
    pub fn time_step(mut self, time_step: TimeStep) -> Self {
        self.time_step = time_step;
        self
    }
    /// Add a mirror wall or platen.
    pub fn wall(mut self, wall: Wall) -> Self {
        self.walls.push(wall);
        self
    }
    /// Kernel-gradient correction (Bonet & Lok 1999; PHYSICS.md A.13): linear velocity fields
    /// get exact gradients, also at free surfaces. Off by default.
    pub fn gradient_correction(mut self, on: bool) -> Self {
        self.correction = on;
        self
    }
    /// Clumping monitor: after every step, if two particles are closer than
    /// `min_distance_over_dx · Δx`, the step returns [`Error::Clumping`] naming them (the
    /// tensile instability pairs particles up long before values go non-finite; PHYSICS.md C4).
    /// Off by default; when on it costs one pass over the neighbour pairs per step. Must lie in
    /// (0, 1).
    pub fn clumping_limit(mut self, min_distance_over_dx: f64) -> Self {
        self.clump = Some(min_distance_over_dx);
        self
    }

    /// Verlet skin as a multiple of h (default 0.1): the neighbour list is built with radius
    /// `2h + skin` and reused until twice the largest displacement exceeds the skin; 0 rebuilds
    /// every step. Results do not depend on it beyond round-off (the order of the sums changes).
    pub fn verlet_skin(mut self, skin_over_h: f64) -> Self {
        self.skin_over_h = skin_over_h;
        self
    }
    /// Domain outside which a particle counts as a runaway (default: the specimen's bounding box
    /// enlarged by its own size on every side).
    pub fn domain(mut self, min: Vector, max: Vector) -> Self {
        self.domain = Some((min, max));
        self
    }

    /// Validate everything and build the simulation. After this, `step()` can fail only through
    /// the numerical-health check.
    pub fn build(self) -> Result<Simulation<K, E, F, N, M, X>> {
        let sp = self.specimen;
        let n = sp.len();
        if n == 0 {
            return Err(Error::EmptySpecimen);
        }
        if self.materials.is_empty() {
            return Err(Error::UnknownMaterial {
                particle: 0,
                material: sp.material[0],
                count: 0,
            });
        }
        if let Some(i) = sp
            .material
            .iter()
            .position(|&m| m as usize >= self.materials.len())
        {
            return Err(Error::UnknownMaterial {
                particle: i,
                material: sp.material[i],
                count: self.materials.len(),
            });
        }
        if n > u32::MAX as usize / 64 {
            return Err(Error::InvalidParameter {
                name: "particle_count",
                value: n as f64,
                reason: "too many particles for u32 neighbour indices",
            });
        }
        for (name, v) in [("velocity", &sp.velocity)] {
            if let Some(i) = v.iter().position(|p| !p.is_finite()) {
                return Err(Error::NonFiniteInput { name, index: i });
            }
        }
        if let Some(i) = sp.stress.iter().position(|s| !s.is_finite()) {
            return Err(Error::NonFiniteInput {
                name: "initial_stress",
                index: i,
            });
        }
        in_range(
            "smoothing_ratio",
            self.h_over_dx,
            1.0,
            2.0,
            "h/dx must be in [1, 2]",
        )?;
        let mut walls = self.walls;
        for (k, w) in walls.iter_mut().enumerate() {
            w.validate(k)?;
        }
        match self.time_step {
            TimeStep::Fixed(dt) => {
                crate::error::positive("time_step", dt)?;
            }
            TimeStep::Courant(c) => {
                in_range(
                    "courant",
                    c,
                    f64::MIN_POSITIVE,
                    MAX_COURANT,
                    "must be in (0, 0.5]",
                )?;
            }
        }
        let dx = sp.dx;
        let h = self.h_over_dx * dx;
        let domain = match self.domain {
            Some((lo, hi)) => {
                if !(lo.is_finite() && hi.is_finite() && lo.x < hi.x && lo.y < hi.y) {
                    return Err(Error::InvalidParameter {
                        name: "domain",
                        value: (hi - lo).min_element(),
                        reason: "min must be finite and below max",
                    });
                }
                (lo, hi)
            }
            None => {
                let (lo, hi) = sp.bounds();
                let size = (hi - lo).max_element().max(4.0 * h);
                (lo - Vector::splat(size), hi + Vector::splat(size))
            }
        };
        // Initial density from the initial pressure p0 = −tr σ0 / 3 (Newton on the EOS).
        let materials = self.materials;
        let mut density = Vec::with_capacity(n);
        let mut stress = Vec::with_capacity(n);
        for i in 0..n {
            let mat = &materials[sp.material[i] as usize];
            let s0 = sp.stress[i];
            let p0 = -s0.mean();
            let rho0 = mat.eos.reference_density();
            let mut rho = rho0;
            for _ in 0..50 {
                let pt = mat.eos.evaluate(rho, 0.0);
                let step = (pt.pressure - p0) / (pt.sound_speed * pt.sound_speed);
                rho -= step;
                if step.abs() <= 1e-15 * rho {
                    break;
                }
            }
            if !(rho.is_finite() && rho > 0.0) {
                return Err(Error::InvalidParameter {
                    name: "initial_stress",
                    value: p0,
                    reason: "no positive density gives this initial pressure",
                });
            }
            density.push(rho);
            stress.push(s0.deviator());
        }
        let mass: Vec<f64> = density.iter().map(|&r| r * dx * dx).collect();
        let active_fr = F::ACTIVE || M::ACTIVE || M::DEGRADES;
        let flagged = sp.mode.iter().filter(|m| m.is_failed()).count();
        if (flagged > 0 && !(M::ACTIVE || M::DEGRADES)) || (!sp.cuts.is_empty() && !M::ACTIVE) {
            return Err(Error::FractureNeedsMask {
                count: flagged + sp.cuts.len(),
            });
        }
        let (cut_offsets, cut_ids) = near_fissures(&sp.position, &sp.cuts, 2.5 * h);
        let st = State {
            position: sp.position.clone(),
            velocity: sp.velocity,
            density,
            stress,
            energy: if X::ENERGY { vec![0.0; n] } else { Vec::new() },
        };
        let fr = Fracture {
            time: if active_fr {
                sp.mode
                    .iter()
                    .map(|m| if m.is_failed() { 0.0 } else { f64::NAN })
                    .collect()
            } else {
                Vec::new()
            },
            mode: if active_fr { sp.mode } else { Vec::new() },
            history: if F::ACTIVE {
                vec![F::History::default(); n]
            } else {
                Vec::new()
            },
        };
        let de = Derived {
            mass,
            material: sp.material,
            initial_position: sp.position,
            pressure: vec![0.0; n],
            signal_speed: vec![0.0; n],
            velocity_gradient: vec![Matrix::ZERO; n],
            pmat: vec![Matrix::ZERO; n],
            scratch: if X::PREPARE {
                vec![X::Scratch::default(); n]
            } else {
                Vec::new()
            },
        };
        let ra = Rates {
            density: vec![0.0; n],
            acceleration: vec![Vector::ZERO; n],
            xsph: if X::XSPH {
                vec![Vector::ZERO; n]
            } else {
                Vec::new()
            },
            wall_force: vec![Vector::ZERO; n * walls.len()],
        };
        let mut sim = Simulation {
            kernel: self.kernel,
            search: self.search,
            mask: self.mask,
            effects: self.effects,
            materials,
            walls,
            h,
            dx,
            support: K::SUPPORT * h,
            w_ref: self.kernel.w(dx, h),
            time_step: self.time_step,
            correction: self.correction,
            domain,
            time: 0.0,
            step: 0,
            last_dt: 0.0,
            v_old: Vec::new(),
            st,
            fr,
            de,
            ra,
            nl: NeighbourList::default(),
            grad: Vec::new(),
            wslot: Vec::new(),
            geometry: Vec::new(),
            profile: None,
            skin: self.skin_over_h * h,
            x_build: Vec::new(),
            rebuilds: 0,
            cuts: sp.cuts,
            cut_offsets,
            cut_ids,
            clump: None,
            n0: Vec::new(),
        };
        if let Some(f) = self.clump {
            in_range(
                "clumping_limit",
                f,
                f64::MIN_POSITIVE,
                1.0,
                "the clumping limit is a fraction of dx in (0, 1)",
            )?;
            sim.clump = Some(f * dx);
        }
        sim.update_neighbours();
        sim.n0 = sim.neighbour_counts();
        let first = sim.pair_statistics();
        if first.min_distance < 1e-6 * dx {
            return Err(Error::CoincidentParticles {
                i: first.closest.0,
                j: first.closest.1,
                distance: first.min_distance,
            });
        }
        sim.update_signal_speed();
        if let TimeStep::Fixed(dt) = sim.time_step {
            let limit = sim.stable_time_step();
            let courant = dt / limit;
            if courant > MAX_COURANT {
                return Err(Error::TimeStepTooLarge {
                    dt,
                    limit: limit * MAX_COURANT,
                    courant,
                    max_courant: MAX_COURANT,
                });
            }
        }
        sim.check_health()?;
        Ok(sim)
    }
}

impl<K, E, F, N, M, X> Builder<K, E, F, N, M, X> {
    /// Borrow the specimen (e.g. to place walls from its bounds).
    pub fn specimen(&self) -> &Specimen {
        &self.specimen
    }
}

/// Empty-or-chunked mutable view for optional outputs: an empty array yields empty chunks.
fn chunks<T: Send>(
    v: &mut [T],
    per_row: usize,
    nchunks: usize,
) -> impl IndexedParallelIterator<Item = &mut [T]> {
    if v.is_empty() || per_row == 0 {
        Either::Left((0..nchunks).into_par_iter().map(|_| <&mut [T]>::default()))
    } else {
        Either::Right(v.par_chunks_mut(CHUNK * per_row))
    }
}

/// Wall-clock seconds spent in each pass of the step, accumulated while profiling is on
/// ([`Simulation::set_profiling`]). For "where the time goes"; compare shares within one run.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct PassTimes {
    /// Neighbour-list reuse check and rebuilds.
    pub neighbours: f64,
    /// Kernel gradients (and values) per neighbour slot.
    pub kernel: f64,
    /// Particle pass: EOS, signal speed, stress over ρ², effect `prepare`.
    pub particles: f64,
    /// Momentum pass with the effects' pair terms and mirror ghosts, wall reactions.
    pub momentum: f64,
    /// Kick, velocity constraints and the energy pass.
    pub kick_and_energy: f64,
    /// Velocity gradient, kernel correction and continuity.
    pub gradient: f64,
    /// Drift of ρ, S and x; walls.
    pub drift: f64,
    /// Failure pass.
    pub failure: f64,
    /// Numerical-health check.
    pub health: f64,
    /// Steps profiled.
    pub steps: u64,
}

impl PassTimes {
    /// Sum of all passes \[s\].
    pub fn total(&self) -> f64 {
        self.neighbours
            + self.kernel
            + self.particles
            + self.momentum
            + self.kick_and_energy
            + self.gradient
            + self.drift
            + self.failure
            + self.health
    }
}

/// Lap timer for [`PassTimes`]; does nothing (no clock reads) when profiling is off.
struct PassClock(Option<std::time::Instant>);

impl PassClock {
    fn start(on: bool) -> Self {
        Self(on.then(std::time::Instant::now))
    }
    #[inline]
    fn lap(
        &mut self,
        times: &mut Option<PassTimes>,
        field: impl FnOnce(&mut PassTimes) -> &mut f64,
    ) {
        if let (Some(t0), Some(p)) = (self.0, times.as_mut()) {
            let now = std::time::Instant::now();
            *field(p) += (now - t0).as_secs_f64();
            self.0 = Some(now);
        }
    }
}

/// Per particle, the fissures within `radius` of its position (CSR offsets, ids); empty when there
/// are no fissures.
fn near_fissures(x: &[Vector], fissures: &[Fissure], radius: f64) -> (Vec<u32>, Vec<u32>) {
    if fissures.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let mut offsets = Vec::with_capacity(x.len() + 1);
    let mut ids = Vec::new();
    offsets.push(0);
    for &p in x {
        ids.extend(
            fissures
                .iter()
                .enumerate()
                .filter(|(_, f)| f.distance(p) < radius)
                .map(|(k, _)| k as u32),
        );
        offsets.push(ids.len() as u32);
    }
    (offsets, ids)
}

/// Call `f(wall, j, x_ig, r_ig)` for every mirror ghost (of j ∈ {i} ∪ N(i)) within the support
/// of particle i.
#[inline]
fn for_each_ghost<G: FnMut(usize, usize, Vector, f64)>(
    walls: &[WallGeometry],
    x: &[Vector],
    i: usize,
    row: &[u32],
    support: f64,
    mut f: G,
) {
    let xi = x[i];
    for (w, wall) in walls.iter().enumerate() {
        let di = wall.distance(xi);
        if di >= support {
            continue;
        }
        for j in std::iter::once(i).chain(row.iter().map(|&j| j as usize)) {
            let dj = wall.distance(x[j]);
            if dj >= support {
                continue;
            }
            let xg = x[j] - wall.normal * (2.0 * dj);
            let x_ig = xi - xg;
            let r2 = x_ig.length_squared();
            if r2 < support * support {
                f(w, j, x_ig, r2.sqrt());
            }
        }
    }
}

impl<K, E, F, N, M, X> Simulation<K, E, F, N, M, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    M: KernelMask,
    X: Effect,
{
    /// Advance by one time step.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::ParticleEscaped`] from the numerical-health check; the
    /// state is then the (invalid) state at the end of the failed step.
    pub fn step(&mut self) -> Result<()> {
        rayon::scope(|_| self.step_inner())
    }

    /// Advance `n` steps.
    pub fn run_steps(&mut self, n: u64) -> Result<()> {
        rayon::scope(|_| {
            for _ in 0..n {
                self.step_inner()?;
            }
            Ok(())
        })
    }

    /// Step until `time() >= t_end`.
    pub fn run_until(&mut self, t_end: f64) -> Result<()> {
        rayon::scope(|_| {
            while self.time < t_end {
                self.step_inner()?;
            }
            Ok(())
        })
    }

    fn step_inner(&mut self) -> Result<()> {
        let mut clock = PassClock::start(self.profile.is_some());
        let dt = self.next_dt();
        let t = self.time;
        // Forces at t_n from x^n, ρ^n, S^n (velocities of the effects: v^{n-1/2}).
        self.set_geometry(t);
        self.update_neighbours();
        clock.lap(&mut self.profile, |p| &mut p.neighbours);
        self.kernel_pass();
        clock.lap(&mut self.profile, |p| &mut p.kernel);
        self.pass_particles(t);
        clock.lap(&mut self.profile, |p| &mut p.particles);
        self.pass_momentum(t);
        self.update_reactions();
        clock.lap(&mut self.profile, |p| &mut p.momentum);
        // Kick: v^{n+1/2} = v^{n-1/2} + ½(dt_{n-1} + dt_n) a^n (first step: ½ dt).
        let kick = 0.5 * (self.last_dt + dt);
        if X::ENERGY {
            self.v_old.clone_from(&self.st.velocity);
        }
        self.kick(kick);
        self.apply_constraints(t + 0.5 * dt);
        if X::ENERGY {
            self.pass_energy(kick);
        }
        clock.lap(&mut self.profile, |p| &mut p.kick_and_energy);
        // Rates of ρ and S from v^{n+1/2} on the x^n neighbourhood; drift.
        self.set_geometry(t + 0.5 * dt);
        self.pass_gradient();
        clock.lap(&mut self.profile, |p| &mut p.gradient);
        self.drift(dt);
        for w in &mut self.walls {
            w.advance(t, dt);
        }
        self.time = t + dt;
        self.last_dt = dt;
        let step = self.step;
        self.step += 1;
        clock.lap(&mut self.profile, |p| &mut p.drift);
        if F::ACTIVE {
            self.failure_pass();
        }
        clock.lap(&mut self.profile, |p| &mut p.failure);
        let mut health = self.check_health();
        if let (Ok(()), Some(limit)) = (&health, self.clump) {
            let st = self.pair_statistics();
            if st.min_distance < limit {
                health = Err(Error::Clumping {
                    i: st.closest.0,
                    j: st.closest.1,
                    distance: st.min_distance,
                    limit,
                    step,
                });
            }
        }
        clock.lap(&mut self.profile, |p| &mut p.health);
        health.map_err(|e| match e {
            Error::NonFinite {
                quantity, particle, ..
            } => Error::NonFinite {
                quantity,
                particle,
                step,
            },
            Error::ParticleEscaped { particle, x, y, .. } => Error::ParticleEscaped {
                particle,
                x,
                y,
                step,
            },
            e => e,
        })
    }

    /// Rebuild the neighbour list with radius `support + skin` when a particle may have moved
    /// into another's support since the last build (Verlet list: when twice the largest
    /// displacement exceeds the skin). Pairs in the skin have W = ∇W = 0 and contribute nothing.
    fn update_neighbours(&mut self) {
        let stale = self.nl.is_empty()
            || self.skin == 0.0
            || 2.0
                * self
                    .st
                    .position
                    .par_iter()
                    .with_min_len(self.min_elems())
                    .zip(&self.x_build)
                    .map(|(p, q)| (*p - *q).length())
                    .reduce(|| 0.0, f64::max)
                > self.skin;
        if stale {
            self.search
                .build(&self.st.position, self.support + self.skin, &mut self.nl);
            self.x_build.clone_from(&self.st.position);
            self.rebuilds += 1;
        }
    }

    fn set_geometry(&mut self, t: f64) {
        self.geometry.clear();
        self.geometry
            .extend(self.walls.iter().map(|w| w.geometry(t)));
    }

    fn update_reactions(&mut self) {
        let nw = self.walls.len();
        for (w, wall) in self.walls.iter_mut().enumerate() {
            let f = self
                .ra
                .wall_force
                .iter()
                .skip(w)
                .step_by(nw)
                .fold(Vector::ZERO, |a, &b| a + b);
            wall.set_reaction(-f);
        }
    }

    fn kick(&mut self, h: f64) {
        let min = self.min_elems();
        self.st
            .velocity
            .par_iter_mut()
            .with_min_len(min)
            .zip(&self.ra.acceleration)
            .for_each(|(v, &a)| *v += a * h);
    }

    /// ρ, S and x to t_{n+1}; S by the objective update [`jaumann_update`] of the Jaumann rate
    /// (PHYSICS.md A.8).
    fn drift(&mut self, dt: f64) {
        let min = self.min_elems();
        let (s, r) = (&mut self.st, &self.ra);
        let (mats, ids, lg) = (
            &self.materials,
            &self.de.material,
            &self.de.velocity_gradient,
        );
        let xs = &r.xsph;
        // One fused pass (one parallel hand-off per step instead of three).
        s.density
            .par_iter_mut()
            .with_min_len(min)
            .zip(s.stress.par_iter_mut())
            .zip(s.position.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((rho, st), x))| {
                *rho += r.density[i] * dt;
                let g = mats[ids[i] as usize].shear_modulus;
                *st = jaumann_update(st, &lg[i], g, dt);
                let v = s.velocity[i];
                let u = if X::XSPH { v + xs[i] } else { v };
                *x += u * dt;
            });
    }

    fn next_dt(&self) -> f64 {
        match self.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Courant(c) => c * self.stable_time_step(),
        }
    }

    /// The Courant-1 time step `min_i h/(c_i + |v_i|)` of the current state \[s\].
    pub fn stable_time_step(&self) -> f64 {
        // A parallel max is exact, so the step does not depend on the thread count.
        let vmax = self
            .de
            .signal_speed
            .par_iter()
            .with_min_len(self.min_elems())
            .zip(&self.st.velocity)
            .map(|(&c, v)| c + v.length())
            .reduce(|| 0.0, f64::max)
            .max(self.effects.max_speed());
        self.h / vmax
    }

    fn update_signal_speed(&mut self) {
        let (st, mats, mat_id) = (&self.st, &self.materials, &self.de.material);
        let energy = &st.energy;
        self.de
            .signal_speed
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, c)| {
                let m = &mats[mat_id[i] as usize];
                let e = if X::ENERGY { energy[i] } else { 0.0 };
                let rho = st.density[i];
                *c = m.signal_speed(m.eos.evaluate(rho, e).sound_speed, rho);
            });
    }

    fn apply_constraints(&mut self, t: f64) {
        if X::CONSTRAIN {
            self.effects
                .constrain(t, &self.st.position, &mut self.st.velocity);
        }
    }

    fn kernel_pass(&mut self) {
        let (x, h, k) = (&self.st.position, self.h, self.kernel);
        self.grad.resize(self.nl.pairs(), Vector::ZERO);
        let grain = self.grain();
        for_each_row_mut(
            &mut self.grad,
            &self.nl.offsets,
            grain,
            &|i, row: &mut [Vector]| {
                let xi = x[i];
                let nb = self.nl.row(i);
                for (g, &j) in row.iter_mut().zip(nb) {
                    let x_ij = xi - x[j as usize];
                    *g = k.grad(x_ij, x_ij.length(), h);
                }
            },
        );
        if X::NEEDS_W {
            self.wslot.resize(self.nl.pairs(), 0.0);
            for_each_row_mut(
                &mut self.wslot,
                &self.nl.offsets,
                grain,
                &|i, row: &mut [f64]| {
                    let xi = x[i];
                    let nb = self.nl.row(i);
                    for (w, &j) in row.iter_mut().zip(nb) {
                        *w = k.w((xi - x[j as usize]).length(), h);
                    }
                },
            );
        }
    }

    #[inline]
    fn pair_mask(&self, i: usize, j: usize) -> f64 {
        if M::ACTIVE {
            let cut = !self.cut_ids.is_empty() && self.bond_cut(i, j);
            self.mask
                .factor(PairState::new(self.fr.mode[i], self.fr.mode[j]).with_cut(cut))
        } else {
            1.0
        }
    }

    /// Does the bond i–j cross a zero-thickness fissure in the reference configuration? Only the
    /// fissures within 2.5 h of x0_i are tested (a crossing bond is shorter than that).
    #[inline]
    fn bond_cut(&self, i: usize, j: usize) -> bool {
        let ids = &self.cut_ids[self.cut_offsets[i] as usize..self.cut_offsets[i + 1] as usize];
        if ids.is_empty() {
            return false;
        }
        let (p, q) = (self.de.initial_position[i], self.de.initial_position[j]);
        ids.iter().any(|&f| self.cuts[f as usize].crosses(p, q))
    }

    /// Row i of pair pass 1: kernel correction, velocity gradient, continuity.
    ///
    /// `M_i = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i)`, `B_i = M_i⁻¹` (Bonet & Lok 1999; identity when the
    /// correction is off, or when fewer than 4 neighbours or det M_i ≤ 0.05 make it ill-posed);
    /// `L_i = −Σ_j V_j v_ij ⊗ B_i∇_iW_ij` (PHYSICS.md A.7);
    /// `dρ_i/dt = Σ_j m_j v_ij · B_i∇_iW_ij` (A.3). `V_j = m_j/ρ_j`; masked gradients; mirror
    /// ghosts included.
    #[inline]
    fn row_gradient(&self, i: usize) -> (Matrix, f64) {
        let (x, v, rho, mass) = (
            &self.st.position,
            &self.st.velocity,
            &self.st.density,
            &self.de.mass,
        );
        let mut mom = Matrix::ZERO;
        let mut lraw = Matrix::ZERO;
        let mut craw = Matrix::ZERO;
        let mut count = 0usize;
        let mut add = |x_ij: Vector, v_ij: Vector, g: Vector, m_j: f64, rho_j: f64| {
            let vol = m_j / rho_j;
            let vg = outer(v_ij, g);
            mom += outer(g, -x_ij) * vol;
            lraw -= vg * vol;
            craw += vg * m_j;
            count += usize::from(g != Vector::ZERO);
        };
        let range = self.nl.range(i);
        let row = &self.nl.indices[range.clone()];
        for (&j, &g) in row.iter().zip(&self.grad[range]) {
            let j = j as usize;
            let f = self.pair_mask(i, j);
            if M::ACTIVE && f == 0.0 {
                continue;
            }
            add(x[i] - x[j], v[i] - v[j], g * f, mass[j], rho[j]);
        }
        if !self.geometry.is_empty() {
            for_each_ghost(&self.geometry, x, i, row, self.support, |w, j, x_ig, r| {
                let f = self.pair_mask(i, j);
                if M::ACTIVE && f == 0.0 {
                    return;
                }
                let vg = self.geometry[w].ghost_velocity(v[j]);
                let g = self.kernel.grad(x_ig, r, self.h) * f;
                add(x_ig, v[i] - vg, g, mass[j], rho[j]);
            });
        }
        let b = if self.correction && count >= 4 && mom.determinant() > 0.05 {
            mom.inverse()
        } else {
            Matrix::IDENTITY
        };
        let l = lraw * b.transpose();
        // Σ_j m_j v_ij · (B g) = Σ_ab B_ab C_ab with C = Σ_j m_j v_ij ⊗ g.
        let drho = b.x_axis.dot(craw.x_axis) + b.y_axis.dot(craw.y_axis);
        (l, drho)
    }

    fn pass_gradient(&mut self) {
        let mut lg = std::mem::take(&mut self.de.velocity_gradient);
        let mut dr = std::mem::take(&mut self.ra.density);
        let min = self.min_chunks();
        let this = &*self;
        (lg.par_chunks_mut(CHUNK), dr.par_chunks_mut(CHUNK))
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(c, (lg, dr))| {
                for r in 0..lg.len() {
                    (lg[r], dr[r]) = this.row_gradient(c * CHUNK + r);
                }
            });
        self.de.velocity_gradient = lg;
        self.ra.density = dr;
    }

    /// Smallest number of row chunks per parallel job: small problems run on one thread
    /// (a parallel hand-off costs more than it saves below [`SERIAL_BELOW`] particles).
    #[inline]
    fn min_chunks(&self) -> usize {
        if self.st.position.len() < SERIAL_BELOW {
            usize::MAX
        } else {
            1
        }
    }

    /// Rows per serial leaf of [`for_each_row_mut`].
    #[inline]
    fn grain(&self) -> usize {
        if self.st.position.len() < SERIAL_BELOW {
            usize::MAX
        } else {
            CHUNK
        }
    }

    /// Smallest number of elements per parallel job for element-wise passes (1 024 particles
    /// are ≈ 40 µs of drift or failure work, well above the cost of a hand-off; a larger floor
    /// left these passes serial at 5 000 particles, ≈ 18 % of the step on one thread).
    #[inline]
    fn min_elems(&self) -> usize {
        elems_floor(self.st.position.len())
    }

    #[inline]
    fn particle_ctx(&self, i: usize, t: f64, pressure: f64) -> ParticleCtx {
        let (pressure, s) = self.carried(i, pressure);
        let stress = s.total(pressure);
        ParticleCtx {
            i,
            time: t,
            position: self.st.position[i],
            velocity: self.st.velocity[i],
            density: self.st.density[i],
            pressure,
            stress,
            principal: stress.principal(),
            mass: self.de.mass[i],
            h: self.h,
            dx: self.dx,
        }
    }

    /// Particle pass A: EOS, signal speed, `P_i = σ_i/ρ_i²`, effect `prepare`.
    fn pass_particles(&mut self, t: f64) {
        let mut p = std::mem::take(&mut self.de.pressure);
        let mut c = std::mem::take(&mut self.de.signal_speed);
        let mut pm = std::mem::take(&mut self.de.pmat);
        let mut sc = std::mem::take(&mut self.de.scratch);
        let nch = p.len().div_ceil(CHUNK);
        let min = self.min_chunks();
        let this = &*self;
        (
            p.par_chunks_mut(CHUNK),
            c.par_chunks_mut(CHUNK),
            pm.par_chunks_mut(CHUNK),
            chunks(&mut sc, 1, nch),
        )
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(ch, (p, c, pm, sc))| {
                for r in 0..p.len() {
                    let i = ch * CHUNK + r;
                    let mat = &this.materials[this.de.material[i] as usize];
                    let rho = this.st.density[i];
                    let e = if X::ENERGY { this.st.energy[i] } else { 0.0 };
                    let pt = mat.eos.evaluate(rho, e);
                    p[r] = pt.pressure;
                    c[r] = mat.signal_speed(pt.sound_speed, rho);
                    let (pe, se) = this.carried(i, pt.pressure);
                    let sigma = se.total(pe).in_plane();
                    pm[r] = sigma * (1.0 / (rho * rho));
                    if X::PREPARE {
                        let ctx = this.particle_ctx(i, t, pt.pressure);
                        this.effects.prepare(&ctx, &mut sc[r]);
                    }
                }
            });
        self.de.pressure = p;
        self.de.signal_speed = c;
        self.de.pmat = pm;
        self.de.scratch = sc;
    }

    /// Pressure and deviatoric stress particle i carries into the pair sums (degraded by the
    /// fracture coupling when it has failed).
    #[inline]
    fn carried(&self, i: usize, pressure: f64) -> (f64, Stress) {
        if M::DEGRADES {
            self.mask
                .degrade(self.fr.mode[i], pressure, self.st.stress[i])
        } else {
            (pressure, self.st.stress[i])
        }
    }

    #[inline]
    fn scratch(&self, i: usize) -> X::Scratch {
        if X::PREPARE {
            self.de.scratch[i]
        } else {
            X::Scratch::default()
        }
    }

    /// Visit every interacting pair of row i — its neighbours, then the mirror ghosts — with the
    /// pair's total contribution to dv_i/dt:
    ///
    /// `a_ij = m_j (P_i + P_j)·∇_iW_ij` + effect pair terms (paper Eq. 11; PHYSICS.md A.4), with
    /// `P = σ/ρ²` and the masked gradient. The pair term is antisymmetric, so linear momentum is
    /// conserved to round-off with a symmetric mask. The kernel correction is deliberately **not**
    /// applied here (only to L and dρ/dt): the corrected form `σ_i B_i/ρ_i² + σ_j B_j/ρ_j²` was
    /// measured to go unstable at platen corners (docs/validation.md). `vel` are the velocities
    /// the effects see. `f(j, wall, acc)` gets `wall = Some(w)` for a ghost of j behind wall w.
    #[inline]
    fn for_each_pair<G: FnMut(usize, Option<usize>, &PairAcc)>(
        &self,
        i: usize,
        vel: &[Vector],
        mut f: G,
    ) {
        let (x, rho, mass) = (&self.st.position, &self.st.density, &self.de.mass);
        let (pm, c) = (&self.de.pmat, &self.de.signal_speed);
        let pi = pm[i];
        let si = self.scratch(i);
        let range = self.nl.range(i);
        let row = &self.nl.indices[range.clone()];
        let base = range.start;
        for (k, (&j, &g)) in row.iter().zip(&self.grad[range]).enumerate() {
            let j = j as usize;
            let m = self.pair_mask(i, j);
            if M::ACTIVE && m == 0.0 && !X::MASKED_PAIRS {
                continue;
            }
            let g = g * m;
            let mut acc = PairAcc {
                accel: (pi + pm[j]) * g * mass[j],
                xsph: Vector::ZERO,
            };
            if X::PAIR {
                let x_ij = x[i] - x[j];
                let ctx = PairCtx {
                    i,
                    j,
                    x_ij,
                    r_ij: x_ij.length(),
                    v_ij: vel[i] - vel[j],
                    grad_w: g,
                    w: if X::NEEDS_W {
                        self.wslot[base + k] * m
                    } else {
                        0.0
                    },
                    w_ref: self.w_ref,
                    mask: m,
                    h: self.h,
                    dx: self.dx,
                    m_i: mass[i],
                    m_j: mass[j],
                    rho_i: rho[i],
                    rho_j: rho[j],
                    c_i: c[i],
                    c_j: c[j],
                    ghost: false,
                };
                self.effects.pair(&ctx, &si, &self.scratch(j), &mut acc);
            }
            f(j, None, &acc);
        }
        if self.geometry.is_empty() {
            return;
        }
        for_each_ghost(&self.geometry, x, i, row, self.support, |w, j, x_ig, r| {
            let m = self.pair_mask(i, j);
            if M::ACTIVE && m == 0.0 && !X::MASKED_PAIRS {
                return;
            }
            let wall = &self.geometry[w];
            let n = wall.normal;
            let refl = Matrix::IDENTITY - outer(n, n) * 2.0;
            let g = self.kernel.grad(x_ig, r, self.h) * m;
            let mut acc = PairAcc {
                accel: (pi + refl * pm[j] * refl) * g * mass[j],
                xsph: Vector::ZERO,
            };
            if X::PAIR {
                let ctx = PairCtx {
                    i,
                    j,
                    x_ij: x_ig,
                    r_ij: r,
                    v_ij: vel[i] - wall.ghost_velocity(vel[j]),
                    grad_w: g,
                    w: if X::NEEDS_W {
                        self.kernel.w(r, self.h) * m
                    } else {
                        0.0
                    },
                    w_ref: self.w_ref,
                    mask: m,
                    h: self.h,
                    dx: self.dx,
                    m_i: mass[i],
                    m_j: mass[j],
                    rho_i: rho[i],
                    rho_j: rho[j],
                    c_i: c[i],
                    c_j: c[j],
                    ghost: true,
                };
                let sj = self.effects.mirror_scratch(&self.scratch(j), n);
                self.effects.pair(&ctx, &si, &sj, &mut acc);
            }
            f(j, Some(w), &acc);
        });
    }

    /// Row i of the momentum pass: dv_i/dt (pairs, then effect `finish`) and the XSPH velocity;
    /// writes the force on i from each wall's ghosts.
    #[inline]
    fn row_momentum(&self, i: usize, t: f64, wall_force: &mut [Vector]) -> (Vector, Vector) {
        let mut a = Vector::ZERO;
        let mut xs = Vector::ZERO;
        let m_i = self.de.mass[i];
        self.for_each_pair(i, &self.st.velocity, |_, wall, acc| {
            a += acc.accel;
            if X::XSPH {
                xs += acc.xsph;
            }
            if let Some(w) = wall {
                wall_force[w] += acc.accel * m_i;
            }
        });
        if X::FINISH {
            let ctx = self.particle_ctx(i, t, self.de.pressure[i]);
            self.effects.finish(&ctx, &mut a);
        }
        (a, xs)
    }

    fn pass_momentum(&mut self, t: f64) {
        let mut acc = std::mem::take(&mut self.ra.acceleration);
        let mut xs = std::mem::take(&mut self.ra.xsph);
        let mut wf = std::mem::take(&mut self.ra.wall_force);
        let nw = self.walls.len();
        let nch = acc.len().div_ceil(CHUNK);
        let min = self.min_chunks();
        let this = &*self;
        (
            acc.par_chunks_mut(CHUNK),
            chunks(&mut xs, 1, nch),
            chunks(&mut wf, nw, nch),
        )
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(ch, (acc, xs, wf))| {
                for r in 0..acc.len() {
                    let wrow = if nw > 0 {
                        let w = &mut wf[r * nw..(r + 1) * nw];
                        w.fill(Vector::ZERO);
                        w
                    } else {
                        &mut [][..]
                    };
                    let (a, x) = this.row_momentum(ch * CHUNK + r, t, wrow);
                    acc[r] = a;
                    if X::XSPH {
                        xs[r] = x;
                    }
                }
            });
        self.ra.acceleration = acc;
        self.ra.xsph = xs;
        self.ra.wall_force = wf;
    }

    /// Energy pass (only with [`EnergyEquation`](crate::effects::EnergyEquation); PHYSICS.md
    /// A.6): `e_i += k · (−½ Σ_j v̄_ij · a_ij)` with the same pair accelerations as the kick
    /// `v^{n+1/2} = v^{n−1/2} + k a^n` and `v̄ = (v^{n−1/2} + v^{n+1/2})/2`. Then
    /// `Σ m (½|v^{n+1/2}|² + e)` changes only by round-off: the discrete kinetic-energy change
    /// `k Σ_i m_i v̄_i·a_i` is exactly balanced pair by pair.
    fn pass_energy(&mut self, kick: f64) {
        let mut e = std::mem::take(&mut self.st.energy);
        let min = self.min_elems();
        let this = &*self;
        let (v_old, v_new) = (&this.v_old, &this.st.velocity);
        e.par_iter_mut()
            .with_min_len(min)
            .enumerate()
            .for_each(|(i, e)| {
                let vbar = |j: usize| 0.5 * (v_old[j] + v_new[j]);
                let vi = vbar(i);
                let mut de = 0.0;
                this.for_each_pair(i, v_old, |j, wall, acc| {
                    let vj = match wall {
                        None => vbar(j),
                        Some(w) => {
                            let g = &this.geometry[w];
                            0.5 * (g.ghost_velocity(v_old[j]) + g.ghost_velocity(v_new[j]))
                        }
                    };
                    de -= 0.5 * (vi - vj).dot(acc.accel);
                });
                *e += kick * de;
            });
        self.st.energy = e;
    }

    /// Failure pass: check every intact particle on its end-of-step stress; irreversible.
    fn failure_pass(&mut self) {
        let mut mode = std::mem::take(&mut self.fr.mode);
        let mut time = std::mem::take(&mut self.fr.time);
        let mut hist = std::mem::take(&mut self.fr.history);
        let mut stress = std::mem::take(&mut self.st.stress);
        let (t, dt) = (self.time, self.last_dt);
        let min = self.min_elems();
        let this = &*self;
        mode.par_iter_mut()
            .with_min_len(min)
            .zip(time.par_iter_mut())
            .zip(hist.par_iter_mut())
            .zip(stress.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((m, ft), h), s))| {
                if m.is_failed() {
                    return;
                }
                let mat = &this.materials[this.de.material[i] as usize];
                let rho = this.st.density[i];
                let e = if X::ENERGY { this.st.energy[i] } else { 0.0 };
                let p = mat.eos.evaluate(rho, e).pressure;
                let sigma = s.total(p);
                let input = FailureInput {
                    stress: sigma,
                    principal: sigma.principal(),
                    pressure: p,
                    dt,
                    time: t,
                };
                let new = mat.failure.check(&input, h);
                if new.is_failed() {
                    *m = new;
                    *ft = t;
                    if M::DEGRADES {
                        // A degraded particle carries no deviatoric stress from now on.
                        *s = Stress::ZERO;
                    }
                }
            });
        self.st.stress = stress;
        self.fr.mode = mode;
        self.fr.time = time;
        self.fr.history = hist;
    }

    fn check_health(&self) -> Result<()> {
        let s = &self.st;
        let (lo, hi) = self.domain;
        let outside = |p: &Vector| p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y;
        let bad = |i: usize| {
            !(s.velocity[i].is_finite()
                && s.position[i].is_finite()
                && s.density[i].is_finite()
                && s.density[i] > 0.0
                && s.stress[i].is_finite()
                && (!X::ENERGY || s.energy[i].is_finite()))
                || outside(&s.position[i])
        };
        // One fused parallel scan; the (rare) report is found serially, in a fixed order.
        let n = s.position.len();
        if !(0..n)
            .into_par_iter()
            .with_min_len(self.min_elems())
            .any(bad)
        {
            return Ok(());
        }
        let err = |quantity, particle| Error::NonFinite {
            quantity,
            particle,
            step: self.step,
        };
        if let Some(i) = s.velocity.iter().position(|p| !p.is_finite()) {
            return Err(err("velocity", i));
        }
        if let Some(i) = s.position.iter().position(|p| !p.is_finite()) {
            return Err(err("position", i));
        }
        if let Some(i) = s.density.iter().position(|p| !(p.is_finite() && *p > 0.0)) {
            return Err(err("density", i));
        }
        if let Some(i) = s.stress.iter().position(|p| !p.is_finite()) {
            return Err(err("deviatoric_stress", i));
        }
        if let Some(i) = s.energy.iter().position(|p| !p.is_finite()) {
            return Err(err("energy", i));
        }
        let i = s.position.iter().position(outside).unwrap_or(0);
        Err(Error::ParticleEscaped {
            particle: i,
            x: s.position[i].x,
            y: s.position[i].y,
            step: self.step,
        })
    }
}

/// Read access and diagnostics.
impl<K, E, F, N, M, X> Simulation<K, E, F, N, M, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    M: KernelMask,
    X: Effect,
{
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.st.position.len()
    }
    /// `true` if there are no particles (never, after a successful build).
    pub fn is_empty(&self) -> bool {
        self.st.position.is_empty()
    }
    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Number of completed steps.
    pub fn steps(&self) -> u64 {
        self.step
    }
    /// The last time step taken \[s\].
    pub fn last_time_step(&self) -> f64 {
        self.last_dt
    }
    /// Smoothing length h \[m\].
    pub fn smoothing_length(&self) -> f64 {
        self.h
    }
    /// Initial particle spacing Δx \[m\].
    pub fn spacing(&self) -> f64 {
        self.dx
    }
    /// Positions \[m\].
    pub fn positions(&self) -> &[Vector] {
        &self.st.position
    }
    /// Initial positions \[m\].
    pub fn initial_positions(&self) -> &[Vector] {
        &self.de.initial_position
    }
    /// Velocities \[m/s\] (leapfrog: at the half step).
    pub fn velocities(&self) -> &[Vector] {
        &self.st.velocity
    }
    /// Densities \[kg/m³\].
    pub fn densities(&self) -> &[f64] {
        &self.st.density
    }
    /// Masses \[kg per m of thickness\].
    pub fn masses(&self) -> &[f64] {
        &self.de.mass
    }
    /// Deviatoric stresses S \[Pa\].
    pub fn deviatoric_stresses(&self) -> &[Stress] {
        &self.st.stress
    }
    /// Specific internal energy \[J/kg\]; `None` unless the scene has the energy equation.
    pub fn energies(&self) -> Option<&[f64]> {
        if X::ENERGY {
            Some(&self.st.energy)
        } else {
            None
        }
    }
    /// Velocity gradients L_i = ∂v^α/∂x^β of the last rate evaluation \[1/s\].
    pub fn velocity_gradients(&self) -> &[Matrix] {
        &self.de.velocity_gradient
    }
    /// Failure modes; `None` unless a failure criterion or a mask is active.
    pub fn failure_modes(&self) -> Option<&[FailureMode]> {
        if self.fr.mode.is_empty() {
            None
        } else {
            Some(&self.fr.mode)
        }
    }
    /// Failure times \[s\] (NaN for intact particles); `None` as for [`Self::failure_modes`].
    pub fn failure_times(&self) -> Option<&[f64]> {
        if self.fr.time.is_empty() {
            None
        } else {
            Some(&self.fr.time)
        }
    }
    /// Mark particles as failed before the run (e.g. PDSM seeding with
    /// [`FailureMode::PreExisting`]); ignored when neither a criterion nor a mask is active.
    pub fn set_failure_mode(&mut self, i: usize, mode: FailureMode) {
        if let Some(m) = self.fr.mode.get_mut(i) {
            *m = mode;
            self.fr.time[i] = self.time;
        }
    }
    /// The walls, with their displacements and reactions.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }
    /// The current neighbour list (radius 2h + skin; built at the last rebuild).
    pub fn neighbour_list(&self) -> &NeighbourList {
        &self.nl
    }
    /// Switch per-pass timing on (resetting the totals) or off.
    pub fn set_profiling(&mut self, on: bool) {
        self.profile = on.then(PassTimes::default);
    }
    /// Per-pass wall times accumulated since profiling was switched on.
    pub fn pass_times(&self) -> Option<PassTimes> {
        self.profile.map(|mut p| {
            p.steps = self.step;
            p
        })
    }
    /// Number of neighbour-list builds so far.
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.rebuilds
    }
    /// Pressure of particle i from its current density (and energy) \[Pa\].
    pub fn pressure(&self, i: usize) -> f64 {
        let mat = &self.materials[self.de.material[i] as usize];
        let e = if X::ENERGY { self.st.energy[i] } else { 0.0 };
        mat.eos.evaluate(self.st.density[i], e).pressure
    }
    /// Total stress σ = −pI + S of particle i (tension-positive) \[Pa\].
    pub fn stress(&self, i: usize) -> Stress {
        let p = self.pressure(i);
        if M::DEGRADES {
            let (p, s) = self.mask.degrade(self.fr.mode[i], p, self.st.stress[i]);
            s.total(p)
        } else {
            self.st.stress[i].total(p)
        }
    }
    /// Total linear momentum Σ m v \[kg m/s per m\] (summed in index order).
    pub fn linear_momentum(&self) -> Vector {
        self.st
            .velocity
            .iter()
            .zip(&self.de.mass)
            .fold(Vector::ZERO, |p, (&v, &m)| p + v * m)
    }
    /// Net internal force `Σ_i m_i a_i − Σ_walls (ghost forces)` of the last force evaluation
    /// \[N/m\]: zero to round-off when every pair term is antisymmetric (any symmetric mask,
    /// stress degradation), non-zero for the paper's row mask (PHYSICS.md B.3). Body forces from
    /// effect `finish` hooks (gravity, Type I walls) are included.
    pub fn net_internal_force(&self) -> Vector {
        let total = self
            .ra
            .acceleration
            .iter()
            .zip(&self.de.mass)
            .fold(Vector::ZERO, |f, (&a, &m)| f + a * m);
        let walls = self.ra.wall_force.iter().fold(Vector::ZERO, |f, &w| f + w);
        total - walls
    }
    /// Kinetic energy Σ ½ m |v|² \[J per m\].
    pub fn kinetic_energy(&self) -> f64 {
        self.st
            .velocity
            .iter()
            .zip(&self.de.mass)
            .map(|(v, &m)| 0.5 * m * v.length_squared())
            .sum()
    }
    /// Internal energy Σ m e \[J per m\]; `None` without the energy equation.
    pub fn internal_energy(&self) -> Option<f64> {
        self.energies()
            .map(|e| e.iter().zip(&self.de.mass).map(|(&e, &m)| m * e).sum())
    }
    /// Elastic strain energy Σ V (p²/(2K) + S:S/(4G)) estimated with each particle's linearised
    /// moduli \[J per m\] (for the quasi-static check E_kin/E_strain); K from the EOS sound speed.
    pub fn strain_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                let mat = &self.materials[self.de.material[i] as usize];
                let rho = self.st.density[i];
                let pt = mat.eos.evaluate(rho, 0.0);
                let k = rho * pt.sound_speed * pt.sound_speed;
                let s = self.st.stress[i];
                let ss = s.xx * s.xx + s.yy * s.yy + s.zz * s.zz + 2.0 * s.xy * s.xy;
                let vol = self.de.mass[i] / rho;
                let shear = if mat.shear_modulus > 0.0 {
                    ss / (4.0 * mat.shear_modulus)
                } else {
                    0.0
                };
                vol * (pt.pressure * pt.pressure / (2.0 * k) + shear)
            })
            .sum()
    }
    /// A 64-bit digest (FNV-1a over the IEEE bit patterns) of the integrated state: time, step
    /// count, last Δt, positions, velocities, densities, deviatoric stresses, energies, failure
    /// modes and times, and each wall's displacement and reaction. Two runs with equal digests
    /// hold the same bits (up to a 2⁻⁶⁴ collision); one flipped bit anywhere changes it.
    pub fn state_digest(&self) -> u64 {
        let mut h = Fnv1a::default();
        h.f64s([self.time, self.last_dt]);
        h.word(self.step);
        h.vectors(&self.st.position);
        h.vectors(&self.st.velocity);
        h.f64s(self.st.density.iter().copied());
        h.f64s(self.st.stress.iter().flat_map(|s| [s.xx, s.yy, s.xy, s.zz]));
        h.f64s(self.st.energy.iter().copied());
        h.words(self.fr.mode.iter().map(|&m| m as u64));
        h.f64s(self.fr.time.iter().copied());
        for w in &self.walls {
            h.vectors(&[w.displacement(), w.reaction()]);
        }
        h.0
    }
    /// Neighbours of each particle within the kernel support (from the current list).
    fn neighbour_counts(&self) -> Vec<u32> {
        let (x, r2, nl) = (&self.st.position, self.support * self.support, &self.nl);
        (0..self.len())
            .into_par_iter()
            .with_min_len(elems_floor(self.len()))
            .map(|i| {
                let xi = x[i];
                nl.row(i)
                    .iter()
                    .filter(|&&j| (xi - x[j as usize]).length_squared() < r2)
                    .count() as u32
            })
            .collect()
    }

    /// Closest pair and neighbour loss over the current neighbour list (one parallel pass over
    /// the pairs; exact, so the same on any thread count). The tensile instability shows as
    /// pairs closing to a fraction of Δx and particles losing their neighbours (PHYSICS.md C4).
    pub fn pair_statistics(&self) -> PairStatistics {
        let x = &self.st.position;
        let r2 = self.support * self.support;
        let (n0, nl) = (&self.n0, &self.nl);
        let none = (
            f64::INFINITY,
            usize::MAX,
            usize::MAX,
            f64::INFINITY,
            usize::MAX,
        );
        let better = |a: (f64, usize, usize, f64, usize), b: (f64, usize, usize, f64, usize)| {
            let close = if (b.0, b.1, b.2) < (a.0, a.1, a.2) {
                (b.0, b.1, b.2)
            } else {
                (a.0, a.1, a.2)
            };
            let few = if (b.3, b.4) < (a.3, a.4) {
                (b.3, b.4)
            } else {
                (a.3, a.4)
            };
            (close.0, close.1, close.2, few.0, few.1)
        };
        let (d, i, j, ratio, fewest) = (0..self.len())
            .into_par_iter()
            .with_min_len(elems_floor(self.len()))
            .map(|i| {
                let xi = x[i];
                let (mut best, mut bj, mut count) = (f64::INFINITY, usize::MAX, 0u32);
                for &j in nl.row(i) {
                    let d2 = (xi - x[j as usize]).length_squared();
                    count += u32::from(d2 < r2);
                    if (j as usize) > i && d2 < best {
                        (best, bj) = (d2, j as usize);
                    }
                }
                let ratio = match n0.get(i) {
                    Some(&n) if n > 0 => count as f64 / n as f64,
                    _ => f64::INFINITY,
                };
                (best.sqrt(), i, bj, ratio, i)
            })
            .reduce(|| none, better);
        PairStatistics {
            min_distance: d,
            closest: (i, j),
            min_neighbour_ratio: ratio,
            fewest,
        }
    }

    /// Mutable velocities (for imposing initial conditions after build).
    pub fn velocities_mut(&mut self) -> &mut [Vector] {
        &mut self.st.velocity
    }
}

/// Smallest number of elements per parallel job of an element-wise pass over `n` particles.
#[inline]
fn elems_floor(n: usize) -> usize {
    if n < SERIAL_BELOW {
        usize::MAX
    } else {
        SERIAL_BELOW
    }
}
