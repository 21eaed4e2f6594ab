//! Crack analytics: the cracks of a failure map measured as a rock mechanician reads them off a
//! test — where each crack started, at what load, which way it grew, how long and how wide it
//! is, whether and how flaws coalesced — and the stress thresholds of the curve.
//!
//! Everything is computed after the run from the failure map (reference positions, modes and
//! failure times; failure is irreversible, so the map at any earlier time is the set of particles
//! failed by then) and the run's samples, for any simulation ([`FailureMap::of`] on a
//! [`SimulationView`], a user's own criterion included).
//!
//! **Definitions** (Δx the particle spacing, h the smoothing length, load axis +y):
//!
//! - A **crack** is a connected set of failed particles (tensile or shear; pre-existing ones are
//!   the flaws), two failed particles being adjacent when their reference positions are within
//!   `link_over_dx · Δx` (default 1.5 Δx: the lattice neighbours and diagonals of a square
//!   lattice, the first ring of a hexagonal one), with at least `min_size` particles (default 3).
//! - Its **length** is the geodesic diameter through the set plus Δx (module `measure`), its
//!   **width** the area (particles × Δx²) over the length, in Δx; its **orientation** the angle of
//!   its principal axis from the load axis, in (−90°, 90°], positive when it leans towards +x going
//!   up; a set shorter than `blob_aspect` (3) widths is a **blob**, not a crack.
//! - It **touches** a flaw tip when a particle lies within `tip_over_h · h` (default 2h) of it, a
//!   flaw when within that of its segment, a face of the specimen when a particle on the
//!   specimen's surface (away from the flaws) belongs to it. A scene sets `tip_over_h` to
//!   r_d/h + 1 for a deleted flaw of PDSM radius r_d, so the zone reaches h past the flaw's
//!   surface whatever its aperture.
//! - It **appeared** at the first sample by which `min_size` of its particles had failed,
//!   connected.
//! - A **tip**'s crack is the crack of the first particle to fail in the tip's zone; its
//!   initiation load is the curve's y at that sample; its **initiation angle** the angle between
//!   the flaw's outward direction at the tip and the direction from the tip to the centroid of the
//!   crack's particles within a quarter flaw length of the tip (0° continues the flaw, 70.5° is the
//!   maximum-tangential-stress kink of a closed flaw); its **far direction** the principal axis of
//!   the crack's particles beyond half a flaw length from the tip, from the load axis, at the end
//!   and, for the wing as grown, at the peak (the particles failed by the peak that connect to
//!   the tip's zone); its length the geodesic distance from the tip to the farthest particle of
//!   its crack (at the end, at the peak and when the load first reached 90 % of the peak).
//! - Under a crack band, a crack's **energy** is what its particles and its softening fringe
//!   (the softening particles whose nearest crack particle within 2h is its) dissipated by the
//!   stage; per unit crack length it is the energy per unit crack area to set against G_f
//!   ([`StageEnergy`]). What is in no crack's fringe is diffuse.
//! - Two flaws (or a flaw and a face) **coalesce** at the first sample at which one crack touches
//!   both; the bridge is the geodesic path through that crack between the two, tensile (≥ 70 % of
//!   its particles failed in tension), shear (≤ 30 %) or mixed.
//!
//! ```
//! use iksph::cracks::{CrackOptions, FailureMap, analyse};
//! use iksph::failure::FailureMode;
//! use iksph::loading::{Record, Sample};
//! use iksph::Vector;
//! // A straight band of 40 × 2 failed particles in an intact plate of 60 × 20.
//! let dx = 1e-3;
//! let mut x = Vec::new();
//! let mut modes = Vec::new();
//! for j in 0..20 {
//!     for i in 0..60 {
//!         x.push(Vector::new(i as f64 * dx, j as f64 * dx));
//!         let band = (10..50).contains(&i) && (9..11).contains(&j);
//!         modes.push(if band { FailureMode::Tensile } else { FailureMode::Intact });
//!     }
//! }
//! let times: Vec<f64> = modes.iter().map(|m| if m.is_failed() { 1.0 } else { f64::NAN }).collect();
//! let map = FailureMap { positions: &x, modes: &modes, times: &times, dx, h: 1.2 * dx };
//! let record = Record { samples: vec![Sample { time: 1.0, stress: 1e6, ..Sample::default() }], ..Record::default() };
//! let report = analyse(&map, &[], &record, &CrackOptions::default(), false);
//! let crack = &report.cracks[0];
//! assert!((crack.length_m / 0.04 - 1.0).abs() < 0.05);
//! assert!((crack.width_dx - 2.0).abs() < 0.1);
//! assert!((crack.orientation_deg.abs() - 90.0).abs() < 1.0); // horizontal
//! ```

mod energy;
mod features;
mod graph;
mod measure;
mod paths;
mod thresholds;

pub use energy::StageEnergy;
pub use features::{Face, Feature};
pub use paths::connects;
pub use thresholds::{Thresholds, thresholds};

