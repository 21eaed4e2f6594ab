//! The solver: [`Simulation`], its type-changing [`Builder`], and the step.
//!
//! Pass order of one step (leapfrog of PHYSICS.md A.14; see `docs/architecture.md`):
//!
//! 1. time step (fixed, or Courant-limited from the signal speeds);
//! 2. neighbour list at x^n (the kernel gradients are computed inside each pair pass);
//!    dummy walls: the dummies located, their densities and velocities interpolated;
//!    with the corrected momentum ([`Builder::corrected_momentum`]): the Bonet–Lok matrices B_i;
//!    with the hourglass control ([`Builder::hourglass_control`]): the deformation gradients F_i;
//!    with the crack shielding ([`Builder::crack_shielding`]): the pair factors s_ij;
//! 3. **particle pass**: EOS → p_i, signal speed c_i; P_i = σ_i/ρ_i² with σ = −pI + S; effect
//!    `prepare`; then the dummies' stress terms;
//! 4. **momentum pass**: a_i^n (stress divergence + effect pair terms + mirror ghosts + dummies), XSPH,
//!    wall reactions; effect `finish` (gravity, Type I boundaries); the confining pressure on
//!    its faces' particles ([`Builder::confinement`]); the support of openings not yet excavated
//!    on the rock around them ([`Builder::excavation`]);
//! 5. kick `v^{n+1/2} = v^{n−1/2} + ½(dt_{n−1} + dt_n) a^n`; velocity constraints;
//! 6. **energy pass** (only with the energy equation; the neighbours' pair accelerations are
//!    those the momentum pass kept);
//! 7. **gradient pass** with v^{n+1/2} (the dummies' velocities from it): kernel correction B_i (optional), velocity gradient L_i,
//!    continuity dρ_i/dt;
//! 8. drift: ρ to t_{n+1}, S by the objective Jaumann update; `x^{n+1} = x^n + dt (v^{n+1/2} + XSPH)`; walls move;
//! 9. failure pass (if the criterion is active): irreversible mode change; with residual friction
//!    ([`Builder::residual_friction`]) the failed particles' S back onto √J2 ≤ μ_r p;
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
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the struct, its state arrays, [`TimeStep`], `step` |
//! | `builder.rs` | [`Builder`]: plug-in setters and `build` (every check) |
//! | `passes.rs` | the passes of a step |
//! | `pairs.rs` | one row's pair sums (neighbours and mirror ghosts) |
//! | `average.rs` | the nonlocal check's weights over a fixed radius ℓ |
//! | `diagnostics.rs` | accessors, energies, state digest, pair statistics, profiling |
//! | `persist.rs` | checkpoint save and restore |
//! | `shield.rs` | the three-point crack shielding's pass |
//! | `view.rs` | [`SimulationView`], the object-safe view of any simulation |

use crate::boundary::{Wall, WallGeometry};
use crate::coupling::DefaultCoupling;
use crate::effects::Effect;
use crate::eos::{EquationOfState, MieGruneisen};
use crate::error::{Error, Result};
use crate::failure::{FailureCriterion, FailureMode, NoFailure};
use crate::fissure::Fissure;
use crate::kernel::{CubicSpline, Kernel};
use crate::material::Material;
use crate::math::{Matrix, Stress, Vector};
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch};
use rayon::iter::Either;
use rayon::prelude::*;

mod average;
mod builder;
mod diagnostics;
mod dummy;
mod pairs;
mod passes;
mod persist;
mod shield;
mod view;

pub(crate) use average::wide_average_bytes;
pub use builder::Builder;
pub use diagnostics::{PairStatistics, PassTimes};
pub use view::SimulationView;

use diagnostics::PassClock;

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

/// The IKSPH solver: a 2-D plane-strain updated-Lagrangian SPH simulation of elastic–brittle
/// solids, generic over the kernel `K`, the equation of state `E`, the failure criterion `F`,
/// the neighbour search `N`, the fracture coupling `C` and the effects tuple `X`.
///
/// The defaults are what [`Simulation::builder`] starts from: cubic spline, Mie–Grüneisen, no
/// failure, cell list, the default coupling ([`DefaultCoupling`]), no optional effects. Build one
/// with [`Simulation::builder`]:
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
    F = NoFailure,
    N = CellList,
    C = DefaultCoupling,
    X = (),
