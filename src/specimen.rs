//! Set-up helpers: lattice fills of rectangles, discs and rings, initial velocity and stress.
//!
//! Particles sit at the centres of a square lattice of spacing Δx, so a rectangle of width W is
//! filled by `round(W/Δx)` columns whose outer faces lie exactly on the rectangle's edges. Each
//! particle represents a volume Δx² (per metre of thickness) and gets mass `ρ Δx²` at build time.

use crate::error::{Error, Result, positive};
use crate::failure::FailureMode;
use crate::fissure::Fissure;
use crate::math::{Stress, Vector};
use rayon::prelude::*;

/// The most lattice points a fill may visit: a simulation indexes its particles with `u32`.
pub const MAX_LATTICE_POINTS: f64 = u32::MAX as f64;

/// `(max(1, round(cx)), max(1, round(cy)))` in `f64`: the columns and rows of a lattice fill
/// spanning `cx` × `cy` spacings.
fn lattice_sides(cx: f64, cy: f64) -> (f64, f64) {
    (cx.round().max(1.0), cy.round().max(1.0))
}

/// Columns and rows `(max(1, round(cx)), max(1, round(cy)))` of a lattice fill spanning `cx` × `cy`
/// spacings, refused ([`Error::LatticeTooLarge`]) before anything is allocated or visited when
/// their product exceeds [`MAX_LATTICE_POINTS`] (the counts are formed in `f64`, so a huge
/// extent cannot overflow).
fn lattice(name: &'static str, cx: f64, cy: f64) -> Result<(usize, usize)> {
    let (nx, ny) = lattice_sides(cx, cy);
    let points = nx * ny;
    if points.is_nan() || points > MAX_LATTICE_POINTS {
        return Err(Error::LatticeTooLarge {
            name,
            points,
            limit: MAX_LATTICE_POINTS,
        });
    }
    Ok((nx as usize, ny as usize))
}

/// An empty position vector with room for `n` points, or [`Error::OutOfMemory`] where the
/// allocator refuses (a request larger than the machine can back, or beyond the commit limit
/// where the kernel does not overcommit), instead of aborting the process.
fn positions_with_capacity(n: usize) -> Result<Vec<Vector>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| Error::OutOfMemory {
        what: "lattice positions",
        bytes: n as f64 * std::mem::size_of::<Vector>() as f64,
    })?;
    Ok(v)
}

/// A set of particles before the simulation is built: positions on a lattice of spacing `dx`,
/// their material ids, initial velocities and initial total stresses (tension-positive).
///
/// ```
/// use iksph::{Specimen, Vector};
/// let s = Specimen::rectangle(Vector::ZERO, Vector::new(0.05, 0.1), 1.25e-3).unwrap();
/// assert_eq!(s.len(), 40 * 80);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Specimen {
    pub(crate) position: Vec<Vector>,
    pub(crate) velocity: Vec<Vector>,
    pub(crate) stress: Vec<Stress>,
    pub(crate) material: Vec<u16>,
    /// Initial failure modes (PDSM `Flag` marks `PreExisting`).
    pub(crate) mode: Vec<FailureMode>,
    /// Zero-thickness fissures whose crossing bonds are cut (PDSM `Cut`).
    pub(crate) cuts: Vec<Fissure>,
    /// Particle areas \[m²\] (volumes per unit thickness); empty: every particle dx².
    pub(crate) area: Vec<f64>,
    pub(crate) dx: f64,
}