use crate::failure::FailureMode;
use crate::fissure::{Fissure, Pdsm, PdsmAction};
use crate::loading::{Record, Sample};
use crate::math::Vector;
use crate::simulation::SimulationView;
use features::{Zones, zones};
use graph::{UnionFind, farthest, geodesic, neighbours};
use measure::{axis_from_vertical, principal_direction, shape};
use serde::Serialize;

/// Settings of the segmentation (see the [module docs](self)).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct CrackOptions {
    /// Sets with fewer failed particles are ignored (default 3).
    pub min_size: usize,
    /// Adjacency radius of failed particles in the reference configuration, in Δx (default 1.5).
    pub link_over_dx: f64,
    /// Radius of a flaw tip's zone (and half-width of a flaw's), in h (default 2: h past the
    /// surface of a flaw deleted with PDSM's default radius h).
    pub tip_over_h: f64,
    /// A set shorter than this many widths is a blob (default 3).
    pub blob_aspect: f64,
}

impl Default for CrackOptions {
    fn default() -> Self {
        Self {
            min_size: 3,
            link_over_dx: 1.5,
            tip_over_h: 2.0,
            blob_aspect: 3.0,
        }
    }
}

impl CrackOptions {
    /// The default options with a flaw tip's zone reaching h past the surface of the flaws that
    /// `pdsm` seeds, for smoothing length `h` \[m\]: `tip_over_h` = r_d/h + 1 where PDSM deletes
    /// or flags the flaw's particles (the surface of the slot, of aperture 2 r_d, lies r_d from
    /// the segment), 2 where it cuts bonds (no aperture). With PDSM's default r_d = h both are
    /// the default 2. A wing starts at the slot's surface, so a zone narrower than r_d + h
    /// attaches no crack to the tip of a wide slot.
    ///
    /// ```
    /// use iksph::{cracks::CrackOptions, fissure::{Pdsm, PdsmAction}};
    /// let h = 1.3e-3;
    /// assert_eq!(CrackOptions::for_pdsm(&Pdsm::new(h), h), CrackOptions::default());
    /// assert_eq!(CrackOptions::for_pdsm(&Pdsm::new(2.0 * h), h).tip_over_h, 3.0);
    /// let cut = Pdsm::new(2.0 * h).with_action(PdsmAction::Cut);
    /// assert_eq!(CrackOptions::for_pdsm(&cut, h).tip_over_h, 2.0);
    /// ```
    pub fn for_pdsm(pdsm: &Pdsm, h: f64) -> Self {
        let tip_over_h = match pdsm.action {
            PdsmAction::Cut => 2.0,
            PdsmAction::Delete | PdsmAction::Flag => pdsm.radius / h + 1.0,
        };
        Self {
            tip_over_h,
            ..Self::default()
        }
    }
}

/// The failure map of a run: reference positions, modes, failure times (NaN where intact), Δx
/// and h.
#[derive(Copy, Clone, Debug)]
pub struct FailureMap<'a> {
    /// Reference (initial) positions \[m\].
    pub positions: &'a [Vector],
    /// Failure modes.
    pub modes: &'a [FailureMode],
    /// Failure times \[s\] (NaN for intact particles).
    pub times: &'a [f64],
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Smoothing length \[m\].
    pub h: f64,
}

impl<'a> FailureMap<'a> {
    /// The failure map of a simulation now; `None` when it holds no failure state.
    pub fn of(sim: &'a dyn SimulationView) -> Option<Self> {
        Some(Self {
            positions: sim.initial_positions(),
            modes: sim.failure_modes()?,
            times: sim.failure_times()?,
            dx: sim.spacing(),
            h: sim.smoothing_length(),
        })
    }
    /// Particle i failed (tensile or shear; not pre-existing) by time `by` \[s\].
    pub(crate) fn failed(&self, i: usize, by: f64) -> bool {
        matches!(self.modes[i], FailureMode::Tensile | FailureMode::Shear) && self.times[i] <= by
    }
}

/// A failure map that owns its arrays: what [`FailureMap`] borrows from a simulation, kept after
/// the simulation is gone (a scene run hands it back in
/// [`RunOutcome::failures`](crate::scene::RunOutcome::failures)).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FailureState {
    /// Reference (initial) positions \[m\].
    pub positions: Vec<Vector>,
    /// Failure modes.
    pub modes: Vec<FailureMode>,
    /// Failure times \[s\] (NaN for intact particles).
    pub times: Vec<f64>,
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Smoothing length \[m\].
    pub h: f64,
}

impl FailureState {
    /// A copy of a simulation's failure map now; `None` when it holds no failure state.
    pub fn of(sim: &dyn SimulationView) -> Option<Self> {
        let m = FailureMap::of(sim)?;
        Some(Self {
            positions: m.positions.to_vec(),
            modes: m.modes.to_vec(),
            times: m.times.to_vec(),
            dx: m.dx,
            h: m.h,
        })
    }
    /// The borrowed view the analytics take.
    pub fn map(&self) -> FailureMap<'_> {
        FailureMap {
            positions: &self.positions,
            modes: &self.modes,
            times: &self.times,
            dx: self.dx,
            h: self.h,
        }
    }
}

