//! Saving and restoring a [`Simulation`]'s dynamic state (checkpoint/restart).
//!
//! What a step carries into the next, and so what a checkpoint holds: time, step count, the
//! last time step (the kick uses ½(dt_{n−1} + dt_n)), x, v, ρ, S, e, failure modes, failure
//! times, criterion histories and the crack band's softening records and damage, the signal speeds of the last particle pass and the largest
//! viscous |μ_ij| of the last force evaluation (the next time step is chosen from them), the
//! positions at the last neighbour build and the rebuild count
//! (the Verlet list is rebuilt from exactly those positions, so its pair order, and with it
//! every sum, is the same), and each wall's point, displacement and reaction. Everything else
//! (masses, initial positions, materials, effects, fissure cuts, the build-time neighbour
//! counts) is rebuilt identically from the set-up; everything derived within a step (rates,
//! kernel gradients, P_i, wall geometry) is recomputed before it is read.

use super::Simulation;
use crate::checkpoint::{CheckpointError, Decoder, Encoder};
use crate::coupling::Coupling;
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::failure::FailureCriterion;
use crate::kernel::Kernel;
use crate::math::Vector;
use crate::neighbour::NeighbourSearch;

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// Append the dynamic state to a checkpoint payload (see `src/simulation/persist.rs` for
    /// what that is). [`Simulation::restore_state`] on a simulation built the same way gives
    /// back a simulation that steps to bitwise the same states as this one.
    ///
    /// # Errors
    /// [`CheckpointError::Encode`] only when a custom criterion's history cannot be written.
    pub fn save_state(&self, e: &mut Encoder) -> Result<(), CheckpointError> {
        e.put(&self.time)?
            .put(&self.step)?
            .put(&self.last_dt)?
            .put(&self.rebuilds)?
            .put(&self.st.position)?
            .put(&self.st.velocity)?
            .put(&self.st.density)?
            .put(&self.st.stress)?
            .put(&self.st.energy)?
            .put(&self.fr.mode)?
            .put(&self.fr.time)?
            .put(&self.fr.history)?
            .put(&self.fr.softening)?
            .put(&self.fr.damage)?
            .put(&self.de.signal_speed)?
            .put(&self.de.mu_max)?
            .put(&self.x_build)?;
        e.put(&self.walls.len())?;
        for w in &self.walls {
            e.put(&(w.point(), w.displacement(), w.reaction()))?;
        }
        Ok(())
    }

    /// Replace the dynamic state with one written by [`Simulation::save_state`] from a
    /// simulation built the same way (same specimen, plug-ins, effects and walls).
    ///
    /// # Errors
    /// [`CheckpointError::Mismatch`] when a count (particles, walls, energy or failure state)
    /// differs from this simulation's, [`CheckpointError::Malformed`] when the bytes do not
    /// decode. On error the simulation is unchanged.
    pub fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        let n = self.len();
        let time: f64 = d.get()?;
        let step: u64 = d.get()?;
        let last_dt: f64 = d.get()?;
        let rebuilds: u64 = d.get()?;
        let position: Vec<Vector> = d.vec_of_len("particle", n)?;
        let velocity: Vec<Vector> = d.vec_of_len("velocity", n)?;
        let density: Vec<f64> = d.vec_of_len("density", n)?;
        let stress: Vec<crate::Stress> = d.vec_of_len("stress", n)?;
        let energy: Vec<f64> = d.vec_of_len("specific energy", self.st.energy.len())?;
        let mode = d.vec_of_len("failure mode", self.fr.mode.len())?;
        let ftime = d.vec_of_len("failure time", self.fr.time.len())?;
        let history = d.vec_of_len("failure history", self.fr.history.len())?;
        let softening: Vec<crate::damage::Softening> =
            d.vec_of_len("crack-band softening", self.fr.softening.len())?;
        let damage: Vec<f64> = d.vec_of_len("damage", self.fr.damage.len())?;
        let signal: Vec<f64> = d.vec_of_len("signal speed", n)?;
        let mu_max: Vec<f64> = d.vec_of_len("viscous signal", self.de.mu_max.len())?;
        let x_build: Vec<Vector> = d.vec_of_len("neighbour-build position", n)?;
        let walls: usize = d.get()?;
        if walls != self.walls.len() {
            return Err(CheckpointError::mismatch(
                "wall count",
                self.walls.len(),
                walls,
            ));
        }
        let mut wall_state: Vec<(Vector, Vector, Vector)> = Vec::with_capacity(walls);
        for _ in 0..walls {
            wall_state.push(d.get()?);
        }
        if !(time.is_finite() && last_dt.is_finite()) {
            return Err(d.malformed(format!("time {time} or time step {last_dt} is not finite")));
        }
        // A checkpoint is only ever written from a state that passed the health check; refuse
        // anything else here (a crafted file), before it reaches the neighbour search.
        let (lo, hi) = self.domain;
        let inside = |p: &Vector| p.is_finite() && p.cmpge(lo).all() && p.cmple(hi).all();
        let healthy = |i: usize| {
            inside(&position[i])
                && inside(&x_build[i])
                && velocity[i].is_finite()
                && density[i].is_finite()
                && density[i] > 0.0
                && stress[i].is_finite()
                && signal[i].is_finite()
                && mu_max.get(i).is_none_or(|m| m.is_finite())
                && energy.get(i).is_none_or(|e| e.is_finite())
                && damage.get(i).is_none_or(|d| (0.0..=1.0).contains(d))
                && softening
                    .get(i)
                    .is_none_or(|s| s.onset.is_finite() && s.peak.is_finite() && s.onset >= 0.0)
        };
        if let Some(i) = (0..n).find(|&i| !healthy(i)) {
            return Err(d.malformed(format!(
                "particle {i} has a non-finite or out-of-domain value"
            )));
        }
        self.time = time;
        self.step = step;
        self.last_dt = last_dt;
        self.rebuilds = rebuilds;
        self.st.position = position;
        self.st.velocity = velocity;
        self.st.density = density;
        self.st.stress = stress;
        self.st.energy = energy;
        self.fr.mode = mode;
        self.fr.time = ftime;
        self.fr.history = history;
        self.fr.softening = softening;
        self.fr.damage = damage;
        self.de.signal_speed = signal;
        self.de.mu_max = mu_max;
        self.x_build = x_build;
        for (w, (point, displacement, reaction)) in self.walls.iter_mut().zip(wall_state) {
            w.restore(point, displacement, reaction);
        }
        // The list the original run was stepping with: built from the same positions.
        self.search
            .build(&self.x_build, self.support + self.skin, &mut self.nl);
        Ok(())
    }
}