/// How a specimen's region is filled with particles (issue 16: results must not depend on it).
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Packing {
    /// The square lattice at spacing Δx (faces along x and y are lattice rows).
    #[default]
    Square,
    /// The hexagonal (triangular) lattice with the same area per particle, dx²: side
    /// a = Δx √(2/√3) ≈ 1.0746 Δx, horizontal rows (√3/2) a ≈ 0.9306 Δx apart, every other row
    /// shifted by a/2 (so the faces along x are rows, those along y are staggered).
    Hexagonal,
    /// The square lattice with each particle moved by an offset uniform in
    /// \[−f Δx, f Δx\]² (f = `fraction` ≤ 0.5), from the SplitMix64 stream of `seed`; membership
    /// is decided by the unmoved node, so the count and the total area are the square
    /// lattice's. The outermost rows and columns of the box move only along their face, so a
    /// face on the box stays a lattice row (the mirror-wall platens need one). Each particle's
    /// area (and so its mass) is its Voronoi cell among the jittered nodes of the box, clipped to
    /// the box ([`Specimen::areas`]); the cells tile the box, so the total is the square
    /// lattice's.
    Jittered {
        /// Largest offset along each axis, as a fraction of Δx.
        fraction: f64,
        /// Seed of the offsets.
        seed: u64,
    },
    /// The jittered lattice (`fraction`, `seed` as for [`Packing::Jittered`]), then relaxed so
    /// that every interior particle's kernel-gradient sum `E_i = Σ_j Δx² ∇_i W_ij` (cubic
    /// spline, smoothing length `h_over_dx` Δx) vanishes: on the jittered lattice it does not
    /// (|E_i| Δx ≈ 0.03 mean at f = 0.05, 0.12 at f = 0.2), so a uniform stress σ exerts the
    /// spurious force 2σ V_i E_i on each particle, the body deforms non-affinely and the
    /// particle stresses scatter (σ_yy ±14 % in uniaxial compression at f = 0.05,
    /// docs/fracture.md). The relaxation moves the particles against E_i, as the
    /// background-pressure packing algorithms do (Colagrossi et al., Phys. Rev. E 85, 2012;
    /// Negi & Ramachandran, CMAME 2021): Jacobi steps `x_i ← x_i − 0.1 Δx² E_i` until
    /// max |E_i| Δx ≤ 0.005 or 1 000 steps (a prototype of the same steps needed ≈ 40 at
    /// f = 0.05; 200 did not suffice at f = 0.2). Within 2h + Δx of a box face that the
    /// region fills (a rectangle's four faces; the bottom of a slope), the sum includes the
    /// mirror images of the nodes across that face (across both at a corner): the ghosts a
    /// mirror wall (platen, roller) there adds, so a uniform stress held by such walls exerts
    /// no spurious force on the skin either (without them a jittered skin under the 64 MPa
    /// in-situ field of `tunnel::Breakout` moves at E_kin/E_strain 2.4·10⁻² before the
    /// excavation; with them 5·10⁻⁴, docs/rock-tests.md). The outermost rows and columns move
    /// only along their face, as for [`Packing::Jittered`]. Nodes within 2h + Δx of a node
    /// outside the region (a disc's rim, a polygon's slanted faces) keep their jittered
    /// places. The disorder stays (in a 50 × 100 Δx box the
    /// mean offset from the lattice is 59 % of the jittered one's at f = 0.05 and 42 % at
    /// f = 0.2, where it is 1.7× the f = 0.05 jitter's; tests/it/packing.rs); each offset is
    /// kept within ±Δx/2 per axis, and each area is the Voronoi cell among the relaxed nodes.
    Relaxed {
        /// Largest offset along each axis before the relaxation, as a fraction of Δx.
        fraction: f64,
        /// Seed of the offsets.
        seed: u64,
        /// Smoothing length over Δx of the kernel whose gradient sum is relaxed (the run's
        /// h/Δx), in \[1, 2\].
        h_over_dx: f64,
    },
}

