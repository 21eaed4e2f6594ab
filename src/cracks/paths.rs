//! Whether the failed particles (and the flaws they touch) link two regions: the through-going
//! failure path of a slope, a pillar or a bridge, asked of the map at any time.

use super::graph::{UnionFind, neighbours};
use super::{CrackOptions, FailureMap};
use crate::fissure::Fissure;
use crate::math::Vector;

/// Whether one connected set of the particles failed by time `by` \[s\] — adjacent within
/// `opts.link_over_dx · Δx` in the reference configuration, and joined through every flaw they
/// touch (within `opts.tip_over_h · h` of its segment: an open or flagged fissure conducts, as
/// a joint in a step path does) — holds a particle whose reference position satisfies `from`
/// and one that satisfies `to`.
///
/// With the slope's toe and top surface as the two regions this is the through-going sliding
/// (step) path of PHYSICS.md E: joints linked by failed rock bridges, daylighting at both ends.
///
/// ```
/// use iksph::cracks::{CrackOptions, FailureMap, connects};
/// use iksph::failure::FailureMode;
/// use iksph::Vector;
/// // A 30 × 10 plate with a failed column at x = 15 from the bottom row to the top row.
/// let dx = 1.0;
/// let (mut x, mut modes) = (Vec::new(), Vec::new());
/// for j in 0..10 {
///     for i in 0..30 {
///         x.push(Vector::new(i as f64, j as f64));
///         modes.push(if i == 15 { FailureMode::Tensile } else { FailureMode::Intact });
///     }
/// }
/// let times: Vec<f64> = modes.iter().map(|m| if m.is_failed() { 1.0 } else { f64::NAN }).collect();
/// let map = FailureMap { positions: &x, modes: &modes, times: &times, dx, h: 1.2 };
/// let opts = CrackOptions::default();
/// let (bottom, top) = (|p: Vector| p.y < 0.5, |p: Vector| p.y > 8.5);
/// assert!(connects(&map, &[], &opts, 1.0, &bottom, &top));
/// assert!(!connects(&map, &[], &opts, 0.5, &bottom, &top)); // not failed yet at t = 0.5
/// let left = |p: Vector| p.x < 0.5;
/// assert!(!connects(&map, &[], &opts, 1.0, &left, &top));
/// ```
pub fn connects(
    map: &FailureMap<'_>,
    fissures: &[Fissure],
    opts: &CrackOptions,
    by: f64,
    from: &dyn Fn(Vector) -> bool,
    to: &dyn Fn(Vector) -> bool,
) -> bool {
    let failed: Vec<usize> = (0..map.positions.len())
        .filter(|&i| map.failed(i, by))
        .collect();
    let points: Vec<Vector> = failed.iter().map(|&i| map.positions[i]).collect();
    let (offsets, adjacent) = neighbours(&points, opts.link_over_dx * map.dx);
    // Nodes 0..n are the failed particles, n..n + fissures.len() the flaws.
    let n = points.len();
    let mut sets = UnionFind::new(n + fissures.len());
    let touch = opts.tip_over_h * map.h;
    for (a, &p) in points.iter().enumerate() {
        for &b in &adjacent[offsets[a] as usize..offsets[a + 1] as usize] {
            sets.union(a, b as usize);
        }
        for (k, f) in fissures.iter().enumerate() {
            if f.distance(p) <= touch {
                sets.union(a, n + k);
            }
        }
    }
    let mut starts: Vec<usize> = (0..n)
        .filter(|&a| from(points[a]))
        .map(|a| sets.find(a))
        .collect();
    starts.sort_unstable();
    (0..n)
        .filter(|&a| to(points[a]))
        .any(|a| starts.binary_search(&sets.find(a)).is_ok())
}