/// One crack (a connected set of failed particles, see the [module docs](self)).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Crack {
    /// Number, by appearance (0 first); a crack at an earlier stage has the number of the
    /// crack it is part of at the end.
    pub id: usize,
    /// Particles.
    pub particles: usize,
    /// Of which failed in tension.
    pub tensile: usize,
    /// Of which failed in shear.
    pub shear: usize,
    /// Length \[m\].
    pub length_m: f64,
    /// Mean width (area / length) in Δx.
    pub width_dx: f64,
    /// Principal axis from the load axis \[°\], in (−90, 90].
    pub orientation_deg: f64,
    /// Centroid (reference configuration) \[m\].
    pub centroid_m: [f64; 2],
    /// The ends of its length \[m\].
    pub ends_m: [[f64; 2]; 2],
    /// Shorter than `blob_aspect` widths: a blob, not a crack.
    pub blob: bool,
    /// Flaw tips, flaws and faces it touches.
    pub touches: Vec<Feature>,
    /// The sample by which it appeared.
    pub appeared: Option<Sample>,
    /// Energy the crack band dissipated in it and its softening fringe \[J/m\]
    /// ([`StageEnergy`]); `None` where the stage's snapshot holds no dissipated
    /// energies (no crack band, or no snapshot at that time).
    pub fracture_energy_j_per_m: Option<f64>,
}

/// What grew from one flaw tip.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Tip {
    /// Fissure index.
    pub fissure: usize,
    /// 0: the fissure's `a` end, 1: its `b` end.
    pub end: usize,
    /// The tip \[m\].
    pub position_m: [f64; 2],
    /// The id of the crack growing from it.
    pub crack: Option<usize>,
    /// The sample of its first failure.
    pub initiation: Option<Sample>,
    /// The curve's y (stress or load) at initiation.
    pub initiation_load: Option<f64>,
    /// Initiation load over the peak.
    pub initiation_ratio: Option<f64>,
    /// Angle from the flaw's outward direction to the crack's first quarter flaw length \[°\].
    pub initiation_angle_deg: Option<f64>,
    /// Principal axis of the crack beyond half a flaw length, from the load axis \[°\], at the
    /// end of the run (after the peak, with whatever the collapse added to the crack).
    pub far_direction_deg: Option<f64>,
    /// The same axis of the wing as grown by the peak: the particles failed by the peak that are
    /// connected to the tip's zone, beyond half a flaw length from the tip \[°\].
    pub far_direction_at_peak_deg: Option<f64>,
    /// Length from the tip when the load first reached 90 % of the peak, on the way up \[m\].
    pub length_at_90_percent_peak_m: Option<f64>,
    /// Length from the tip at the peak \[m\].
    pub length_at_peak_m: Option<f64>,
    /// The curve's y (stress or load) at the first sample, up to the peak, by which the tip's
    /// length (measured as [`Tip::length_at_peak_m`] is) reached the flaw's length; `None` where
    /// the length at the peak is shorter than the flaw (then no earlier sample is read: a wing
    /// that reads a flaw length at some sample and less at the peak, by a shortcut through later
    /// failures, does not count as having reached it). Evaluated only at the samples that added
    /// failures, and only up to the first that reaches: at most one length per such sample and
    /// tip, each a geodesic over the failed particles connected to the tip.
    ///
    /// Better conditioned than [`Tip::length_at_90_percent_peak_m`] where a wing runs: a wing
    /// that jumps from a few Δx to several flaw lengths at nearly constant load near 90 % of
    /// the peak reads either length at 90 %, by a hair of load, while the load at which it
    /// passes one flaw length stays put (docs/fracture.md, "The wing's run").
    pub load_at_flaw_length: Option<f64>,
    /// [`Tip::load_at_flaw_length`] over the peak.
    pub load_at_flaw_length_ratio: Option<f64>,
    /// Length from the tip at the end \[m\].
    pub length_at_end_m: Option<f64>,
    /// Mean width of the tip's crack at the peak, in Δx.
    pub width_at_peak_dx: Option<f64>,
    /// Its particles failed in tension (at the end).
    pub tensile: usize,
    /// Its particles failed in shear (at the end).
    pub shear: usize,
}

/// How a bridge between two flaws failed.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bridge {
    /// ≥ 70 % of the bridge failed in tension.
    Tensile,
    /// ≤ 30 %.
    Shear,
    /// Between.
    Mixed,
}

/// Two flaws, or a flaw and a face, linked by one crack.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Coalescence {
    /// The two (flaws before faces).
    pub between: [Feature; 2],
    /// The sample by which they were linked.
    pub at: Sample,
    /// The crack linking them (its id at the end).
    pub crack: usize,
    /// The bridge's mode.
    pub bridge: Bridge,
    /// Bridge particles failed in tension.
    pub tensile: usize,
    /// Bridge particles failed in shear.
    pub shear: usize,
}

/// The cracks at one stage of the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stage {
    /// Stage name (the snapshot labels: first failure, peak, post-peak, end).
    pub label: String,
    /// Its sample.
    pub sample: Sample,
    /// The cracks then.
    pub cracks: Vec<Crack>,
    /// Where the crack band's energy went by then; `None` without a crack band.
    pub energy: Option<StageEnergy>,
}