impl Specimen {
    /// Arbitrary particle positions with nominal spacing `dx` \[m\] (each of volume dx²).
    pub fn from_positions(positions: Vec<Vector>, dx: f64) -> Result<Self> {
        positive("dx", dx)?;
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::NonFiniteInput {
                name: "position",
                index: i,
            });
        }
        let n = positions.len();
        Ok(Self {
            position: positions,
            velocity: vec![Vector::ZERO; n],
            stress: vec![Stress::ZERO; n],
            material: vec![0; n],
            mode: vec![FailureMode::Intact; n],
            cuts: Vec::new(),
            area: Vec::new(),
            dx,
        })
    }

    /// Rectangle with lower-left corner `min` and size `size` \[m\], filled at spacing `dx`.
    pub fn rectangle(min: Vector, size: Vector, dx: f64) -> Result<Self> {
        positive("dx", dx)?;
        positive("width", size.x)?;
        positive("height", size.y)?;
        let (nx, ny) = lattice("rectangle", size.x / dx, size.y / dx)?;
        let mut pos = positions_with_capacity(nx * ny)?;
        for j in 0..ny {
            for i in 0..nx {
                pos.push(min + Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx));
            }
        }
        Self::from_positions(pos, dx)
    }

    /// Lattice points a fill of a `width` × `height` box \[m\] at spacing `dx` visits (a rectangle
    /// holds exactly these; a disc or polygon the ones inside), formed in `f64` so that no extent
    /// overflows: what to check against a memory budget before filling.
    ///
    /// ```
    /// use iksph::Specimen;
    /// assert_eq!(Specimen::lattice_points(0.05, 0.1, 1.25e-3), 40.0 * 80.0);
    /// assert!(Specimen::lattice_points(1e300, 1e-300, 5e-3) > 1e302); // one row of 2e302, not 4e4
    /// ```
    pub fn lattice_points(width: f64, height: f64, dx: f64) -> f64 {
        let (nx, ny) = lattice_sides(width / dx, height / dx);
        nx * ny
    }

    /// Disc of `radius` about `centre` \[m\]: the lattice points (of a lattice centred on the
    /// disc) with `|x − centre| < radius`.
    pub fn disc(centre: Vector, radius: f64, dx: f64) -> Result<Self> {
        Self::ring(centre, 0.0, radius, dx)
    }

    /// Ring `inner ≤ |x − centre| < outer` \[m\] on a lattice centred on `centre`.
    pub fn ring(centre: Vector, inner: f64, outer: f64, dx: f64) -> Result<Self> {
        positive("dx", dx)?;
        positive("outer_radius", outer)?;
        crate::error::in_range(
            "inner_radius",
            inner,
            0.0,
            outer,
            "must be in [0, outer_radius]",
        )?;
        // (2k + 1)² lattice points with k = ⌈outer/dx⌉ + 1 are visited.
        let side = 2.0 * ((outer / dx).ceil() + 1.0) + 1.0;
        let (n, _) = lattice("ring", side, side)?;
        let k = (n as i64 - 1) / 2;
        let mut pos = Vec::new();
        for j in -k..=k {
            for i in -k..=k {
                let x = Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                let r = x.length();
                if r < outer && r >= inner {
                    pos.push(centre + x);
                }
            }
        }
        Self::from_positions(pos, dx)
    }

    /// Simple polygon (vertices in order, either orientation) \[m\], filled at spacing `dx` on a
    /// lattice aligned with the polygon's bounding box; a lattice point is kept if it lies inside
    /// (even–odd rule). Refused: fewer than 3 or more than [`MAX_POLYGON_VERTICES`] vertices, a
    /// zero area ([`Error::DegeneratePolygon`], e.g. collinear vertices) and crossing edges
    /// ([`Error::SelfIntersectingPolygon`], e.g. a bow-tie).
    ///
    /// ```
    /// use iksph::{Specimen, Vector};
    /// let tri = [Vector::ZERO, Vector::new(1.0, 0.0), Vector::new(0.0, 1.0)];
    /// let s = Specimen::polygon(&tri, 0.01).unwrap();
    /// assert!((s.len() as f64 * 1e-4 - 0.5).abs() < 0.01);
    /// ```
    pub fn polygon(vertices: &[Vector], dx: f64) -> Result<Self> {
        positive("dx", dx)?;
        check_polygon(vertices)?;
        let (lo, hi) = vertices.iter().fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let (nx, ny) = lattice("polygon", (hi.x - lo.x) / dx, (hi.y - lo.y) / dx)?;
        let mut pos = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let p = lo + Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                if point_in_polygon(p, vertices) {
                    pos.push(p);
                }
            }
        }
        Self::from_positions(pos, dx)
    }

    /// The region `inside` within the box `[lo, hi]` filled with `packing` at nominal spacing
    /// `dx` (every particle of area dx², so the mass per area is ρ whatever the packing). The
    /// square packing is the lattice of [`Specimen::rectangle`]; the others: see [`Packing`].
    ///
    /// ```
    /// use iksph::specimen::{Packing, Specimen};
    /// use iksph::Vector;
    /// let (lo, hi) = (Vector::ZERO, Vector::new(0.05, 0.1));
    /// let inside = |p: Vector| p.x > 0.0 && p.x < 0.05 && p.y > 0.0 && p.y < 0.1;
    /// for packing in [Packing::Square, Packing::Hexagonal, Packing::Jittered { fraction: 0.2, seed: 1 }] {
    ///     let s = Specimen::filled(lo, hi, 1e-3, packing, inside).unwrap();
    ///     // The same particle area as the square lattice's 5 000 to within one boundary row.
    ///     assert!((s.len() as f64 / 5000.0 - 1.0).abs() < 0.03, "{packing:?}: {}", s.len());
    /// }
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive `dx`, a jitter fraction outside
    /// \[0, 0.5\]; [`Error::LatticeTooLarge`] as for the other fills.
    pub fn filled(
        lo: Vector,
        hi: Vector,
        dx: f64,
        packing: Packing,
        inside: impl Fn(Vector) -> bool,
    ) -> Result<Self> {
        positive("dx", dx)?;
        let size = hi - lo;
        let mut pos = Vec::new();
        match packing {
            Packing::Square => {
                let (nx, ny) = lattice("fill", size.x / dx, size.y / dx)?;
                for j in 0..ny {
                    for i in 0..nx {
                        let p = lo + Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                        if inside(p) {
                            pos.push(p);
                        }
                    }
                }
            }
            Packing::Hexagonal => {
                // Side a with a cell of area (√3/2) a² = dx²; rows (√3/2) a apart.
                let a = dx * (2.0 / 3f64.sqrt()).sqrt();
                let row = 0.5 * 3f64.sqrt() * a;
                let (nx, ny) = lattice("fill", size.x / a + 1.0, size.y / row)?;
                for j in 0..ny {
                    let shift = if j % 2 == 1 { 0.5 * a } else { 0.0 };
                    for i in 0..nx {
                        let p =
                            lo + Vector::new((i as f64 + 0.5) * a - shift, (j as f64 + 0.5) * row);
                        if inside(p) {
                            pos.push(p);
                        }
                    }
                }
            }
            Packing::Jittered { fraction, seed } | Packing::Relaxed { fraction, seed, .. } => {
                crate::error::in_range(
                    "jitter_fraction",
                    fraction,
                    0.0,
                    0.5,
                    "must be in [0, 0.5]",
                )?;
                let mut rng = crate::math::SplitMix(seed);
                let (nx, ny) = lattice("fill", size.x / dx, size.y / dx)?;
                let mut grid = Vec::with_capacity(nx * ny);
                let mut member = Vec::with_capacity(nx * ny);
                let mut kept = Vec::new();
                for j in 0..ny {
                    for i in 0..nx {
                        let mut off = Vector::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5)
                            * (2.0 * fraction * dx);
                        // The outermost rows of the box stay rows (mirror-wall platens need
                        // a face on a lattice row: docs/validation.md, "Free surfaces").
                        if j == 0 || j + 1 == ny {
                            off.y = 0.0;
                        }
                        if i == 0 || i + 1 == nx {
                            off.x = 0.0;
                        }
                        let node = lo + Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                        // The node decides membership, so the particle count and area are the
                        // square lattice's; the offset then moves the particle.
                        let is_in = inside(node);
                        grid.push(node + off);
                        member.push(is_in);
                        if is_in {
                            kept.push((i, j));
                        }
                    }
                }
                if let Packing::Relaxed { h_over_dx, .. } = packing {
                    crate::error::in_range("h_over_dx", h_over_dx, 1.0, 2.0, "must be in [1, 2]")?;
                    relax(&mut grid, (nx, ny), &member, (lo, dx), h_over_dx * dx);
                }
                pos.extend(kept.iter().map(|&(i, j)| grid[j * nx + i]));
                // Each particle's area is its Voronoi cell among every jittered node of the
                // box (kept or not, so a particle on the region's edge gets a full cell as on
                // the square lattice), clipped to the box.
                let area = kept
                    .iter()
                    .map(|&(i, j)| voronoi_area(&grid, (nx, ny), (i, j), (lo, hi), dx))
                    .collect();
                let mut s = Self::from_positions(pos, dx)?;
                s.area = area;
                return Ok(s);
            }
        }
        Self::from_positions(pos, dx)
    }

    /// Concatenate two specimens of the same spacing (e.g. two bodies, or two materials).
    pub fn merge(mut self, other: Specimen) -> Result<Self> {
        if (other.dx - self.dx).abs() > 1e-12 * self.dx {
            return Err(Error::InvalidParameter {
                name: "dx",
                value: other.dx,
                reason: "merged specimens must share the particle spacing",
            });
        }
        if !(self.area.is_empty() && other.area.is_empty()) {
            let mut a = self.areas();
            a.extend(other.areas());
            self.area = a;
        }
        self.position.extend(other.position);
        self.velocity.extend(other.velocity);
        self.stress.extend(other.stress);
        self.material.extend(other.material);
        self.mode.extend(other.mode);
        self.cuts.extend(other.cuts);
        Ok(self)
    }

    /// Keep only the particles for which `keep(x)` is true; returns the number removed.
    pub fn retain(&mut self, keep: impl Fn(Vector) -> bool) -> usize {
        let pos = self.position.clone();
        self.retain_indexed(|i| keep(pos[i]))
    }

    /// Keep the particles whose index passes `keep`, preserving order; returns the number removed.
    pub(crate) fn retain_indexed(&mut self, mut keep: impl FnMut(usize) -> bool) -> usize {
        let before = self.len();
        let mut k = 0;
        for i in 0..before {
            if keep(i) {
                self.position.swap(k, i);
                self.velocity.swap(k, i);
                self.stress.swap(k, i);
                self.material.swap(k, i);
                self.mode.swap(k, i);
                if !self.area.is_empty() {
                    self.area.swap(k, i);
                }
                k += 1;
            }
        }
        self.position.truncate(k);
        self.velocity.truncate(k);
        self.stress.truncate(k);
        self.material.truncate(k);
        self.mode.truncate(k);
        if !self.area.is_empty() {
            self.area.truncate(k);
        }
        before - k
    }

    /// Reorder the particles: particle `k` of the result is particle `order[k]` of `self`.
    /// Every per-particle field moves with its particle; cut fissures are geometry and do not
    /// change. `order` must be a permutation of `0..len()` ([`Error::InvalidParameter`] names
    /// the first repeated or out-of-range entry otherwise).
    pub fn permute(&mut self, order: &[usize]) -> Result<()> {
        let n = self.len();
        let bad = |k: usize, v: usize| Error::InvalidParameter {
            name: "order",
            value: v as f64,
            reason: if k < n {
                "entry repeated or out of range: must be a permutation of 0..len()"
            } else {
                "length differs from the number of particles"
            },
        };
        if order.len() != n {
            return Err(bad(n, order.len()));
        }
        let mut seen = vec![false; n];
        for (k, &i) in order.iter().enumerate() {
            if i >= n || std::mem::replace(&mut seen[i], true) {
                return Err(bad(k, i));
            }
        }
        self.apply_order(order);
        Ok(())
    }

    /// [`Specimen::permute`] without the check (`order` is known to be a permutation).
    fn apply_order(&mut self, order: &[usize]) {
        fn gather<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            *v = order.iter().map(|&i| v[i]).collect();
        }
        gather(&mut self.position, order);
        gather(&mut self.velocity, order);
        gather(&mut self.stress, order);
        gather(&mut self.material, order);
        gather(&mut self.mode, order);
        if !self.area.is_empty() {
            gather(&mut self.area, order);
        }
    }

    /// Give every particle the area of its Voronoi cell among all the particles, clipped to the
    /// box `lo`–`hi` \[m\] the specimen stands for (issue 15: an imported or rotated particle
    /// set whose faces are not lattice rows). The cells tile the box, so the mass is ρ0 × the
    /// box's area whatever the packing, and a particle on a ragged face carries the material
    /// between it and the face. A cell is sought within 3Δx of its particle (a hole in the set
    /// wider than that is left empty). Errors: a box that is empty or not finite
    /// ([`Error::InvalidParameter`] naming `box_width` or `box_height`), a particle outside it
    /// ([`Error::InvalidParameter`] naming `position` with the particle's index as the value).
    pub fn with_voronoi_areas(mut self, lo: Vector, hi: Vector) -> Result<Self> {
        positive("box_width", hi.x - lo.x)?;
        positive("box_height", hi.y - lo.y)?;
        if let Some(i) = self
            .position
            .iter()
            .position(|p| !(p.cmpge(lo).all() && p.cmple(hi).all()))
        {
            return Err(Error::InvalidParameter {
                name: "position",
                value: i as f64,
                reason: "the particle with this index lies outside the Voronoi box",
            });
        }
        let dx = self.dx;
        // Buckets of side Δx over the box; a cell within R = 3Δx needs the neighbours within 2R.
        let nb = ((hi - lo) / dx).ceil().as_uvec2().max(glam::UVec2::ONE);
        let bucket = |p: Vector| {
            let c = ((p - lo) / dx).floor().as_ivec2();
            (c.x.clamp(0, nb.x as i32 - 1), c.y.clamp(0, nb.y as i32 - 1))
        };
        let mut start = vec![0usize; (nb.x * nb.y) as usize + 1];
        for &p in &self.position {
            let (bx, by) = bucket(p);
            start[(by as u32 * nb.x + bx as u32) as usize + 1] += 1;
        }
        for k in 1..start.len() {
            start[k] += start[k - 1];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; self.len()];
        for (i, &p) in self.position.iter().enumerate() {
            let (bx, by) = bucket(p);
            let b = (by as u32 * nb.x + bx as u32) as usize;
            members[fill[b]] = i as u32;
            fill[b] += 1;
        }
        let (r, reach) = (3.0 * dx, 6);
        let x = &self.position;
        self.area = x
            .par_iter()
            .enumerate()
            .map(|(i, &p)| {
                let (bx, by) = bucket(p);
                let ys = (by - reach).max(0)..=(by + reach).min(nb.y as i32 - 1);
                let xs = (bx - reach).max(0)..=(bx + reach).min(nb.x as i32 - 1);
                let near = ys
                    .flat_map(|cy| {
                        xs.clone()
                            .map(move |cx| (cy as u32 * nb.x + cx as u32) as usize)
                    })
                    .flat_map(|c| members[start[c]..start[c + 1]].iter())
                    .filter(|&&j| j as usize != i)
                    .map(|&j| x[j as usize]);
                clipped_cell_area(p, near, (lo, hi), r)
            })
            .collect();
        Ok(self)
    }

    /// Each particle's area \[m²\] (its volume per unit thickness; mass = ρ0 × area): dx² for
    /// every fill but the jittered one, whose particles get their Voronoi cells, and a set given
    /// [`Specimen::with_voronoi_areas`].
    pub fn areas(&self) -> Vec<f64> {
        if self.area.is_empty() {
            vec![self.dx * self.dx; self.len()]
        } else {
            self.area.clone()
        }
    }

    /// Put the particles in Morton (Z-order) of their lattice cells (size Δx), so particles
    /// that are close in space are close in memory and the neighbour passes read mostly cached
    /// data whatever order the specimen was assembled in (merged bodies, imported positions).
    /// Ties keep the input order, so the result is deterministic. Returns the permutation
    /// applied (`new[k] = old[order[k]]`).
    ///
    /// The simulation does not re-sort during a run: particles of a solid move a few Δx at
    /// most, so the order set here stays local (see `docs/performance.md` for the measured
    /// effect).
    ///
    /// ```
    /// use iksph::{Specimen, Vector};
    /// let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(4e-3, 4e-3), 1e-3).unwrap();
    /// let order = s.sort_spatially();
    /// // The first four particles are the lower-left 2 × 2 block.
    /// assert_eq!(&order[..4], &[0, 1, 4, 5]);
    /// ```
    pub fn sort_spatially(&mut self) -> Vec<usize> {
        let order = if self.is_empty() {
            Vec::new()
        } else {
            let (lo, _) = self.bounds();
            let key = |p: Vector| -> u64 {
                let c = ((p - lo) / self.dx).floor().max(Vector::ZERO);
                morton(
                    c.x.min(u32::MAX as f64) as u32,
                    c.y.min(u32::MAX as f64) as u32,
                )
            };
            let mut order: Vec<usize> = (0..self.len()).collect();
            order.sort_by_key(|&i| (key(self.position[i]), i));
            order
        };
        self.apply_order(&order);
        order
    }

    /// Initial failure modes (all `Intact` unless PDSM flagged particles).
    pub fn failure_modes(&self) -> &[FailureMode] {
        &self.mode
    }

    /// Zero-thickness fissures that cut bonds.
    pub fn cuts(&self) -> &[Fissure] {
        &self.cuts
    }

    /// Initial velocity field `v(x)` \[m/s\].
    pub fn with_velocity(mut self, v: impl Fn(Vector) -> Vector) -> Self {
        for (vel, &x) in self.velocity.iter_mut().zip(&self.position) {
            *vel = v(x);
        }
        self
    }

    /// Initial **total** stress field σ(x), tension-positive \[Pa\]. At build time it is split into
    /// the deviatoric stress S = dev σ and a density ρ with `p(ρ) = −tr σ/3` from the material's
    /// equation of state.
    pub fn with_stress(mut self, s: impl Fn(Vector) -> Stress) -> Self {
        for (st, &x) in self.stress.iter_mut().zip(&self.position) {
            *st = s(x);
        }
        self
    }

    /// Assign material `id` to every particle.
    pub fn with_material(mut self, id: u16) -> Self {
        self.material.iter_mut().for_each(|m| *m = id);
        self
    }

    /// Assign material `id` to the particles whose position satisfies `inside` (a layer, a
    /// seam, an inclusion); the others keep theirs. Returns how many it assigned.
    ///
    /// ```
    /// use iksph::{Specimen, Vector};
    /// let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    /// let n = s.set_material_where(1, |x| x.y < 0.005); // the lower half
    /// assert_eq!(n, 50);
    /// ```
    pub fn set_material_where(&mut self, id: u16, inside: impl Fn(Vector) -> bool) -> usize {
        let mut n = 0;
        for (m, &x) in self.material.iter_mut().zip(&self.position) {
            if inside(x) {
                *m = id;
                n += 1;
            }
        }
        n
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }
    /// `true` if there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
    /// Particle positions \[m\].
    pub fn positions(&self) -> &[Vector] {
        &self.position
    }
    /// Initial velocities \[m/s\].
    pub fn velocities(&self) -> &[Vector] {
        &self.velocity
    }
    /// Material id of every particle (an index into the builder's materials).
    pub fn material_ids(&self) -> &[u16] {
        &self.material
    }
    /// Lattice spacing Δx \[m\].
    pub fn dx(&self) -> f64 {
        self.dx
    }
    /// Axis-aligned bounding box of the particle *volumes* (centres ± Δx/2).
    pub fn bounds(&self) -> (Vector, Vector) {
        let (lo, hi) = self.position.iter().fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        (
            lo - Vector::splat(0.5 * self.dx),
            hi + Vector::splat(0.5 * self.dx),
        )
    }
}

