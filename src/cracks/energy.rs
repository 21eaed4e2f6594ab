//! Where the crack band's energy went at a stage: into the cracks (their own particles and the
//! softening fringe beside them) or elsewhere.
//!
//! A crack band dissipates in every particle that has started to soften, not only in the
//! failed ones the cracks are made of. Each particle's dissipated energy
//! ([`Snapshot::dissipated`](crate::loading::Snapshot::dissipated)) goes to
//! - the crack it belongs to, when it is failed and part of a crack;
//! - else (a softening particle, or a failed one in a set below the crack size) the crack of
//!   the nearest crack particle within the fringe radius (2h, the kernel's support: the
//!   particles a crack's pairs reach), nearest by reference position, ties to the lower
//!   particle index;
//! - else nowhere: the **diffuse** part (softening particles and small failed sets farther
//!   than 2h from every crack).

use super::graph::neighbours;
use crate::math::Vector;
use serde::Serialize;

/// The crack band's dissipated energy at one stage, split by where it went: a crack gets its
/// particles' energy and that of its fringe (the softening particles outside every crack whose
/// nearest crack particle within 2h, the kernel's support, is its; ties to the lower particle
/// index); the rest is diffuse.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct StageEnergy {
    /// Dissipated by every particle \[J per m of thickness\].
    pub total_j_per_m: f64,
    /// By the cracks that are not blobs, with their fringes \[J/m\].
    pub cracks_j_per_m: f64,
    /// The summed length of those cracks \[m\].
    pub crack_length_m: f64,
    /// By the blobs, with their fringes \[J/m\].
    pub blobs_j_per_m: f64,
    /// Elsewhere \[J/m\]: the softening particles, and the failed ones in sets below the crack
    /// size, farther than the fringe radius from every crack.
    pub diffuse_j_per_m: f64,
}

impl StageEnergy {
    /// The energy of the cracks per unit crack length \[J/m²\]: the energy per unit crack area
    /// to set against G_f (a crack band of G_f that opens one straight crack gives G_f). `None`
    /// without a crack that is not a blob.
    pub fn per_crack_length(&self) -> Option<f64> {
        (self.crack_length_m > 0.0).then(|| self.cracks_j_per_m / self.crack_length_m)
    }
}

/// The energy of each set (`sets`: particle indices) with its fringe of radius `radius` \[m\],
/// and the rest: `(per set, diffuse)`. `dissipated[i]` is particle i's energy, `positions[i]`
/// its reference position.
pub(super) fn attribute(
    positions: &[Vector],
    dissipated: &[f64],
    sets: &[Vec<usize>],
    radius: f64,
) -> (Vec<f64>, f64) {
    let mut set_of = vec![usize::MAX; positions.len()];
    for (q, set) in sets.iter().enumerate() {
        for &i in set {
            set_of[i] = q;
        }
    }
    let mut per_set = vec![0.0; sets.len()];
    // Members first, then the softening particles outside every set.
    let members: Vec<usize> = sets.iter().flatten().copied().collect();
    let fringe: Vec<usize> = (0..positions.len())
        .filter(|&i| set_of[i] == usize::MAX && dissipated[i] > 0.0)
        .collect();
    for &i in &members {
        per_set[set_of[i]] += dissipated[i];
    }
    let points: Vec<Vector> = members
        .iter()
        .chain(&fringe)
        .map(|&i| positions[i])
        .collect();
    let (offsets, near) = neighbours(&points, radius);
    let mut diffuse = 0.0;
    for (k, &i) in fringe.iter().enumerate() {
        let row = members.len() + k;
        let nearest = near[offsets[row] as usize..offsets[row + 1] as usize]
            .iter()
            .map(|&j| j as usize)
            .filter(|&j| j < members.len())
            .min_by(|&a, &b| {
                let d = |j: usize| (points[j] - points[row]).length_squared();
                d(a).total_cmp(&d(b)).then(members[a].cmp(&members[b]))
            });
        match nearest {
            Some(j) => per_set[set_of[members[j]]] += dissipated[i],
            None => diffuse += dissipated[i],
        }
    }
    (per_set, diffuse)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row of three crack particles, one fringe particle beside it, one far away: the fringe
    /// goes to the crack, the far one is diffuse, and nothing is lost.
    #[test]
    fn the_fringe_goes_to_the_nearest_crack_and_the_rest_is_diffuse() {
        let p = |x: f64, y: f64| Vector::new(x, y);
        let positions = [
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(2.0, 0.0),
            p(1.0, 1.5),  // fringe of set 0
            p(10.0, 0.0), // set 1
            p(10.0, 1.0), // fringe of set 1
            p(5.5, 5.0),  // diffuse
            p(3.0, 3.0),  // intact
        ];
        let dissipated = [1.0, 2.0, 3.0, 0.5, 4.0, 0.25, 0.125, 0.0];
        let sets = vec![vec![0, 1, 2], vec![4]];
        let (per_set, diffuse) = attribute(&positions, &dissipated, &sets, 2.0);
        assert_eq!(per_set, vec![6.5, 4.25]);
        assert_eq!(diffuse, 0.125);
        // A fringe particle between two cracks goes to the nearer one, ties to the lower index.
        let positions = [p(0.0, 0.0), p(3.0, 0.0), p(1.6, 0.0), p(1.5, 1.0)];
        let (per_set, diffuse) =
            attribute(&positions, &[0.0, 0.0, 1.0, 2.0], &[vec![0], vec![1]], 2.0);
        assert_eq!((per_set, diffuse), (vec![2.0, 1.0], 0.0));
    }
}