/// One point of a crack's growth history: the particles of the (final) crack failed by a
/// sample, and their length (the geodesic diameter of that subset, as [`Crack::length_m`];
/// where the subset is not yet connected, of the part that holds its first failed particle).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Growth {
    /// The crack's id at the end.
    pub crack: usize,
    /// The sample's step.
    pub step: u64,
    /// Its time \[s\].
    pub time: f64,
    /// The curve's y then (stress or load).
    pub load: f64,
    /// The crack's particles failed by then.
    pub particles: usize,
    /// Their length \[m\].
    pub length_m: f64,
}

/// The first crack of a run to reach one flaw length ([`CrackReport::first_at_flaw_length`]).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct FlawLengthReached {
    /// The crack (its id at the end).
    pub crack: usize,
    /// The length reached: the shortest fissure's \[m\].
    pub flaw_length_m: f64,
    /// The first sample at which the crack's particles failed by then measure at least that
    /// (its [`Growth`] point).
    pub step: u64,
    /// That sample's time \[s\].
    pub time: f64,
    /// The curve's y then (stress or load).
    pub load: f64,
    /// `load` over the peak's; `None` when the peak is not positive.
    pub load_ratio: Option<f64>,
}

/// Everything [`analyse`] measures.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CrackReport {
    /// The cracks at the end of the run, by id.
    pub cracks: Vec<Crack>,
    /// The cracks at each stage.
    pub stages: Vec<Stage>,
    /// One entry per fissure tip.
    pub tips: Vec<Tip>,
    /// Every coalescence, in time order.
    pub coalescence: Vec<Coalescence>,
    /// The curve's thresholds (compression curves only).
    pub thresholds: Option<Thresholds>,
    /// Each crack's growth: one point per sample at which it gained particles, by crack id
    /// then time.
    pub growth: Vec<Growth>,
    /// The first crack, of any, to reach the shortest fissure's length, read off [`Self::growth`]
    /// whether or not the crack is attached to a tip (a wing whose particles next to the tip
    /// are not yet fully failed, as under a crack band, has no [`Tip::load_at_flaw_length`]);
    /// before or after the peak. `None` without fissures or when no crack reached it. On
    /// specimen (1) it is the load at which the wings run, which spreads by less than half as
    /// much as the peak across packing seeds (docs/fracture.md, "Why the seeds split").
    pub first_at_flaw_length: Option<FlawLengthReached>,
}

/// The failed particles of a map and their graphs.
struct Failed<'a> {
    map: &'a FailureMap<'a>,
    /// Particle index of each failed particle, by failure time then index.
    index: Vec<usize>,
    points: Vec<Vector>,
    link: (Vec<u32>, Vec<u32>),
    path: (Vec<u32>, Vec<u32>),
    zones: Zones,
}

impl<'a> Failed<'a> {
    /// The failed set of `map`; with `features`, the zones of the fissures' tips and flaws and
    /// of the faces too.
    fn new(
        map: &'a FailureMap<'a>,
        fissures: &[Fissure],
        opts: &CrackOptions,
        features: bool,
    ) -> Self {
        let mut index: Vec<usize> = (0..map.modes.len())
            .filter(|&i| map.failed(i, f64::INFINITY))
            .collect();
        index.sort_by(|&a, &b| map.times[a].total_cmp(&map.times[b]).then(a.cmp(&b)));
        let points: Vec<Vector> = index.iter().map(|&i| map.positions[i]).collect();
        Self {
            link: neighbours(&points, opts.link_over_dx * map.dx),
            path: neighbours(&points, 2.3 * map.dx),
            zones: if features {
                zones(map.positions, fissures, map.dx, opts.tip_over_h * map.h)
            } else {
                Zones::none(map.positions.len())
            },
            index,
            points,
            map,
        }
    }
    fn time(&self, k: usize) -> f64 {
        self.map.times[self.index[k]]
    }
    fn mode(&self, k: usize) -> FailureMode {
        self.map.modes[self.index[k]]
    }
    fn links(&self, k: usize) -> &[u32] {
        &self.link.1[self.link.0[k] as usize..self.link.0[k + 1] as usize]
    }
    fn path_graph(&self) -> (&[u32], &[u32]) {
        (&self.path.0, &self.path.1)
    }
    /// The connected sets of the failed particles with time ≤ `by` (indices into `index`), of
    /// at least `min` particles, each sorted, in order of their first member.
    fn components(&self, by: f64, min: usize) -> Vec<Vec<usize>> {
        let n = self.index.len();
        let live = |k: usize| self.time(k) <= by;
        let mut uf = UnionFind::new(n);
        for k in (0..n).filter(|&k| live(k)) {
            for &j in self.links(k) {
                if live(j as usize) {
                    uf.union(k, j as usize);
                }
            }
        }
        let mut by_root: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for k in (0..n).filter(|&k| live(k)) {
            by_root.entry(uf.find(k)).or_default().push(k);
        }
        let mut sets: Vec<Vec<usize>> = by_root.into_values().filter(|s| s.len() >= min).collect();
        sets.sort_by_key(|s| s[0]);
        sets
    }
    /// The features the set touches.
    fn touches(&self, set: &[usize]) -> Vec<Feature> {
        let mut ids: Vec<u16> = set
            .iter()
            .flat_map(|&k| self.zones.of(self.index[k]).iter().copied())
            .collect();
        ids.sort_unstable();
        ids.dedup();
        ids.into_iter()
            .map(|f| self.zones.features[f as usize])
            .collect()
    }
}