/// Relax the jittered `n.0 × n.1` row-major `grid` of nodes (lattice origin and spacing `lo`,
/// `dx`; `member`: the node is in the region) toward a vanishing kernel-gradient sum
/// ([`Packing::Relaxed`]): Jacobi steps `x_i ← x_i − 0.1 Δx² E_i`, `E_i = Σ_j Δx² ∇_i W_ij`
/// over the member nodes and, within `2h + Δx` of a box face that the region fills, over
/// their mirror images across that face (the ghosts a mirror wall on it would add; across two
/// faces at a corner), each offset from its lattice node clamped to ±Δx/2 per axis (and
/// held at zero across a face for the outermost rows and columns), until max |E_i| Δx ≤ 0.005
/// or 1 000 steps. Nodes within `2h + Δx` of a non-member node, or of a box face the region
/// does not fill, keep their jittered places. Each step reads the previous positions only, so
/// the result does not depend on the thread count.
fn relax(grid: &mut [Vector], n: (usize, usize), member: &[bool], (lo, dx): (Vector, f64), h: f64) {
    use crate::kernel::{CubicSpline, Kernel};
    // Nodes that can lie within the support 2h: 2h plus two offsets of at most Δx/2.
    let reach = (2.0 * h / dx + 1.0).ceil() as usize;
    let window = |c: usize, len: usize| c.saturating_sub(reach)..(c + reach + 1).min(len);
    // A face the region fills (every node of the outermost row or column is a member) is a
    // face of the specimen: mirrored there. Faces: left, right, bottom, top.
    let filled = [
        (0..n.1).all(|j| member[j * n.0]),
        (0..n.1).all(|j| member[j * n.0 + n.0 - 1]),
        (0..n.0).all(|i| member[i]),
        (0..n.0).all(|i| member[(n.1 - 1) * n.0 + i]),
    ];
    let planes = [lo.x, lo.x + n.0 as f64 * dx, lo.y, lo.y + n.1 as f64 * dx];
    let near = |k: usize| {
        let (i, j) = (k % n.0, k / n.0);
        [i < reach, i + reach >= n.0, j < reach, j + reach >= n.1]
    };
    // Free: every node of the window is a member and every face within reach is filled.
    let free: Vec<usize> = (0..n.0 * n.1)
        .filter(|&k| {
            let (i, j) = (k % n.0, k / n.0);
            near(k).iter().zip(&filled).all(|(&nr, &f)| !nr || f)
                && window(j, n.1).all(|jj| window(i, n.0).all(|ii| member[jj * n.0 + ii]))
        })
        .collect();
    let (v, kernel) = (dx * dx, CubicSpline);
    let sum = |grid: &[Vector], k: usize| {
        let (i, j) = (k % n.0, k / n.0);
        let p = grid[k];
        let close = near(k);
        // The x (y) coordinate maps of the images: the identity, then one mirror per face
        // within reach.
        let xs = [
            None,
            close[0].then_some(planes[0]),
            close[1].then_some(planes[1]),
        ];
        let ys = [
            None,
            close[2].then_some(planes[2]),
            close[3].then_some(planes[3]),
        ];
        let mut e = Vector::ZERO;
        for jj in window(j, n.1) {
            for ii in window(i, n.0) {
                let m = jj * n.0 + ii;
                let q = grid[m];
                for (a, mx) in xs.iter().enumerate() {
                    for (b, my) in ys.iter().enumerate() {
                        let image = (a == 0 || mx.is_some()) && (b == 0 || my.is_some());
                        if !image || (a == 0 && b == 0 && m == k) {
                            continue;
                        }
                        let g = Vector::new(
                            mx.map_or(q.x, |f| 2.0 * f - q.x),
                            my.map_or(q.y, |f| 2.0 * f - q.y),
                        );
                        let x = p - g;
                        e += kernel.grad(x, x.length(), h) * v;
                    }
                }
            }
        }
        e
    };
    // The outermost rows and columns stay on their lattice row (`Packing::Jittered`): they
    // move, and are relaxed, only along their face.
    let movable = |k: usize| {
        let (i, j) = (k % n.0, k / n.0);
        Vector::new(
            if i == 0 || i + 1 == n.0 { 0.0 } else { 1.0 },
            if j == 0 || j + 1 == n.1 { 0.0 } else { 1.0 },
        )
    };
    for _ in 0..1000 {
        let e: Vec<Vector> = free
            .par_iter()
            .map(|&k| sum(grid, k) * movable(k))
            .collect();
        if e.iter().all(|g| g.length() * dx <= 0.005) {
            return;
        }
        for (&k, g) in free.iter().zip(&e) {
            let node = lo + Vector::new((k % n.0) as f64 + 0.5, (k / n.0) as f64 + 0.5) * dx;
            let off = (grid[k] - *g * (0.1 * v) - node)
                .clamp(Vector::splat(-0.5 * dx), Vector::splat(0.5 * dx));
            grid[k] = node + off;
        }
    }
}

