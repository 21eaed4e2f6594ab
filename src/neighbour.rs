//! Neighbour search: a flat CSR list of all pairs closer than the support radius.
//!
//! The list is **full** (j is in i's row and i is in j's row), so every pass is a parallel
//! *gather* in which particle i writes only its own row: results do not depend on the thread
//! count. A pair (i, j) is listed iff `i ≠ j` and `|x_i − x_j|² < R²` (strictly).

use crate::math::Vector;
use rayon::prelude::*;

/// Flat compressed-sparse-row neighbour list with `u32` indices.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NeighbourList {
    /// `offsets[i]..offsets[i + 1]` is the slot range of particle i; `len = n + 1`.
    pub offsets: Vec<u32>,
    /// Neighbour indices, row by row.
    pub indices: Vec<u32>,
}

impl NeighbourList {
    /// Number of particles (rows).
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    /// `true` if there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.indices.len()
    }
    /// Slot range of row i.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i] as usize..self.offsets[i + 1] as usize
    }
    /// Neighbours of i.
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.indices[self.range(i)]
    }
}

/// Builds the CSR neighbour list. `&mut self` lets an implementation keep its grid and buffers.
pub trait NeighbourSearch: Send + Sync {
    /// Fill `out` with every pair closer than `radius` (strictly), rows in particle order.
    fn build(&mut self, positions: &[Vector], radius: f64, out: &mut NeighbourList);
}

/// O(N²) reference search, for tests.
#[derive(Copy, Clone, Debug, Default)]
pub struct BruteForce;

impl NeighbourSearch for BruteForce {
    fn build(&mut self, x: &[Vector], radius: f64, out: &mut NeighbourList) {
        let r2 = radius * radius;
        out.offsets.clear();
        out.indices.clear();
        out.offsets.push(0);
        for (i, &xi) in x.iter().enumerate() {
            for (j, &xj) in x.iter().enumerate() {
                if i != j && (xi - xj).length_squared() < r2 {
                    out.indices.push(j as u32);
                }
            }
            out.offsets.push(out.indices.len() as u32);
        }
    }
}

/// Linked cells of size ≥ R over the particles' bounding box, searched over the 3×3 surrounding
/// cells (PHYSICS.md A.15). Counting sort into cells, then a parallel count pass and a parallel
/// fill pass; O(N) and deterministic (cells scanned in a fixed order, particles in index order).
#[derive(Clone, Debug, Default)]
pub struct CellList {
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
    counts: Vec<u32>,
}

impl NeighbourSearch for CellList {
    fn build(&mut self, x: &[Vector], radius: f64, out: &mut NeighbourList) {
        let n = x.len();
        out.offsets.clear();
        out.indices.clear();
        out.offsets.push(0);
        if n == 0 {
            return;
        }
        let (lo, hi) = x.iter().fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        // Slightly larger than R so rounding in the cell index can never separate a pair by two
        // cells.
        let size = radius * (1.0 + 1e-9);
        let dims = ((hi - lo) / size).floor();
        // Cap the grid for pathological spreads; the search stays correct (cells just hold more).
        let cap = (4 * n + 1024) as f64;
        let scale = if (dims.x + 1.0) * (dims.y + 1.0) > cap {
            ((dims.x + 1.0) * (dims.y + 1.0) / cap).sqrt()
        } else {
            1.0
        };
        let size = size * scale;
        let nx = (((hi.x - lo.x) / size).floor() as usize) + 1;
        let ny = (((hi.y - lo.y) / size).floor() as usize) + 1;
        let cell = |p: Vector| -> (usize, usize) {
            let c = ((p - lo) / size).floor();
            ((c.x as usize).min(nx - 1), (c.y as usize).min(ny - 1))
        };
        // Counting sort of particles into cells (stable: index order inside a cell).
        self.cell_of.clear();
        self.cell_of.extend(x.iter().map(|&p| {
            let (cx, cy) = cell(p);
            (cy * nx + cx) as u32
        }));
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        // Fill cells from the back so that, after the pass, `cell_start[c]` is restored.
        for (i, &c) in self.cell_of.iter().enumerate().rev() {
            let end = &mut self.cell_start[c as usize + 1];
            *end -= 1;
            self.sorted[*end as usize] = i as u32;
        }
        // Now cell_start[c + 1] holds the start of cell c; shift back by one.
        self.cell_start.rotate_left(1);
        let last = self.cell_start.len() - 1;
        self.cell_start[last] = n as u32;
        let grid = Grid {
            lo,
            size,
            nx,
            ny,
            cell_start: &self.cell_start,
            sorted: &self.sorted,
            x,
            r2: radius * radius,
        };
        self.counts.clear();
        self.counts.resize(n, 0);
        let min = if n < 1024 { usize::MAX } else { 512 };
        self.counts
            .par_iter_mut()
            .with_min_len(min)
            .enumerate()
            .for_each(|(i, c)| {
                let mut k = 0u32;
                grid.visit(i, |_| k += 1);
                *c = k;
            });
        out.offsets.reserve(n);
        let mut total = 0u32;
        for &c in &self.counts {
            total += c;
            out.offsets.push(total);
        }
        out.indices.resize(total as usize, 0);
        let grain = if n < 1024 { usize::MAX } else { 256 };
        for_each_row_mut(
            &mut out.indices,
            &out.offsets,
            grain,
            &|i, row: &mut [u32]| {
                let mut k = 0;
                grid.visit(i, |j| {
                    row[k] = j;
                    k += 1;
                });
            },
        );
    }
}