/// The first sample at or after time t (else the last one).
fn sample_at(samples: &[Sample], t: f64) -> Option<Sample> {
    samples
        .iter()
        .find(|s| s.time >= t)
        .or(samples.last())
        .copied()
}

/// Analyse the failure map of a run with the fissures it was seeded with and its record;
/// `curve_thresholds` adds the compression curve's thresholds (only meaningful for the axial
/// stress curve).
pub fn analyse(
    map: &FailureMap<'_>,
    fissures: &[Fissure],
    record: &Record,
    opts: &CrackOptions,
    curve_thresholds: bool,
) -> CrackReport {
    let f = Failed::new(map, fissures, opts, true);
    let samples = &record.samples;
    let finals = f.components(f64::INFINITY, opts.min_size);
    // Final crack of each failed particle, and each crack's appearance time.
    let mut owner = vec![usize::MAX; f.index.len()];
    for (c, set) in finals.iter().enumerate() {
        for &k in set {
            owner[k] = c;
        }
    }
    let appeared = appearance(&f, &owner, finals.len(), opts.min_size);
    // Ids by appearance, ties by first member.
    let mut order: Vec<usize> = (0..finals.len()).collect();
    order.sort_by(|&a, &b| appeared[a].total_cmp(&appeared[b]).then(a.cmp(&b)));
    let mut id = vec![0usize; finals.len()];
    for (rank, &c) in order.iter().enumerate() {
        id[c] = rank;
    }
    let crack = |set: &[usize], c: usize| -> Crack {
        let s = shape(&f.points, f.path_graph(), set, map.dx);
        let tensile = set
            .iter()
            .filter(|&&k| f.mode(k) == FailureMode::Tensile)
            .count();
        Crack {
            id: id[c],
            particles: set.len(),
            tensile,
            shear: set.len() - tensile,
            length_m: s.length,
            width_dx: s.width / map.dx,
            orientation_deg: s.orientation_deg,
            centroid_m: s.centroid.to_array(),
            ends_m: [s.ends[0].to_array(), s.ends[1].to_array()],
            blob: s.length < opts.blob_aspect * s.width,
            touches: f.touches(set),
            appeared: sample_at(samples, appeared[c]),
            fracture_energy_j_per_m: None,
        }
    };
    let mut cracks: Vec<Crack> = finals
        .iter()
        .enumerate()
        .map(|(c, set)| crack(set, c))
        .collect();
    cracks.sort_by_key(|c| c.id);
    let stages = record
        .snapshots
        .iter()
        .map(|snap| {
            let sets = f.components(snap.sample.time, opts.min_size);
            let mut cs: Vec<Crack> = sets.iter().map(|set| crack(set, owner[set[0]])).collect();
            let energy = (snap.dissipated.len() == map.positions.len())
                .then(|| stage_energy(&f, &snap.dissipated, &sets, &mut cs));
            cs.sort_by(|a, b| a.id.cmp(&b.id).then(b.particles.cmp(&a.particles)));
            Stage {
                label: snap.label.clone(),
                sample: snap.sample,
                cracks: cs,
                energy,
            }
        })
        .collect::<Vec<Stage>>();
    // The cracks at the end have the energies of a stage that holds every failure.
    let last_failure = f.index.last().map_or(f64::NEG_INFINITY, |&i| map.times[i]);
    if let Some(end) = stages
        .iter()
        .rev()
        .find(|s| s.energy.is_some() && s.sample.time >= last_failure)
    {
        for c in &mut cracks {
            c.fracture_energy_j_per_m = end
                .cracks
                .iter()
                .find(|e| e.id == c.id && e.particles == c.particles)
                .and_then(|e| e.fracture_energy_j_per_m);
        }
    }
    // Growth: the members of each final crack are in failure-time order (`Failed::index`), so
    // the particles failed by a sample are a prefix of its set.
    let mut growth = Vec::new();
    for (c, set) in finals.iter().enumerate() {
        let mut last = 0;
        for s in samples {
            let n = set.partition_point(|&k| f.time(k) <= s.time);
            if n > last {
                last = n;
                growth.push(Growth {
                    crack: id[c],
                    step: s.step,
                    time: s.time,
                    load: s.stress,
                    particles: n,
                    length_m: shape(&f.points, f.path_graph(), &set[..n], map.dx).length,
                });
            }
        }
    }
    growth.sort_by(|a, b| a.crack.cmp(&b.crack).then(a.step.cmp(&b.step)));
    let peak = record.peak_sample();
    let flaw = fissures
        .iter()
        .map(Fissure::length)
        .fold(f64::INFINITY, f64::min);
    let first_at_flaw_length = growth
        .iter()
        .filter(|g| g.length_m >= flaw)
        .min_by(|a, b| a.time.total_cmp(&b.time).then(a.crack.cmp(&b.crack)))
        .map(|g| FlawLengthReached {
            crack: g.crack,
            flaw_length_m: flaw,
            step: g.step,
            time: g.time,
            load: g.load,
            load_ratio: (peak.stress > 0.0).then(|| g.load / peak.stress),
        });
    let tips = tips(&f, fissures, &owner, &id, samples, peak, opts.tip_over_h);
    let coalescence = coalescence(&f, &owner, &id, samples);
    CrackReport {
        cracks,
        stages,
        tips,
        coalescence,
        thresholds: curve_thresholds.then(|| thresholds(samples, record.peak)),
        growth,
        first_at_flaw_length,
    }
}