/// Area of the Voronoi cell of node (i, j) of the `n.0 × n.1` row-major `grid` of points,
/// clipped to the box `(lo, hi)`: the box ∩ a 5Δx square around the point, cut by the
/// bisector half-plane of every node within two rows and columns (enough for offsets up to
/// Δx/2), then the shoelace formula.
fn voronoi_area(
    grid: &[Vector],
    n: (usize, usize),
    (i, j): (usize, usize),
    bounds: (Vector, Vector),
    dx: f64,
) -> f64 {
    let range = |c: usize, len: usize| c.saturating_sub(2)..(c + 3).min(len);
    let near = range(j, n.1)
        .flat_map(|jj| range(i, n.0).map(move |ii| (ii, jj)))
        .filter(|&c| c != (i, j))
        .map(|(ii, jj)| grid[jj * n.0 + ii]);
    clipped_cell_area(grid[j * n.0 + i], near, bounds, 2.5 * dx)
}

/// Area of the Voronoi cell of `p` among the points `near`, clipped to the box `(lo, hi)` and
/// to the square of half-side `r` about `p`: that square ∩ the box, cut by the bisector
/// half-plane of every point of `near` within 2r, then the shoelace formula.
fn clipped_cell_area(
    p: Vector,
    near: impl Iterator<Item = Vector>,
    (lo, hi): (Vector, Vector),
    r: f64,
) -> f64 {
    let (a, b) = (
        (p - Vector::splat(r)).max(lo),
        (p + Vector::splat(r)).min(hi),
    );
    let mut poly = vec![a, Vector::new(b.x, a.y), b, Vector::new(a.x, b.y)];
    for q in near {
        if (q - p).length_squared() <= 4.0 * r * r {
            let (m, d) = ((p + q) * 0.5, q - p);
            poly = clip_half_plane(&poly, |x| (x - m).dot(d));
        }
    }
    polygon_area(&poly).abs()
}

