//! Read access and diagnostics: accessors, energies, the state digest, pair statistics and the
//! per-pass profile.

use super::{Simulation, elems_floor};
use crate::boundary::Wall;
use crate::checkpoint::Fnv1a;
use crate::coupling::Coupling;
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::failure::{FailureCriterion, FailureMode};
use crate::kernel::Kernel;
use crate::math::{Matrix, Stress, Vector};
use crate::neighbour::NeighbourList;
use rayon::prelude::*;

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

/// Wall-clock seconds spent in each pass of the step, accumulated while profiling is on
/// ([`Simulation::set_profiling`]). For "where the time goes"; compare shares within one run.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct PassTimes {
    /// Neighbour-list reuse check and rebuilds.
    pub neighbours: f64,
    /// Dummy walls: locating the dummies, interpolating their density and velocity (0 without
    /// dummy walls; the kernel gradients are computed inside the pair passes).
    pub dummies: f64,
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
            + self.dummies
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
pub(super) struct PassClock(Option<std::time::Instant>);

impl PassClock {
    pub(super) fn start(on: bool) -> Self {
        Self(on.then(std::time::Instant::now))
    }
    #[inline]
    pub(super) fn lap(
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

/// Read access and diagnostics.
impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: crate::neighbour::NeighbourSearch,
    C: Coupling,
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
    /// Material id of every particle (an index into the builder's materials).
    pub fn material_ids(&self) -> &[u16] {
        &self.de.material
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
    /// Failure modes; `None` unless something can fail or has failed (an active criterion, or
    /// particles flagged or bonds cut by PDSM).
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
    /// Damage D ∈ \[0, 1\] of each particle under a crack band ([`crate::Builder::crack_band`]):
    /// 0 intact, between 0 and 1 softening, 1 failed; `None` without a crack band.
    pub fn damage(&self) -> Option<&[f64]> {
        if self.fr.damage.is_empty() {
            None
        } else {
            Some(&self.fr.damage)
        }
    }
    /// Each particle's crack-band record ([`Softening`](crate::damage::Softening)): its onset
    /// stress σ_0 (0 before the onset; which stress, [`BandOnset`](crate::damage::BandOnset))
    /// and the largest stress since \[Pa\]; `None` without a crack band.
    pub fn softening(&self) -> Option<&[crate::damage::Softening]> {
        if self.fr.softening.is_empty() {
            None
        } else {
            Some(&self.fr.softening)
        }
    }
    /// Energy the crack band has dissipated so far, `Σ_i V_i g(κ_i)` \[J per m of thickness\]
    /// with g the dissipated density of [`CrackBand::dissipated`](crate::damage::CrackBand::dissipated)
    /// and V_i = m_i/ρ_i; divided by a crack length it is the energy per unit crack area to set
    /// against G_f. 0 without a crack band.
    pub fn fracture_dissipation(&self) -> f64 {
        (0..self.fr.softening.len())
            .filter_map(|i| self.dissipated_by(i))
            .sum()
    }
    /// The energy each particle's crack band has dissipated so far, `V_i g(κ_i)` \[J per m of
    /// thickness\] (0 where no band acts on the particle); it sums to
    /// [`Self::fracture_dissipation`]. Empty without a crack band. The crack analytics split it
    /// between the cracks and the rest ([`crate::cracks::StageEnergy`]).
    pub fn fracture_dissipation_by_particle(&self) -> Vec<f64> {
        (0..self.fr.softening.len())
            .map(|i| self.dissipated_by(i).unwrap_or(0.0))
            .collect()
    }
    /// `V_i g(κ_i)` of particle i; `None` where no crack band acts on it.
    fn dissipated_by(&self, i: usize) -> Option<f64> {
        let cb = self.band_of(i)?;
        Some(
            self.de.mass[i] / self.st.density[i] * cb.dissipated_of(&self.fr.softening[i], self.dx),
        )
    }
    /// Mark particle i as failed in `mode` now (e.g. a hand-made pre-existing crack); ignored
    /// when the simulation holds no failure state (see [`Self::failure_modes`]: flag particles
    /// on the [`Specimen`](crate::Specimen) before building instead).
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
    /// The openings excavated during the run ([`Builder::excavation`](super::Builder::excavation)),
    /// each with the particles its support acts on (those within the kernel support of the
    /// core, ascending) and the total support force at the last evaluation \[N/m\] (zero once
    /// released).
    pub fn excavations(
        &self,
    ) -> impl Iterator<Item = (&crate::opening::Excavation, &[u32], Vector)> + '_ {
        self.supports.supports()
    }

    /// The confinement ([`Builder::confinement`](super::Builder::confinement)), if any.
    pub fn confinement(&self) -> Option<&crate::confinement::Confinement> {
        self.confinement.spec()
    }
    /// The total force the confining pressure applied to each confined face at the last force
    /// evaluation \[N/m\], pointing into the body (empty without a confinement).
    pub fn confining_forces(&self) -> Vec<(crate::confinement::Face, Vector)> {
        self.confinement.forces().collect()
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
    #[inline]
    pub fn pressure(&self, i: usize) -> f64 {
        let mat = &self.materials[self.de.material[i] as usize];
        let e = if X::ENERGY { self.st.energy[i] } else { 0.0 };
        mat.eos.evaluate(self.st.density[i], e).pressure
    }
    /// Total stress σ = −pI + S of particle i as it enters the pair sums (tension-positive,
    /// degraded by the coupling when the particle has failed) \[Pa\].
    pub fn stress(&self, i: usize) -> Stress {
        let (p, s) = self.carried(i, self.pressure(i));
        s.total(p)
    }
    /// The stress the nonlocal check (`Builder::nonlocal_failure`) reads for each particle now,
    /// whether or not the check is on: the kernel average of the total stress (tension-positive)
    /// `σ̄_i = Σ_j V_j σ_j W_ij / Σ_j V_j W_ij`, `V_j = m_j/ρ_j`, over i and those of its
    /// neighbours that are neither failed nor softening and not across a fissure; a failed
    /// particle gets its own total stress \[Pa\]. With a fixed radius
    /// ([`Builder::nonlocal_radius`](super::Builder::nonlocal_radius)) it is that average,
    /// weighted in the reference configuration. Set against [`Self::stress`], it shows what
    /// the average does to a concentration (examples/flaw_tip.rs).
    pub fn averaged_stresses(&self) -> Vec<Stress> {
        let src = self.average_sources(&self.st.stress, &self.fr.mode);
        (0..src.len())
            .into_par_iter()
            .with_min_len(self.min_elems())
            .map(|i| {
                let failed = self.fr.mode.get(i).is_some_and(|m| m.is_failed());
                self.nonlocal_stress(i, &src, failed).0
            })
            .collect()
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
    /// effect `finish` hooks (gravity, Type I walls) and the confining pressure are included.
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
    /// modes and times, damage (crack band), and each wall's displacement and reaction. Two runs with equal digests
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
        h.f64s(self.fr.damage.iter().copied());
        for w in &self.walls {
            h.vectors(&[w.displacement(), w.reaction()]);
        }
        h.0
    }
    /// Neighbours of each particle within the kernel support (from the current list).
    pub(super) fn neighbour_counts(&self) -> Vec<u32> {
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
        type Best = (f64, usize, usize, f64, usize);
        let x = &self.st.position;
        let r2 = self.support * self.support;
        let (n0, nl) = (&self.n0, &self.nl);
        let none: Best = (
            f64::INFINITY,
            usize::MAX,
            usize::MAX,
            f64::INFINITY,
            usize::MAX,
        );
        let better = |a: Best, b: Best| {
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