> where
    F: FailureCriterion,
    X: Effect,
{
    kernel: K,
    search: N,
    coupling: C,
    effects: X,
    materials: Vec<Material<E, F>>,
    walls: Vec<Wall>,
    h: f64,
    dx: f64,
    support: f64,
    w_ref: f64,
    time_step: TimeStep,
    correction: bool,
    /// The corrected gradient `½(B_i + B_j)∇_iW_ij` in the momentum (and energy) equation.
    corrected_momentum: bool,
    /// The failure criterion sees the kernel-averaged stress.
    nonlocal_failure: bool,
    /// Which stress a band's onset σ_0 records under the nonlocal check.
    band_onset: crate::damage::BandOnset,
    /// The nonlocal check's weights over a fixed radius ℓ (`Builder::nonlocal_radius`; `None`:
    /// the kernel's support 2h over the neighbour list).
    wide: Option<average::WideAverage>,
    /// Hourglass coefficient α (`Builder::hourglass_control`; 0: off).
    hourglass: f64,
    /// α E per material \[Pa\] (the hourglass stiffness).
    hourglass_e: Vec<f64>,
    /// Tensile failure softens over a crack band, one per material (`Builder::crack_band`,
    /// `Builder::crack_bands`; `None`: that material fails at once); empty without any band.
    crack_bands: Vec<Option<crate::damage::CrackBand>>,
    /// Failed particles keep Coulomb friction (`Builder::residual_friction`).
    friction: Option<crate::damage::ResidualFriction>,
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
    /// The momentum pass's pair accelerations `a_ij` of the neighbour slots, for the energy pass
    /// (empty unless `ENERGY`): chunk c of [`CHUNK`] rows holds its slots at
    /// `c · pair_stride + (offsets[i] − offsets[c · CHUNK])`.
    pair_accel: Vec<Vector>,
    /// Slots per chunk of `pair_accel` (the largest chunk's slot count).
    pair_stride: usize,
    nl: NeighbourList,
    geometry: Vec<WallGeometry>,
    /// Dummy-lattice walls' state (empty unless a wall is a dummy wall).
    dum: dummy::Dummies,
    /// Accumulated wall time per pass, when profiling is on.
    profile: Option<PassTimes>,
    /// Verlet skin \[m\] and the positions at the last neighbour build.
    skin: f64,
    x_build: Vec<Vector>,
    rebuilds: u64,
    /// Zero-thickness fissures, and per particle the ones within 2.5 h (empty without cuts).
    cuts: Vec<Fissure>,
    cuts_near: builder::NearFissures,
    /// Clumping limit \[m\] (monitor off when `None`).
    clump: Option<f64>,
    /// Neighbours within the support of each particle at build time.
    n0: Vec<u32>,
    /// Confining pressure on named faces (inactive unless `Builder::confinement`).
    confinement: crate::confinement::Chains,
    /// The supports of openings excavated during the run (inactive unless
    /// `Builder::excavation`).
    supports: crate::opening::Supports,
    /// Three-point crack shielding ([`crate::shielding`]; inactive unless
    /// `Builder::crack_shielding`).
    shield: Shield,
}