/// The part of the convex polygon `poly` where `f(x) ≤ 0` (Sutherland–Hodgman, one edge).
fn clip_half_plane(poly: &[Vector], f: impl Fn(Vector) -> f64) -> Vec<Vector> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        let (fa, fb) = (f(a), f(b));
        if fa <= 0.0 {
            out.push(a);
        }
        if (fa <= 0.0) != (fb <= 0.0) {
            out.push(a + (b - a) * (fa / (fa - fb)));
        }
    }
    out
}

/// Interleave the bits of `x` (even bits) and `y` (odd bits): the Morton (Z-order) key.
fn morton(x: u32, y: u32) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut v = v as u64;
        v = (v | (v << 16)) & 0x0000_FFFF_0000_FFFF;
        v = (v | (v << 8)) & 0x00FF_00FF_00FF_00FF;
        v = (v | (v << 4)) & 0x0F0F_0F0F_0F0F_0F0F;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        (v | (v << 1)) & 0x5555_5555_5555_5555
    }
    spread(x) | (spread(y) << 1)
}

/// The most vertices [`Specimen::polygon`] accepts (the crossing test compares edge pairs whose
/// x ranges overlap; 10 000 vertices are well under a second in the worst case).
pub const MAX_POLYGON_VERTICES: usize = 10_000;

