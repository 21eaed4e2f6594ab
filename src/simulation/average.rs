//! The nonlocal check's average over a fixed physical radius ℓ ([`Builder::nonlocal_radius`]).
//!
//! `σ̄_i = Σ_j w_ij σ_j / Σ_j w_ij` with `w_ij = W(|X_i − X_j|, ℓ/S) V⁰_j` (S the kernel's
//! support in units of h, so the weights vanish at r = ℓ), over i itself and the intact,
//! non-softening particles j whose reference positions X lie closer than ℓ and whose bond does
//! not cross a fissure. The weights are taken once, in the reference configuration (positions
//! and volumes `V⁰_j = m_j/ρ_j` at the start), as nonlocal damage models define their average
//! over the undeformed body (Pijaudier-Cabot & Bažant 1987; Jirásek 1998): the averaging length
//! is then a property of the material, the same in metres whatever Δx, rather than the
//! kernel's support 2h, which shrinks with Δx.
//!
//! [`Builder::nonlocal_radius`]: super::Builder::nonlocal_radius

use super::Simulation;
use super::builder::NearFissures;
use super::passes::{AverageSource, WeightedSum};
use crate::coupling::Coupling;
use crate::effects::Effect;
use crate::eos::EquationOfState;
use crate::error::{Error, Result};
use crate::failure::FailureCriterion;
use crate::fissure::Fissure;
use crate::kernel::Kernel;
use crate::math::{Stress, Vector};
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch};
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
    /// The fixed-radius weights for radius `radius` from the state at the start (`None` when
    /// nothing can fail: no failure pass reads them); refused ([`Error::InvalidParameter`]
    /// naming `nonlocal_radius`) without the nonlocal check (`nonlocal`) or with ℓ not above
    /// Δx (the average would be the particle's own stress).
    pub(super) fn wide_average(&self, radius: f64, nonlocal: bool) -> Result<Option<WideAverage>> {
        let refuse = |reason| Error::InvalidParameter {
            name: "nonlocal_radius",
            value: radius,
            reason,
        };
        if !nonlocal {
            return Err(refuse(
                "needs the nonlocal failure check (nonlocal_failure)",
            ));
        }
        if !(radius.is_finite() && radius > self.dx) {
            return Err(refuse("must be finite and larger than dx"));
        }
        if !F::ACTIVE {
            return Ok(None);
        }
        let n = self.de.mass.len() as f64;
        if wide_average_bytes(n, radius, self.dx) > 0.8 * crate::memory::available_memory() {
            return Err(refuse(
                "its weights would not fit in the memory available (about n · π ℓ²/Δx² entries of 32 B while they are built)",
            ));
        }
        let volume: Vec<f64> = self
            .de
            .mass
            .iter()
            .zip(&self.st.density)
            .map(|(m, rho)| m / rho)
            .collect();
        Ok(Some(WideAverage::new(
            &self.kernel,
            radius,
            &self.de.initial_position,
            &volume,
            &self.cuts,
        )))
    }

    /// The fixed-radius average of the total stress and pressure for particle i over `t`:
    /// i itself and its admitted neighbours ([`AverageSource`]'s rule).
    #[inline]
    pub(super) fn wide_averaged_stress(
        &self,
        t: &WideAverage,
        i: usize,
        src: &[AverageSource],
    ) -> (Stress, f64) {
        let mut sum = WeightedSum::of(&src[i], t.own(i));
        let (index, weight) = t.row(i);
        for (&j, &w) in index.iter().zip(weight) {
            let o = &src[j as usize];
            if o.admitted {
                sum.add(o, w);
            }
        }
        sum.mean()
    }
}

/// Bytes the nonlocal check's fixed-radius weights ([`super::Builder::nonlocal_radius`]) add to
/// a run of `n` particles at spacing `dx` \[m\] with radius `radius` \[m\]: about `π ℓ²/Δx²`
/// entries of 12 B per particle, and at set-up the neighbour list and per-row lists they are
/// built from (20 B per entry more). A row holds at most the n − 1 other particles, however
/// large the radius.
pub(crate) fn wide_average_bytes(n: f64, radius: f64, dx: f64) -> f64 {
    let entries = (std::f64::consts::PI * (radius / dx).powi(2)).min(n);
    n * entries * (12.0 + 20.0)
}

/// The weights of the fixed-radius average, one CSR row per particle (its neighbours, i
/// itself apart). About `π ℓ²/Δx²` entries per row at 12 B each, and 8 B per row.
#[derive(Clone, Debug, Default)]
pub(super) struct WideAverage {
    /// Row i's entries are `offsets[i]..offsets[i + 1]` (usize: a table may hold more than
    /// 2³² entries).
    offsets: Vec<usize>,
    /// Neighbour index j of each entry.
    index: Vec<u32>,
    /// `w_ij = W(|X_ij|, ℓ/S) V⁰_j` of each entry \[1\].
    weight: Vec<f64>,
    /// `w_ii = W(0, ℓ/S) V⁰_i`.
    own: Vec<f64>,
}

impl WideAverage {
    /// The weights for reference positions `x`, volumes `volume` \[m²\] and `fissures` (a pair
    /// whose bond crosses one is left out), with the kernel `kernel` scaled to support `radius`.
    pub fn new<K: Kernel>(
        kernel: &K,
        radius: f64,
        x: &[Vector],
        volume: &[f64],
        fissures: &[Fissure],
    ) -> Self {
        let mut list = NeighbourList::default();
        CellList::default().build(x, radius, &mut list);
        let h = radius / K::SUPPORT;
        let near = NearFissures::new(x, fissures, radius);
        let rows: Vec<Vec<(u32, f64)>> = (0..x.len())
            .into_par_iter()
            .map(|i| {
                let cuts = near.row(i);
                list.row(i)
                    .iter()
                    .filter(|&&j| {
                        !cuts
                            .iter()
                            .any(|&k| fissures[k as usize].crosses(x[i], x[j as usize]))
                    })
                    .map(|&j| {
                        let j_ = j as usize;
                        (j, kernel.w((x[i] - x[j_]).length(), h) * volume[j_])
                    })
                    .filter(|&(_, w)| w > 0.0)
                    .collect()
            })
            .collect();
        let mut out = WideAverage {
            offsets: Vec::with_capacity(x.len() + 1),
            index: Vec::new(),
            weight: Vec::new(),
            own: volume.iter().map(|v| kernel.w(0.0, h) * v).collect(),
        };
        out.offsets.push(0);
        for row in rows {
            for (j, w) in row {
                out.index.push(j);
                out.weight.push(w);
            }
            out.offsets.push(out.index.len());
        }
        out
    }

    /// Row i: its neighbours' indices and weights.
    #[inline]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let (a, b) = (self.offsets[i], self.offsets[i + 1]);
        (&self.index[a..b], &self.weight[a..b])
    }

    /// i's own weight `w_ii`.
    #[inline]
    pub fn own(&self, i: usize) -> f64 {
        self.own[i]
    }
}
