//! The passes of one step, in the order [`Simulation::step`] calls them (see `mod.rs`).

use super::pairs::Partner;
use super::{CHUNK, Simulation, TimeStep, chunks};
use crate::coupling::Coupling;
use crate::damage::{BandOnset, Softening};
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::error::{Error, Result};
use crate::failure::{FailureCriterion, FailureInput, FailureMode};
use crate::kernel::Kernel;
use crate::math::{Matrix, Stress, Vector};
use crate::neighbour::NeighbourSearch;
use crate::physics::jaumann_update;
use rayon::prelude::*;

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// Rebuild the neighbour list with radius `support + skin` when a particle may have moved
    /// into another's support since the last build (Verlet list: when twice the largest
    /// displacement exceeds the skin). Pairs in the skin have W = ∇W = 0 and contribute nothing.
    #[inline(never)]
    pub(super) fn update_neighbours(&mut self) {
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

    pub(super) fn set_geometry(&mut self, t: f64) {
        self.geometry.clear();
        self.geometry
            .extend(self.walls.iter().map(|w| w.geometry(t)));
    }

    pub(super) fn update_reactions(&mut self) {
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

    #[inline(never)]
    pub(super) fn kick(&mut self, h: f64) {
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
    #[inline(never)]
    pub(super) fn drift(&mut self, dt: f64) {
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

    pub(super) fn next_dt(&self) -> f64 {
        match self.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Courant(c) => c * self.stable_time_step(),
        }
    }

    /// The Courant-1 time step `min_i h/(c_i + |v_i| + s_i)` of the current state \[s\], with
    /// `s_i` the effects' extra signal speed (artificial viscosity: `1.2 (α c_i + β max_j
    /// |μ_ij|)`, Monaghan 1992; PHYSICS.md A.12) from the last force evaluation.
    pub fn stable_time_step(&self) -> f64 {
        // A parallel max is exact, so the step does not depend on the thread count.
        let mu = &self.de.mu_max;
        let vmax = self
            .de
            .signal_speed
            .par_iter()
            .with_min_len(self.min_elems())
            .zip(&self.st.velocity)
            .enumerate()
            .map(|(i, (&c, v))| {
                let extra = if X::SIGNAL {
                    self.effects.signal_speed(c, mu[i])
                } else {
                    0.0
                };
                c + v.length() + extra
            })
            .reduce(|| 0.0, f64::max)
            .max(self.effects.max_speed());
        self.h / vmax
    }

    pub(super) fn update_signal_speed(&mut self) {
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

    pub(super) fn apply_constraints(&mut self, t: f64) {
        if X::CONSTRAIN {
            self.effects
                .constrain(t, &self.st.position, &mut self.st.velocity);
        }
    }

    /// The smoothed deformation gradients F_i of the hourglass control, at x^n.
    #[inline(never)]
    pub(super) fn pass_deformation(&mut self) {
        let mut f = std::mem::take(&mut self.de.deformation);
        self.matrix_rows(&mut f, Self::row_deformation);
        self.de.deformation = f;
    }

    /// Correction pass (only with the corrected momentum): `B_i` at x^n, ρ^n.
    #[inline(never)]
    pub(super) fn pass_correction(&mut self) {
        let mut b = std::mem::take(&mut self.de.correction);
        self.matrix_rows(&mut b, Self::row_correction);
        self.de.correction = b;
    }

    /// `out[i] = row(self, i)` for every particle, in parallel chunks.
    fn matrix_rows(&self, out: &mut [Matrix], row: impl Fn(&Self, usize) -> Matrix + Sync) {
        out.par_chunks_mut(CHUNK)
            .with_min_len(self.min_chunks())
            .enumerate()
            .for_each(|(c, b)| {
                for (r, b) in b.iter_mut().enumerate() {
                    *b = row(self, c * CHUNK + r);
                }
            });
    }

    #[inline(never)]
    pub(super) fn pass_gradient(&mut self) {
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

    /// Particle pass A: EOS, signal speed, `P_i = σ_i/ρ_i²`, volume `V_i = m_i/ρ_i`, effect
    /// `prepare`.
    #[inline(never)]
    pub(super) fn pass_particles(&mut self, t: f64) {
        let mut p = std::mem::take(&mut self.de.pressure);
        let mut c = std::mem::take(&mut self.de.signal_speed);
        let mut pm = std::mem::take(&mut self.de.pmat);
        let mut vol = std::mem::take(&mut self.de.volume);
        let mut sc = std::mem::take(&mut self.de.scratch);
        let mut pcomp = std::mem::take(&mut self.shield.pcomp);
        if self.shield.active {
            pcomp.resize(p.len(), Matrix::ZERO);
        }
        let nch = p.len().div_ceil(CHUNK);
        let min = self.min_chunks();
        let this = &*self;
        (
            p.par_chunks_mut(CHUNK),
            c.par_chunks_mut(CHUNK),
            pm.par_chunks_mut(CHUNK),
            vol.par_chunks_mut(CHUNK),
            chunks(&mut sc, CHUNK, nch),
            chunks(&mut pcomp, CHUNK, nch),
        )
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(ch, (p, c, pm, vol, sc, pcomp))| {
                for r in 0..p.len() {
                    let i = ch * CHUNK + r;
                    let mat = &this.materials[this.de.material[i] as usize];
                    let rho = this.st.density[i];
                    vol[r] = this.de.mass[i] / rho;
                    let e = if X::ENERGY { this.st.energy[i] } else { 0.0 };
                    let pt = mat.eos.evaluate(rho, e);
                    p[r] = pt.pressure;
                    c[r] = mat.signal_speed(pt.sound_speed, rho);
                    let (pe, se) = this.carried(i, pt.pressure);
                    let sigma = se.total(pe).in_plane();
                    pm[r] = sigma * (1.0 / (rho * rho));
                    if this.shield.active {
                        // The compressive part P^c_i = −max(p, 0)/ρ² I a shielded pair keeps.
                        pcomp[r] = Matrix::IDENTITY * (-pe.max(0.0) / (rho * rho));
                    }
                    if this.corrected_momentum {
                        // P_i B_i: the corrected momentum's pair term (P_i B_i + P_j B_j)·∇W.
                        pm[r] *= this.de.correction[i];
                        if this.shield.active {
                            pcomp[r] *= this.de.correction[i];
                        }
                    }
                    if X::PREPARE {
                        let ctx = this.particle_ctx(i, t, pt.pressure);
                        this.effects.prepare(&ctx, &mut sc[r]);
                    }
                }
            });
        self.de.pressure = p;
        self.de.signal_speed = c;
        self.de.pmat = pm;
        self.de.volume = vol;
        self.de.scratch = sc;
        self.shield.pcomp = pcomp;
    }

    #[inline(never)]
    pub(super) fn pass_momentum(&mut self, t: f64) {
        let mut acc = std::mem::take(&mut self.ra.acceleration);
        let mut xs = std::mem::take(&mut self.ra.xsph);
        let mut mm = std::mem::take(&mut self.de.mu_max);
        let mut wf = std::mem::take(&mut self.ra.wall_force);
        let nw = self.walls.len();
        let nch = acc.len().div_ceil(CHUNK);
        // With the energy equation the pair accelerations are kept for the energy pass.
        let mut pa = std::mem::take(&mut self.pair_accel);
        let stride = if X::ENERGY {
            let stride = self.slot_stride();
            if pa.len() < nch * stride {
                // Head room, so that a slightly fuller list after a rebuild does not reallocate.
                pa.reserve(nch * stride * 5 / 4 - pa.len());
                pa.resize(nch * stride, Vector::ZERO);
            }
            stride
        } else {
            0
        };
        let min = self.min_chunks();
        let this = &*self;
        (
            acc.par_chunks_mut(CHUNK),
            chunks(&mut xs, CHUNK, nch),
            chunks(&mut mm, CHUNK, nch),
            chunks(&mut wf, CHUNK * nw, nch),
            chunks(&mut pa, stride, nch),
        )
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(ch, (acc, xs, mm, wf, pa))| {
                let off = &this.nl.offsets;
                let base = off[ch * CHUNK] as usize;
                for r in 0..acc.len() {
                    let i = ch * CHUNK + r;
                    let wrow = if nw > 0 {
                        let w = &mut wf[r * nw..(r + 1) * nw];
                        w.fill(Vector::ZERO);
                        w
                    } else {
                        &mut [][..]
                    };
                    let slots = if X::ENERGY {
                        &mut pa[off[i] as usize - base..off[i + 1] as usize - base]
                    } else {
                        &mut [][..]
                    };
                    let (a, x, mu) = this.row_momentum(i, t, wrow, slots);
                    acc[r] = a;
                    if X::XSPH {
                        xs[r] = x;
                    }
                    if X::SIGNAL {
                        mm[r] = mu;
                    }
                }
            });
        self.ra.acceleration = acc;
        self.ra.xsph = xs;
        self.de.mu_max = mm;
        self.ra.wall_force = wf;
        self.pair_accel = pa;
        self.pair_stride = stride;
    }

    /// Energy pass (only with [`EnergyEquation`](crate::effects::EnergyEquation); PHYSICS.md
    /// A.6): `e_i += k · (−½ Σ_j v̄_ij · a_ij)` with the same pair accelerations as the kick
    /// `v^{n+1/2} = v^{n−1/2} + k a^n` and `v̄ = (v^{n−1/2} + v^{n+1/2})/2`. Then
    /// `Σ m (½|v^{n+1/2}|² + e)` changes only by round-off: the discrete kinetic-energy change
    /// `k Σ_i m_i v̄_i·a_i` is exactly balanced pair by pair. The neighbours' `a_ij` are those the
    /// momentum pass kept; the mirror ghosts' and dummies' are evaluated again (they are the
    /// same numbers: the same state and velocities).
    #[inline(never)]
    pub(super) fn pass_energy(&mut self, kick: f64) {
        let mut e = std::mem::take(&mut self.st.energy);
        let min = self.min_elems();
        let this = &*self;
        let (v_old, v_new) = (&this.v_old, &this.st.velocity);
        let (off, pa, stride) = (&this.nl.offsets, &this.pair_accel, this.pair_stride);
        let masked = X::MASKED_PAIRS && this.effects.masked_pairs_active();
        e.par_iter_mut()
            .with_min_len(min)
            .enumerate()
            .for_each(|(i, e)| {
                let vbar = |j: usize| 0.5 * (v_old[j] + v_new[j]);
                let vi = vbar(i);
                let mut de = 0.0;
                // The slots of row i in the momentum pass's chunk layout.
                let c = i / CHUNK;
                let first = c * stride + (off[i] - off[c * CHUNK]) as usize;
                let row = this.nl.row(i);
                let masks = this.row_masks(i);
                for (&j, a) in row.iter().zip(&pa[first..first + row.len()]) {
                    let j = j as usize;
                    // The pairs the momentum pass skipped (`pairs_of`).
                    if masks && !masked && this.pair_factor(i, j) == 0.0 {
                        continue;
                    }
                    de -= 0.5 * (vi - vbar(j)).dot(*a);
                }
                this.for_each_boundary_pair(i, v_old, |p, acc| {
                    let vj = match p {
                        Partner::Real(j, _) => vbar(j),
                        Partner::Ghost(w, j) => {
                            let g = &this.geometry[w];
                            0.5 * (g.ghost_velocity(v_old[j]) + g.ghost_velocity(v_new[j]))
                        }
                        Partner::Dummy(_, d) => 0.5 * (this.dum.vel[d] + this.dum.vel_new[d]),
                    };
                    de -= 0.5 * (vi - vj).dot(acc.accel);
                });
                *e += kick * de;
            });
        self.st.energy = e;
    }

    /// Failure pass: check every intact particle on its end-of-step stress; irreversible.
    #[inline(never)]
    pub(super) fn failure_pass(&mut self) {
        let mut mode = std::mem::take(&mut self.fr.mode);
        let mut time = std::mem::take(&mut self.fr.time);
        let mut hist = std::mem::take(&mut self.fr.history);
        let mut stress = std::mem::take(&mut self.st.stress);
        let (t, dt) = (self.time, self.last_dt);
        let min = self.min_elems();
        // Total stresses at t_{n+1}, then (nonlocal) their kernel averages over intact pairs.
        let sources = if self.nonlocal_failure {
            self.average_sources(&stress, &mode)
        } else {
            Vec::new()
        };
        let averaged: Vec<(Stress, f64)> = if self.nonlocal_failure {
            let this = &*self;
            (0..stress.len())
                .into_par_iter()
                .with_min_len(min)
                .map(|i| this.nonlocal_stress(i, &sources, mode[i].is_failed()))
                .collect()
        } else {
            Vec::new()
        };
        let mut soft = std::mem::take(&mut self.fr.softening);
        let mut damage = std::mem::take(&mut self.fr.damage);
        let this = &*self;
        let each = |i: usize,
                    m: &mut FailureMode,
                    ft: &mut f64,
                    h: &mut F::History,
                    s: &mut Stress,
                    band: Option<(&mut Softening, &mut f64)>| {
            if m.is_failed() {
                // Friction: the failed particle's stress back onto its bound (the pressure the
                // nonlocal gather already holds, else from the density now: the same value).
                if let (true, Some(f)) = (C::DEGRADES, this.friction) {
                    let p = sources
                        .get(i)
                        .map_or_else(|| this.pressure(i), |o| o.pressure);
                    *s = *s * f.factor(s, p);
                }
                return;
            }
            let mat = &this.materials[this.de.material[i] as usize];
            let (sigma, p) = if this.nonlocal_failure {
                averaged[i]
            } else {
                let p = this.pressure(i);
                (s.total(p), p)
            };
            let principal = sigma.principal();
            // Strengths × s_i ⇔ stress / s_i (crate::heterogeneity); k = 1 without, which
            // leaves every value bit for bit as it is.
            let k = this.fr.strength.get(i).map_or(1.0, |s| 1.0 / s);
            let input = FailureInput {
                stress: sigma * k,
                principal: principal.scaled(k),
                pressure: p * k,
                dt,
                time: t,
            };
            let mut new = mat.failure.check(&input, h);
            if let Some((sf, d)) = band {
                // Nothing to do for a particle that neither fails nor softens: the block below
                // changes nothing unless the criterion reports failure or softening has begun,
                // so its own-stress decomposition is not computed for it (bit for bit the same).
                let active = new.is_failed() || sf.onset > 0.0;
                if let Some(cb) = this.band_of(i).filter(|_| active) {
                    // Tension softens over the band; shear too with a mode-II energy, else it
                    // fails at once. A softening particle that the criterion reports in the other
                    // mode fails at once in that mode; so does one whose measure at the onset is
                    // not positive (a custom criterion's verdict with nothing to soften from).
                    // The softening follows the particle's own stress: with the nonlocal check
                    // the average decides when it starts (and the mode), not how far it goes, so
                    // a band h_b wide still dissipates G_f (docs/fracture.md, "The relaxed
                    // packing's strength").
                    let own_stress = if this.nonlocal_failure {
                        sources[i].stress.principal()
                    } else {
                        principal
                    };
                    let tau = 0.5 * (own_stress.major - own_stress.minor);
                    if this.nonlocal_failure
                        && sf.onset == 0.0
                        && new == FailureMode::Tensile
                        && own_stress.major <= 0.0
                    {
                        // The average is in tension, the particle is not: nothing to soften
                        // from yet, so it waits (rather than failing at once).
                        new = FailureMode::Intact;
                    }
                    if sf.onset == 0.0 {
                        if new == FailureMode::Tensile && own_stress.major > 0.0 {
                            // σ_0: the own stress, or the stress the check judged (the same
                            // stress without the nonlocal check); a judged major stress that
                            // is not positive leaves nothing to soften from.
                            sf.onset = match this.band_onset {
                                BandOnset::Own => own_stress.major,
                                BandOnset::Checked => principal.major.max(0.0),
                            };
                        } else if new == FailureMode::Shear
                            && tau > 0.0
                            && cb.shear_fracture_energy().is_some()
                        {
                            sf.onset = tau;
                            sf.shear = true;
                        }
                    }
                    let (own, other) = if sf.shear {
                        (FailureMode::Shear, FailureMode::Tensile)
                    } else {
                        (FailureMode::Tensile, FailureMode::Shear)
                    };
                    if sf.onset > 0.0 && new != other {
                        let measure = if sf.shear { tau } else { own_stress.major };
                        sf.peak = sf.peak.max(measure).max(sf.onset);
                        *d = cb.damage_of(sf, this.dx);
                        new = if *d >= 1.0 { own } else { FailureMode::Intact };
                    }
                }
                // Failed, softening or not (a material without a band fails at once).
                if new.is_failed() {
                    *d = 1.0;
                }
            }
            if new.is_failed() {
                *m = new;
                *ft = t;
                if C::DEGRADES {
                    // A degraded particle carries no deviatoric stress from now on, or with
                    // friction at most μ_r p.
                    *s = match this.friction {
                        Some(f) => *s * f.factor(s, this.pressure(i)),
                        None => Stress::ZERO,
                    };
                }
            }
        };
        let rows = mode
            .par_iter_mut()
            .with_min_len(min)
            .zip(time.par_iter_mut())
            .zip(hist.par_iter_mut())
            .zip(stress.par_iter_mut())
            .enumerate();
        if !this.crack_bands.is_empty() {
            rows.zip(soft.par_iter_mut().zip(damage.par_iter_mut()))
                .for_each(|((i, (((m, ft), h), s)), (sf, d))| each(i, m, ft, h, s, Some((sf, d))));
        } else {
            rows.for_each(|(i, (((m, ft), h), s))| each(i, m, ft, h, s, None));
        }
        self.fr.softening = soft;
        self.fr.damage = damage;
        self.st.stress = stress;
        self.fr.mode = mode;
        self.fr.time = time;
        self.fr.history = hist;
    }

    /// What each particle brings to the nonlocal check's kernel averages
    /// ([`Self::averaged_stress`]), from the deviatoric stresses `stress` and failure modes
    /// `mode` (empty without a failure criterion: every particle is then admitted) and the
    /// current positions, densities, pressures and damage.
    pub(super) fn average_sources(
        &self,
        stress: &[Stress],
        mode: &[FailureMode],
    ) -> Vec<AverageSource> {
        let (x, rho, mass, damage) = (
            &self.st.position,
            &self.st.density,
            &self.de.mass,
            &self.fr.damage,
        );
        (0..stress.len())
            .into_par_iter()
            .with_min_len(self.min_elems())
            .map(|i| {
                let p = self.pressure(i);
                AverageSource {
                    x: x[i],
                    mass: mass[i],
                    density: rho[i],
                    stress: stress[i].total(p),
                    pressure: p,
                    // Softening neighbours are left out too: their stored (effective) stress
                    // grows as their crack opens, and averaged in it would start their
                    // neighbours softening — the damage would spread as a cloud
                    // (docs/fracture.md, "The relaxed packing's strength").
                    admitted: !mode.get(i).is_some_and(|m| m.is_failed())
                        && !damage.get(i).is_some_and(|&d| d > 0.0),
                }
            })
            .collect()
    }

    /// The total stress and pressure the nonlocal check reads for particle i: its kernel
    /// average ([`Self::averaged_stress`]), or its own when it has `failed` (a failed particle is
    /// not checked again: no average needed).
    pub(super) fn nonlocal_stress(
        &self,
        i: usize,
        src: &[AverageSource],
        failed: bool,
    ) -> (Stress, f64) {
        if failed {
            (src[i].stress, src[i].pressure)
        } else {
            self.averaged_stress(i, src)
        }
    }

    /// The kernel average of the total stress (and pressure) of the intact particles in i's
    /// neighbourhood, i included (`Builder::nonlocal_failure`): `Σ_j V_j σ_j W_ij / Σ_j V_j W_ij`
    /// with `V_j = m_j/ρ_j`, over the neighbours that are neither failed nor softening (D = 0,
    /// [`AverageSource::admitted`]) and not across a cut.
    ///
    /// With a fixed radius ℓ ([`Builder::nonlocal_radius`](super::Builder::nonlocal_radius))
    /// the sum runs over the reference-configuration weights instead
    /// ([`Self::wide_averaged_stress`]).
    fn averaged_stress(&self, i: usize, src: &[AverageSource]) -> (Stress, f64) {
        if let Some(t) = &self.wide {
            return self.wide_averaged_stress(t, i, src);
        }
        let me = &src[i];
        let mut sum = WeightedSum::of(me, self.kernel.w(0.0, self.h) * me.mass / me.density);
        let cuts = self.cuts_near(i);
        for &j in self.nl.row(i) {
            let j = j as usize;
            let o = &src[j];
            if !o.admitted || (!cuts.is_empty() && self.crosses_any(cuts, i, j)) {
                continue;
            }
            sum.add(
                o,
                self.kernel.w((me.x - o.x).length(), self.h) * o.mass / o.density,
            );
        }
        sum.mean()
    }

    /// The numerical-health check: the first non-finite velocity, position, density, stress or
    /// energy ([`Error::NonFinite`]), else the first particle outside the domain
    /// ([`Error::ParticleEscaped`]).
    #[inline(never)]
    pub(super) fn check_health(&self) -> Result<()> {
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

/// One particle's share of the nonlocal check's kernel average (`averaged_stress`), gathered
/// once per failure pass so that the pair loop reads one record per neighbour.
#[derive(Clone, Copy)]
pub(super) struct AverageSource {
    /// Position x_j at t_{n+1} \[m\].
    x: Vector,
    /// Mass m_j \[kg\].
    mass: f64,
    /// Density ρ_j \[kg/m³\].
    density: f64,
    /// Total stress σ_j = s_j − p_j I at t_{n+1} \[Pa\].
    pub(super) stress: Stress,
    /// Pressure p_j \[Pa\].
    pub(super) pressure: f64,
    /// Whether j enters its neighbours' averages: neither failed nor softening (D = 0).
    pub(super) admitted: bool,
}

/// The running sums of a weighted stress average: `Σ w σ`, `Σ w p` and `Σ w`, in the order the
/// terms are added (the kernel average and the fixed-radius one share it).
pub(super) struct WeightedSum {
    stress: Stress,
    pressure: f64,
    weight: f64,
}

impl WeightedSum {
    /// The sums holding one term, `o` with weight `w`.
    #[inline]
    pub(super) fn of(o: &AverageSource, w: f64) -> Self {
        Self {
            stress: o.stress * w,
            pressure: o.pressure * w,
            weight: w,
        }
    }

    /// Add `o` with weight `w`.
    #[inline]
    pub(super) fn add(&mut self, o: &AverageSource, w: f64) {
        self.stress += o.stress * w;
        self.pressure += o.pressure * w;
        self.weight += w;
    }

    /// The weighted means `(σ̄, p̄)`.
    #[inline]
    pub(super) fn mean(self) -> (Stress, f64) {
        (
            self.stress * (1.0 / self.weight),
            self.pressure / self.weight,
        )
    }
}