/// Split `dissipated` between the stage's `sets` (indices into the failed set; `cracks` their
/// cracks, in the same order, which get their energies) and the rest.
fn stage_energy(
    f: &Failed<'_>,
    dissipated: &[f64],
    sets: &[Vec<usize>],
    cracks: &mut [Crack],
) -> StageEnergy {
    let particles: Vec<Vec<usize>> = sets
        .iter()
        .map(|set| set.iter().map(|&k| f.index[k]).collect())
        .collect();
    let (per_set, diffuse) =
        energy::attribute(f.map.positions, dissipated, &particles, 2.0 * f.map.h);
    let mut e = StageEnergy {
        total_j_per_m: dissipated.iter().sum(),
        cracks_j_per_m: 0.0,
        crack_length_m: 0.0,
        blobs_j_per_m: 0.0,
        diffuse_j_per_m: diffuse,
    };
    for (c, &w) in cracks.iter_mut().zip(&per_set) {
        c.fracture_energy_j_per_m = Some(w);
        if c.blob {
            e.blobs_j_per_m += w;
        } else {
            e.cracks_j_per_m += w;
            e.crack_length_m += c.length_m;
        }
    }
    e
}

/// The time each final crack first had `min` connected particles: particles join in failure
/// order, and a set's time is that of the particle that made it `min` large.
fn appearance(f: &Failed<'_>, owner: &[usize], cracks: usize, min: usize) -> Vec<f64> {
    let n = f.index.len();
    let mut uf = UnionFind::new(n);
    let mut first = vec![f64::INFINITY; cracks];
    for (k, &c) in owner.iter().enumerate().take(n) {
        for &j in f.links(k) {
            if (j as usize) < k {
                uf.union(k, j as usize);
            }
        }
        if uf.size(k) >= min && c != usize::MAX {
            first[c] = first[c].min(f.time(k));
        }
    }
    first
}

/// What grew from each tip.
fn tips(
    f: &Failed<'_>,
    fissures: &[Fissure],
    owner: &[usize],
    id: &[usize],
    samples: &[Sample],
    peak: Sample,
    tip_over_h: f64,
) -> Vec<Tip> {
    let map = f.map;
    let radius = tip_over_h * map.h;
    let mut out = Vec::new();
    for (k, fissure) in fissures.iter().enumerate() {
        let a = fissure.length();
        for (end, tip, other) in [(0, fissure.a, fissure.b), (1, fissure.b, fissure.a)] {
            let zone: Vec<usize> = (0..f.index.len())
                .filter(|&q| (f.points[q] - tip).length() <= radius)
                .collect();
            let mut t = Tip {
                fissure: k,
                end,
                position_m: tip.to_array(),
                crack: None,
                initiation: None,
                initiation_load: None,
                initiation_ratio: None,
                initiation_angle_deg: None,
                far_direction_deg: None,
                far_direction_at_peak_deg: None,
                length_at_90_percent_peak_m: None,
                length_at_peak_m: None,
                load_at_flaw_length: None,
                load_at_flaw_length_ratio: None,
                length_at_end_m: None,
                width_at_peak_dx: None,
                tensile: 0,
                shear: 0,
            };
            // The failed set is in time order: the zone's first is its first index.
            if let Some(&first) = zone.first() {
                let init = sample_at(samples, f.time(first));
                t.initiation = init;
                t.initiation_load = init.map(|s| s.stress);
                t.initiation_ratio = init
                    .filter(|_| peak.stress > 0.0)
                    .map(|s| s.stress / peak.stress);
                if owner[first] != usize::MAX {
                    let c = owner[first];
                    t.crack = Some(id[c]);
                    let members: Vec<usize> =
                        (0..f.index.len()).filter(|&q| owner[q] == c).collect();
                    t.tensile = members
                        .iter()
                        .filter(|&&q| f.mode(q) == FailureMode::Tensile)
                        .count();
                    t.shear = members.len() - t.tensile;
                    let out_dir = (tip - other).normalize_or_zero();
                    let near: Vec<Vector> = members
                        .iter()
                        .map(|&q| f.points[q])
                        .filter(|p| (*p - tip).length() <= 0.25 * a)
                        .collect();
                    if !near.is_empty() {
                        let c = near.iter().fold(Vector::ZERO, |s, &p| s + p) / near.len() as f64;
                        let d = (c - tip).normalize_or_zero();
                        t.initiation_angle_deg =
                            Some(out_dir.dot(d).clamp(-1.0, 1.0).acos().to_degrees());
                    }
                    t.far_direction_deg = far_axis(
                        members
                            .iter()
                            .map(|&q| f.points[q])
                            .filter(|p| (*p - tip).length() > 0.5 * a),
                    );
                    t.length_at_end_m = tip_length(f, &zone, tip, f64::INFINITY);
                    t.length_at_peak_m = tip_length(f, &zone, tip, peak.time);
                    t.length_at_90_percent_peak_m = rising_to(samples, peak, 0.9)
                        .and_then(|s| tip_length(f, &zone, tip, s.time));
                    // A wing shorter than a flaw length at the peak reads none, and costs no
                    // scan of the samples before it.
                    let reached = t
                        .length_at_peak_m
                        .is_some_and(|l| l >= a)
                        .then(|| {
                            first_reaching(f, samples, peak, |by| {
                                tip_length(f, &zone, tip, by).is_some_and(|l| l >= a)
                            })
                        })
                        .flatten();
                    t.load_at_flaw_length = reached.map(|s| s.stress);
                    t.load_at_flaw_length_ratio = reached
                        .filter(|_| peak.stress > 0.0)
                        .map(|s| s.stress / peak.stress);
                    let at_peak: Vec<usize> = reach(f, &zone, peak.time);
                    t.far_direction_at_peak_deg = far_axis(
                        at_peak
                            .iter()
                            .map(|&q| f.points[q])
                            .filter(|p| (*p - tip).length() > 0.5 * a),
                    );
                    if at_peak.len() >= 2 {
                        let s = shape(&f.points, f.path_graph(), &at_peak, map.dx);
                        t.width_at_peak_dx = Some(s.width / map.dx);
                    }
                }
            }
            out.push(t);
        }
    }
    out
}