/// Signed area of a polygon (shoelace formula; positive counter-clockwise) \[m²\].
pub fn polygon_area(v: &[Vector]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum::<f64>()
}

/// Orientation of c against the line a→b: > 0 left, < 0 right, 0 on it.
fn orient(a: Vector, b: Vector, c: Vector) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Do the closed segments p–q and r–s intersect (touching counts)?
fn segments_meet(p: Vector, q: Vector, r: Vector, s: Vector) -> bool {
    let (d1, d2) = (orient(r, s, p), orient(r, s, q));
    let (d3, d4) = (orient(p, q, r), orient(p, q, s));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: Vector, b: Vector, c: Vector, d: f64| {
        d == 0.0 && c.cmpge(a.min(b)).all() && c.cmple(a.max(b)).all()
    };
    on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4)
}

/// Refuse a polygon with too many vertices, a zero area, or two non-adjacent edges that meet.
fn check_simple(v: &[Vector]) -> Result<()> {
    let n = v.len();
    if n > MAX_POLYGON_VERTICES {
        return Err(Error::InvalidParameter {
            name: "polygon_vertices",
            value: n as f64,
            reason: "a polygon may have at most 10 000 vertices",
        });
    }
    let (lo, hi) = v.iter().fold(
        (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        ),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    // Edges by their smallest x; each is compared with the later ones whose x range overlaps.
    let edge = |i: usize| (v[i], v[(i + 1) % n]);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (p, q) = edge(a);
        let (r, s) = edge(b);
        p.x.min(q.x).total_cmp(&r.x.min(s.x))
    });
    for (k, &a) in order.iter().enumerate() {
        let (p, q) = edge(a);
        let right = p.x.max(q.x);
        for &b in &order[k + 1..] {
            let (r, s) = edge(b);
            if r.x.min(s.x) > right {
                break;
            }
            let adjacent = (a + 1) % n == b || (b + 1) % n == a;
            if !adjacent && segments_meet(p, q, r, s) {
                let (i, j) = (a.min(b), a.max(b));
                return Err(Error::SelfIntersectingPolygon {
                    edges: [[i, (i + 1) % n], [j, (j + 1) % n]],
                });
            }
        }
    }
    // A simple polygon whose area is a vanishing fraction of its bounding box is degenerate
    // (collinear vertices); a bow-tie's area can cancel, so it is refused above first.
    let area = polygon_area(v);
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    if area.is_nan() || area.abs() <= 1e-12 * w * h {
        return Err(Error::DegeneratePolygon { area: area.abs() });
    }
    Ok(())
}

/// At least 3 finite vertices, no two edges crossing.
pub(crate) fn check_polygon(vertices: &[Vector]) -> Result<()> {
    if vertices.len() < 3 {
        return Err(Error::InvalidParameter {
            name: "polygon_vertices",
            value: vertices.len() as f64,
            reason: "a polygon needs at least 3 vertices",
        });
    }
    if let Some(i) = vertices.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFiniteInput {
            name: "polygon_vertex",
            index: i,
        });
    }
    check_simple(vertices)
}

/// Even–odd point-in-polygon test.
pub fn point_in_polygon(p: Vector, v: &[Vector]) -> bool {
    let mut inside = false;
    let mut j = v.len() - 1;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}
