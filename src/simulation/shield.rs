//! The three-point crack shielding's pass ([`crate::shielding`]): the factor s_ij of every
//! neighbour slot at x^n, from the damage of the last failure pass.

use super::{CHUNK, Simulation, chunks};
use crate::coupling::Coupling;
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::failure::FailureCriterion;
use crate::kernel::Kernel;
use crate::neighbour::NeighbourSearch;
use crate::shielding::pair_factor;
use rayon::prelude::*;

/// Damaged neighbours a row keeps on the stack; a row with more is walked twice.
const MAX_DAMAGED: usize = 96;

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// Damage d_k of particle k as the shielding sees it: 1 when failed (a crack band's particle
    /// once fully open), else 0 — a softening particle does not shield ([`crate::shielding`]).
    #[inline]
    pub(super) fn shield_damage(&self, k: usize) -> f64 {
        if self.fracture_on() && self.fr.mode[k].is_failed() {
            1.0
        } else {
            0.0
        }
    }

    /// Slots per chunk of [`CHUNK`] rows in a per-slot array laid out chunk by chunk (the
    /// largest chunk's slot count): chunk c holds its slots at
    /// `c · stride + (offsets[i] − offsets[c · CHUNK])`.
    pub(super) fn slot_stride(&self) -> usize {
        let off = &self.nl.offsets;
        let n = self.st.position.len();
        (0..n.div_ceil(CHUNK))
            .map(|c| (off[((c + 1) * CHUNK).min(n)] - off[c * CHUNK]) as usize)
            .max()
            .unwrap_or(0)
    }

    /// The shielding factors of row i's slots, when the row has one below 1.
    #[inline]
    pub(super) fn shield_row(&self, i: usize) -> Option<&[f32]> {
        if !self.shield.on || !self.shield.row[i] {
            return None;
        }
        let c = i / CHUNK;
        let off = &self.nl.offsets;
        let start = c * self.shield.stride + (off[i] - off[c * CHUNK]) as usize;
        Some(&self.shield.slot[start..start + (off[i + 1] - off[i]) as usize])
    }

    /// s_ij for every slot of every row ([`crate::shielding`]).
    #[inline(never)]
    pub(super) fn pass_shielding(&mut self) {
        let n = self.st.position.len();
        let nch = n.div_ceil(CHUNK);
        let stride = self.slot_stride();
        let mut slot = std::mem::take(&mut self.shield.slot);
        if slot.len() < nch * stride {
            // Head room, so that a slightly fuller list after a rebuild does not reallocate.
            slot.reserve(nch * stride * 5 / 4 - slot.len());
            slot.resize(nch * stride, 1.0);
        }
        let mut row = std::mem::take(&mut self.shield.row);
        row.resize(n, false);
        let min = self.min_chunks();
        let this = &*self;
        (row.par_chunks_mut(CHUNK), chunks(&mut slot, stride, nch))
            .into_par_iter()
            .with_min_len(min)
            .enumerate()
            .for_each(|(c, (rows, slots))| {
                let off = &this.nl.offsets;
                let base = off[c * CHUNK] as usize;
                for (r, flag) in rows.iter_mut().enumerate() {
                    let i = c * CHUNK + r;
                    let s = &mut slots[off[i] as usize - base..off[i + 1] as usize - base];
                    *flag = this.row_shielding(i, s);
                }
            });
        self.shield.slot = slot;
        self.shield.row = row;
        self.shield.stride = stride;
    }

    /// Fill `out` with s_ij for row i's slots; `true` if one is below 1. The geometry of a pair
    /// is evaluated from its lower index and the minimum does not depend on the order of the
    /// shielding particles, so s_ij = s_ji bit for bit.
    fn row_shielding(&self, i: usize, out: &mut [f32]) -> bool {
        let x = &self.st.position[..];
        let row = self.nl.row(i);
        let sup2 = self.support * self.support;
        let mut damaged = [0u32; MAX_DAMAGED];
        let mut nd = 0usize;
        let mut overflow = false;
        for &k in row {
            let ku = k as usize;
            if self.shield_damage(ku) > 0.0 && (x[ku] - x[i]).length_squared() < sup2 {
                if nd < MAX_DAMAGED {
                    damaged[nd] = k;
                    nd += 1;
                } else {
                    overflow = true;
                }
            }
        }
        if nd == 0 {
            out.fill(1.0);
            return false;
        }
        let list: &[u32] = if overflow { row } else { &damaged[..nd] };
        let mut cut = false;
        for (s, &j) in out.iter_mut().zip(row) {
            let j = j as usize;
            let (a, b) = if i < j { (i, j) } else { (j, i) };
            let mut f = 1.0f64;
            if (x[j] - x[i]).length_squared() < sup2 {
                for &k in list {
                    let k = k as usize;
                    if k == j {
                        continue;
                    }
                    let d = self.shield_damage(k);
                    if d == 0.0
                        || (x[k] - x[i]).length_squared() >= sup2
                        || (x[k] - x[j]).length_squared() >= sup2
                    {
                        continue;
                    }
                    f = f.min(pair_factor(x[a], x[b], x[k], d, self.dx));
                }
            }
            *s = f as f32;
            cut |= f < 1.0;
        }
        cut
    }
}