/// The principal axis of at least three points from the load axis \[°\].
fn far_axis(points: impl Iterator<Item = Vector>) -> Option<f64> {
    let far: Vec<Vector> = points.collect();
    (far.len() >= 3).then(|| axis_from_vertical(principal_direction(far.iter().copied())))
}

/// The first sample up to the peak whose curve has reached `fraction` of the peak's.
fn rising_to(samples: &[Sample], peak: Sample, fraction: f64) -> Option<Sample> {
    samples
        .iter()
        .take_while(|s| s.time <= peak.time)
        .find(|s| peak.stress > 0.0 && s.stress >= fraction * peak.stress)
        .copied()
}

/// The first sample up to the peak by which `reached(time)` holds of the particles failed by
/// then. Tested only at the samples by which more particles have failed than by the one
/// before (nothing else can change), so a run of many samples costs no more than its failures.
fn first_reaching(
    f: &Failed<'_>,
    samples: &[Sample],
    peak: Sample,
    mut reached: impl FnMut(f64) -> bool,
) -> Option<Sample> {
    let mut last = 0;
    samples
        .iter()
        .take_while(|s| s.time <= peak.time)
        .find(|s| {
            // The failed set is in time order: those failed by s are a prefix of it.
            let n = f.index.partition_point(|&q| f.map.times[q] <= s.time);
            let grew = n > last;
            last = n;
            grew && reached(s.time)
        })
        .copied()
}

/// The failed particles (time ≤ by) reachable from the zone's (indices into the failed set).
fn reach(f: &Failed<'_>, zone: &[usize], by: f64) -> Vec<usize> {
    let live: Vec<bool> = (0..f.index.len()).map(|k| f.time(k) <= by).collect();
    let sources: Vec<usize> = zone.iter().copied().filter(|&k| live[k]).collect();
    if sources.is_empty() {
        return Vec::new();
    }
    let (d, _) = geodesic(&f.points, (&f.link.0, &f.link.1), &live, &sources);
    (0..f.index.len()).filter(|&k| d[k].is_finite()).collect()
}

/// Geodesic distance from the tip to the farthest failed particle (time ≤ by) connected to the
/// tip's zone: the nearest zone particle's distance to the tip plus the longest path from the
/// zone.
fn tip_length(f: &Failed<'_>, zone: &[usize], tip: Vector, by: f64) -> Option<f64> {
    let members = reach(f, zone, by);
    if members.is_empty() {
        return None;
    }
    let mut member = vec![false; f.index.len()];
    for &k in &members {
        member[k] = true;
    }
    let sources: Vec<usize> = zone.iter().copied().filter(|&k| member[k]).collect();
    let offset = sources
        .iter()
        .map(|&k| (f.points[k] - tip).length())
        .fold(f64::INFINITY, f64::min);
    let (d, _) = geodesic(&f.points, f.path_graph(), &member, &sources);
    farthest(&d, &members).map(|(_, l)| l + offset + 0.5 * f.map.dx)
}

/// What coalescence links: `(0, fissure)` (a fissure, its tips and faces) or `(1, face)`.
type Group = (u8, usize);

/// The group a feature links: a fissure (its tips and faces) or a face.
fn group(feature: Feature) -> Group {
    match feature {
        Feature::Tip { fissure, .. } | Feature::Flaw { fissure } => (0, fissure),
        Feature::Face { face } => (1, face as usize),
    }
}

