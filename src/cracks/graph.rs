//! Neighbour graphs of particle sets in the reference configuration, union–find, and geodesic
//! distances through a set (Dijkstra over the graph's Euclidean edges).

use crate::math::Vector;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// For each point, the indices of the points within `radius` (CSR: `offsets`, `neighbours`),
/// from a uniform cell grid; O(n) for bounded density.
pub(super) fn neighbours(points: &[Vector], radius: f64) -> (Vec<u32>, Vec<u32>) {
    let n = points.len();
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0u32);
    if n == 0 {
        return (offsets, Vec::new());
    }
    let (lo, hi) = points.iter().fold(
        (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        ),
        |(a, b), &p| (a.min(p), b.max(p)),
    );
    let cells = |v: f64| ((v / radius).floor() as i64).max(0) as usize;
    let (nx, ny) = (cells(hi.x - lo.x) + 1, cells(hi.y - lo.y) + 1);
    let cell_of = |p: Vector| {
        let c = cells(p.x - lo.x).min(nx - 1);
        let r = cells(p.y - lo.y).min(ny - 1);
        r * nx + c
    };
    // Counting sort of the points by cell.
    let mut start = vec![0u32; nx * ny + 1];
    for &p in points {
        start[cell_of(p) + 1] += 1;
    }
    for k in 1..start.len() {
        start[k] += start[k - 1];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0u32; n];
    for (i, &p) in points.iter().enumerate() {
        let c = cell_of(p);
        sorted[fill[c] as usize] = i as u32;
        fill[c] += 1;
    }
    let r2 = radius * radius;
    let mut out = Vec::new();
    for &p in points {
        let c = cells(p.x - lo.x).min(nx - 1) as i64;
        let r = cells(p.y - lo.y).min(ny - 1) as i64;
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (rr, cc) = (r + dr, c + dc);
                if rr < 0 || cc < 0 || rr >= ny as i64 || cc >= nx as i64 {
                    continue;
                }
                let cell = rr as usize * nx + cc as usize;
                for &j in &sorted[start[cell] as usize..start[cell + 1] as usize] {
                    let d2 = (points[j as usize] - p).length_squared();
                    if d2 <= r2 && d2 > 0.0 {
                        out.push(j);
                    }
                }
            }
        }
        offsets.push(out.len() as u32);
    }
    (offsets, out)
}

/// Union–find with path halving and union by size.
pub(super) struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    pub(super) fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }
    pub(super) fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] as usize != i {
            let p = self.parent[i] as usize;
            self.parent[i] = self.parent[p];
            i = self.parent[i] as usize;
        }
        i
    }
    /// The size of i's set.
    pub(super) fn size(&mut self, i: usize) -> usize {
        let r = self.find(i);
        self.size[r] as usize
    }
    /// Join the sets of a and b; returns the new root (the larger set's, ties to the smaller
    /// index, so the result does not depend on the call order of equal sets).
    pub(super) fn union(&mut self, a: usize, b: usize) -> usize {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return ra;
        }
        let (big, small) = match self.size[ra].cmp(&self.size[rb]) {
            Ordering::Greater => (ra, rb),
            Ordering::Less => (rb, ra),
            Ordering::Equal => (ra.min(rb), ra.max(rb)),
        };
        self.parent[small] = big as u32;
        self.size[big] += self.size[small];
        big
    }
}

#[derive(Copy, Clone, PartialEq)]
struct Entry(f64, u32);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    // Reversed for a min-heap; ties by index so the search is deterministic.
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// Geodesic distances from `sources` (indices into `points`) through the graph `(offsets,
/// adjacency)` restricted to the points with `member[i]`; unreachable: ∞. Also the predecessor of
/// each point on its shortest path (`u32::MAX` for sources and unreached).
pub(super) fn geodesic(
    points: &[Vector],
    (offsets, adjacency): (&[u32], &[u32]),
    member: &[bool],
    sources: &[usize],
) -> (Vec<f64>, Vec<u32>) {
    let n = points.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut pred = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        if member[s] && dist[s] > 0.0 {
            dist[s] = 0.0;
            heap.push(Entry(0.0, s as u32));
        }
    }
    while let Some(Entry(d, i)) = heap.pop() {
        let i = i as usize;
        if d > dist[i] {
            continue;
        }
        for &j in &adjacency[offsets[i] as usize..offsets[i + 1] as usize] {
            let j = j as usize;
            if !member[j] {
                continue;
            }
            let nd = d + (points[j] - points[i]).length();
            if nd < dist[j] {
                dist[j] = nd;
                pred[j] = i as u32;
                heap.push(Entry(nd, j as u32));
            }
        }
    }
    (dist, pred)
}

/// The farthest reached point of a distance field, if any: among the reached points (finite
/// distance) within a relative 10⁻⁹ of the largest distance, the lowest index (so that
/// round-off in the coordinates — a translated or rotated map — cannot change which of two
/// equally far points is taken).
pub(super) fn farthest(dist: &[f64], among: &[usize]) -> Option<(usize, f64)> {
    let max = among
        .iter()
        .map(|&i| dist[i])
        .filter(|d| d.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return None;
    }
    among
        .iter()
        .copied()
        .filter(|&i| dist[i].is_finite() && dist[i] >= max - 1e-9 * max.abs())
        .min()
        .map(|i| (i, dist[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_neighbours_and_geodesics() {
        let pts: Vec<Vector> = (0..5).map(|i| Vector::new(i as f64, 0.0)).collect();
        let (o, a) = neighbours(&pts, 1.01);
        assert_eq!(&a[o[2] as usize..o[3] as usize].len(), &2);
        let member = vec![true; 5];
        let (d, pred) = geodesic(&pts, (&o, &a), &member, &[0]);
        assert_eq!(d[4], 4.0);
        assert_eq!(pred[4], 3);
        assert_eq!(farthest(&d, &[0, 1, 2, 3, 4]), Some((4, 4.0)));
        // Unreached points are never the farthest, whatever their index (a crack's earlier
        // particles need not be connected: its length then is its first particle's part's).
        let split = vec![true, true, false, true, true];
        let (d, _) = geodesic(&pts, (&o, &a), &split, &[3]);
        assert_eq!(farthest(&d, &[0, 1, 3, 4]), Some((4, 1.0)));
        assert_eq!(farthest(&d, &[0, 1]), None);
        let mut uf = UnionFind::new(5);
        uf.union(0, 1);
        uf.union(3, 4);
        assert_eq!(uf.find(1), uf.find(0));
        assert_ne!(uf.find(1), uf.find(3));
    }
}