/// Read-only view of a built cell grid.
struct Grid<'a> {
    lo: Vector,
    size: f64,
    nx: usize,
    ny: usize,
    cell_start: &'a [u32],
    sorted: &'a [u32],
    x: &'a [Vector],
    r2: f64,
}

impl Grid<'_> {
    #[inline]
    fn cell(&self, p: Vector) -> (usize, usize) {
        let c = ((p - self.lo) / self.size).floor();
        (
            (c.x as usize).min(self.nx - 1),
            (c.y as usize).min(self.ny - 1),
        )
    }

    /// Call `f(j)` for every neighbour j of i, in a fixed order.
    #[inline]
    fn visit<F: FnMut(u32)>(&self, i: usize, mut f: F) {
        let xi = self.x[i];
        let (cx, cy) = self.cell(xi);
        for gy in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
            for gx in cx.saturating_sub(1)..=(cx + 1).min(self.nx - 1) {
                let c = gy * self.nx + gx;
                let cell =
                    &self.sorted[self.cell_start[c] as usize..self.cell_start[c + 1] as usize];
                for &j in cell {
                    if j as usize != i && (xi - self.x[j as usize]).length_squared() < self.r2 {
                        f(j);
                    }
                }
            }
        }
    }
}

/// Run `f(i, row_i)` in parallel over the rows of a slot-aligned array (`data.len() ==
/// offsets[n]`), giving each task a disjoint mutable row. Splits recursively with `rayon::join`
/// down to `grain` rows per serial leaf, so it allocates nothing.
pub fn for_each_row_mut<T: Send, F>(data: &mut [T], offsets: &[u32], grain: usize, f: &F)
where
    F: Fn(usize, &mut [T]) + Sync,
{
    fn rec<T: Send, F: Fn(usize, &mut [T]) + Sync>(
        data: &mut [T],
        offsets: &[u32],
        rows: std::ops::Range<usize>,
        grain: usize,
        f: &F,
    ) {
        let base = offsets[rows.start] as usize;
        if rows.len() <= grain.max(1) {
            for i in rows {
                let (a, b) = (offsets[i] as usize - base, offsets[i + 1] as usize - base);
                f(i, &mut data[a..b]);
            }
            return;
        }
        let mid = rows.start + rows.len() / 2;
        let (left, right) = data.split_at_mut(offsets[mid] as usize - base);
        rayon::join(
            || rec(left, offsets, rows.start..mid, grain, f),
            || rec(right, offsets, mid..rows.end, grain, f),
        );
    }
    let n = offsets.len().saturating_sub(1);
    if n > 0 {
        rec(data, offsets, 0..n, grain, f);
    }
}