/// The three-point shielding's per-step state ([`crate::shielding`]); all empty when off.
#[derive(Clone, Debug, Default)]
struct Shield {
    on: bool,
    /// A particle has failed: the pass runs from then on (failures never heal; before the
    /// first one every s_ij is 1, so skipping the pass changes no bit). Recomputed from the
    /// failure state after a restore.
    active: bool,
    /// s_ij per neighbour slot, chunk by chunk (`Simulation::slot_stride`).
    slot: Vec<f32>,
    /// The slots per chunk of `slot`.
    stride: usize,
    /// Per row: one of its slots has s_ij < 1.
    row: Vec<bool>,
    /// `P^c_i = −max(p_i, 0)/ρ_i² I` of the particle pass (× B_i with the corrected momentum).
    pcomp: Vec<Matrix>,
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

/// Failure state; all empty unless something can fail or has failed: an active criterion, or
/// particles flagged or bonds cut by PDSM.
#[derive(Clone, Debug, Default)]
struct Fracture<H> {
    mode: Vec<FailureMode>,
    time: Vec<f64>,
    history: Vec<H>,
    /// Crack-band state and damage D per particle (empty without a crack band).
    softening: Vec<crate::damage::Softening>,
    damage: Vec<f64>,
    /// Strength scale s_i per particle (`Builder::strength_heterogeneity`; empty without).
    strength: Vec<f64>,
}

/// Quantities derived from the state at each rate evaluation.
#[derive(Clone, Debug, Default)]
struct Derived<S> {
    mass: Vec<f64>,
    material: Vec<u16>,
    initial_position: Vec<Vector>,
    /// Smoothed deformation gradients F_i against the initial positions at x^n (empty unless
    /// the hourglass control is on).
    deformation: Vec<Matrix>,
    pressure: Vec<f64>,
    signal_speed: Vec<f64>,
    velocity_gradient: Vec<Matrix>,
    /// Bonet–Lok correction matrices B_i at x^n for the momentum pass (empty unless the
    /// corrected momentum is on).
    correction: Vec<Matrix>,
    /// P_i = σ_i / ρ_i² (in-plane); P_i B_i with the corrected momentum.
    pmat: Vec<Matrix>,
    /// V_i = m_i / ρ_i of this step's particle pass \[m²\] (the gradient pass's volumes).
    volume: Vec<f64>,
    /// Empty unless an effect sets `PREPARE`.
    scratch: Vec<S>,
    /// Largest |μ_ij| of each particle in the last force evaluation \[m/s\] (empty unless an
    /// effect sets `SIGNAL`).
    mu_max: Vec<f64>,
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

/// Empty-or-chunked mutable view for optional outputs, `len` elements per chunk of rows: an
/// empty array yields empty chunks.
fn chunks<T: Send>(
    v: &mut [T],
    len: usize,
    nchunks: usize,
) -> impl IndexedParallelIterator<Item = &mut [T]> {
    if v.is_empty() || len == 0 {
        Either::Left((0..nchunks).into_par_iter().map(|_| <&mut [T]>::default()))
    } else {
        Either::Right(v.par_chunks_mut(len))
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

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: crate::coupling::Coupling,
    X: Effect,
{
    /// Advance by one time step.
    ///
    /// # Errors
    /// The numerical-health check: [`Error::NonFinite`] or [`Error::ParticleEscaped`], and
    /// [`Error::Clumping`] when the clumping monitor is on
    /// ([`Builder::clumping_limit`]); the state is then the (invalid) state at the end of the
    /// failed step.
    pub fn step(&mut self) -> Result<()> {
        rayon::scope(|_| self.step_inner())
    }

    /// Advance `n` steps (errors as [`Simulation::step`]).
    pub fn run_steps(&mut self, n: u64) -> Result<()> {
        rayon::scope(|_| {
            for _ in 0..n {
                self.step_inner()?;
            }
            Ok(())
        })
    }

    /// Step until `time() >= t_end` (errors as [`Simulation::step`]).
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
        if self.dum.active() {
            self.locate_dummies();
            self.dummy_velocities(false);
        }
        clock.lap(&mut self.profile, |p| &mut p.dummies);
        if self.shield.on {
            self.shield.active = self.shield.active || self.fr.mode.iter().any(|m| m.is_failed());
            if self.shield.active {
                self.pass_shielding();
            } else if self.shield.row.len() != self.st.position.len() {
                // No row is shielded yet (the flags stay false until the pass first runs).
                self.shield.row.clear();
                self.shield.row.resize(self.st.position.len(), false);
            }
        }
        if self.corrected_momentum {
            self.pass_correction();
        }
        if self.hourglass > 0.0 {
            self.pass_deformation();
        }
        self.pass_particles(t);
        if self.dum.active() {
            self.dummy_stresses();
        }
        clock.lap(&mut self.profile, |p| &mut p.particles);
        self.pass_momentum(t);
        self.update_reactions();
        if self.confinement.active() {
            self.confinement.apply(
                t,
                &self.st.position,
                &self.de.mass,
                &mut self.ra.acceleration,
            );
        }
        if self.supports.active() {
            self.supports
                .apply(t, &self.de.mass, &mut self.ra.acceleration);
        }
        clock.lap(&mut self.profile, |p| &mut p.momentum);
        // Kick: v^{n+1/2} = v^{n-1/2} + ½(dt_{n-1} + dt_n) a^n (first step: ½ dt).
        let kick = 0.5 * (self.last_dt + dt);
        if X::ENERGY {
            self.v_old.clone_from(&self.st.velocity);
        }
        self.kick(kick);
        self.apply_constraints(t + 0.5 * dt);
        if X::ENERGY {
            if self.dum.active() {
                self.dummy_velocities(true);
            }
            self.pass_energy(kick);
        }
        clock.lap(&mut self.profile, |p| &mut p.kick_and_energy);
        // Rates of ρ and S from v^{n+1/2} on the x^n neighbourhood; drift.
        self.set_geometry(t + 0.5 * dt);
        if self.dum.active() {
            self.dummy_velocities(true);
        }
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
        let health = self.check_health().and_then(|()| self.check_clumping(step));
        clock.lap(&mut self.profile, |p| &mut p.health);
        health.map_err(|e| e.in_step(step))
    }

    /// The clumping monitor (when on): [`Error::Clumping`] if two particles are closer than
    /// the limit.
    fn check_clumping(&self, step: u64) -> Result<()> {
        let Some(limit) = self.clump else {
            return Ok(());
        };
        let st = self.pair_statistics();
        if st.min_distance < limit {
            return Err(Error::Clumping {
                i: st.closest.0,
                j: st.closest.1,
                distance: st.min_distance,
                limit,
                step,
            });
        }
        Ok(())
    }

    /// `true` if the failure arrays exist (something can fail or has failed).
    #[inline]
    fn fracture_on(&self) -> bool {
        !self.fr.mode.is_empty()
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

    /// Smallest number of elements per parallel job for element-wise passes (1 024 particles
    /// are ≈ 40 µs of drift or failure work, well above the cost of a hand-off; a larger floor
    /// left these passes serial at 5 000 particles, ≈ 18 % of the step on one thread).
    #[inline]
    fn min_elems(&self) -> usize {
        elems_floor(self.st.position.len())
    }
}