/// Every pair of flaws, or flaw and face, that one crack links, at the first time it does, with
/// the bridge's mode.
fn coalescence(
    f: &Failed<'_>,
    owner: &[usize],
    id: &[usize],
    samples: &[Sample],
) -> Vec<Coalescence> {
    let n = f.index.len();
    let mut uf = UnionFind::new(n);
    let mut groups: Vec<Vec<Group>> = (0..n)
        .map(|k| {
            let mut g: Vec<Group> = f
                .zones
                .of(f.index[k])
                .iter()
                .map(|&z| group(f.zones.features[z as usize]))
                .collect();
            g.sort_unstable();
            g.dedup();
            g
        })
        .collect();
    let mut linked: std::collections::BTreeMap<(Group, Group), usize> = Default::default();
    let note =
        |a: &[Group], b: &[Group], k: usize, linked: &mut std::collections::BTreeMap<_, _>| {
            for &x in a {
                for &y in b {
                    let (p, q) = if x <= y { (x, y) } else { (y, x) };
                    if p != q && p.0 == 0 && !linked.contains_key(&(p, q)) {
                        linked.insert((p, q), k);
                    }
                }
            }
        };
    for k in 0..n {
        // A particle in the zones of two groups links them by itself.
        note(&groups[k], &groups[k], k, &mut linked);
        let mut root = uf.find(k);
        for &j in f.links(k) {
            let j = j as usize;
            if j < k {
                let rj = uf.find(j);
                if rj != root {
                    let (ga, gb) = (
                        std::mem::take(&mut groups[root]),
                        std::mem::take(&mut groups[rj]),
                    );
                    note(&ga, &gb, k, &mut linked);
                    let new = uf.union(root, rj);
                    let mut merged = ga;
                    merged.extend(gb);
                    merged.sort_unstable();
                    merged.dedup();
                    groups[new] = merged;
                    root = new;
                }
            }
        }
    }
    let mut out: Vec<Coalescence> = linked
        .into_iter()
        .filter_map(|((p, q), k)| {
            let feature = |g: Group| match g.0 {
                0 => Feature::Flaw { fissure: g.1 },
                _ => Feature::Face {
                    face: [
                        Face::Bottom,
                        Face::Top,
                        Face::Left,
                        Face::Right,
                        Face::Surface,
                    ][g.1],
                },
            };
            let at = sample_at(samples, f.time(k))?;
            let (tensile, shear) = bridge(f, p, q, f.time(k));
            let total = (tensile + shear).max(1) as f64;
            let share = tensile as f64 / total;
            Some(Coalescence {
                between: [feature(p), feature(q)],
                at,
                crack: id.get(owner[k]).copied().unwrap_or(usize::MAX),
                bridge: if share >= 0.7 {
                    Bridge::Tensile
                } else if share <= 0.3 {
                    Bridge::Shear
                } else {
                    Bridge::Mixed
                },
                tensile,
                shear,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        a.at.time
            .total_cmp(&b.at.time)
            .then(a.between.cmp(&b.between))
    });
    out
}

/// Tensile and shear particles on the geodesic path, through the particles failed by `by`,
/// from the zone of group p to the zone of group q.
fn bridge(f: &Failed<'_>, p: Group, q: Group, by: f64) -> (usize, usize) {
    let n = f.index.len();
    let live: Vec<bool> = (0..n).map(|k| f.time(k) <= by).collect();
    let in_group = |k: usize, g: Group| {
        f.zones
            .of(f.index[k])
            .iter()
            .any(|&z| group(f.zones.features[z as usize]) == g)
    };
    let sources: Vec<usize> = (0..n).filter(|&k| live[k] && in_group(k, p)).collect();
    let (d, pred) = geodesic(&f.points, f.path_graph(), &live, &sources);
    let Some(end) = (0..n)
        .filter(|&k| live[k] && in_group(k, q) && d[k].is_finite())
        .min_by(|&a, &b| d[a].total_cmp(&d[b]).then(a.cmp(&b)))
    else {
        return (0, 0);
    };
    let (mut tensile, mut shear) = (0, 0);
    let mut k = end;
    loop {
        match f.mode(k) {
            FailureMode::Tensile => tensile += 1,
            _ => shear += 1,
        }
        if pred[k] == u32::MAX {
            break;
        }
        k = pred[k] as usize;
    }
    (tensile, shear)
}

/// Per particle, the id of the crack (≥ `min_size` particles) it belongs to now, −1 where none
/// (the ParaView frames' `crack_id`); numbered by the first failure in each crack, so ids at a
/// frame can differ from the report's where cracks merge later.
pub fn crack_ids(map: &FailureMap<'_>, opts: &CrackOptions) -> Vec<i32> {
    let f = Failed::new(map, &[], opts, false);
    let mut out = vec![-1i32; map.modes.len()];
    for (c, set) in f
        .components(f64::INFINITY, opts.min_size)
        .iter()
        .enumerate()
    {
        for &k in set {
            out[f.index[k]] = c as i32;
        }
    }
    out
}
