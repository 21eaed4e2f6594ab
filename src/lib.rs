//! # iksph — improved-kernel SPH for crack propagation in rock
//!
//! A 2-D plane-strain, updated-Lagrangian smoothed-particle-hydrodynamics library for
//! elastic–brittle rock, implementing the IKSPH method of *"An improved form of smoothed particle
//! hydrodynamics method for crack propagation simulation applied in rock mechanics"* (Int. J.
//! Mining Sci. Tech. 31 (2021)).
//!
//! The core [`Simulation`] is generic over a [`Kernel`](kernel::Kernel), an
//! [`EquationOfState`](eos::EquationOfState), a [`FailureCriterion`](failure::FailureCriterion),
//! a [`NeighbourSearch`](neighbour::NeighbourSearch), a [`KernelMask`](mask::KernelMask) (the
//! fracture flag ξ) and a tuple of [`Effect`](effects::Effect)s, all resolved at compile time.
//!
//! **Sign convention.** Stresses are tension-positive, `σ = −p I + S`, with the pressure p
//! compression-positive; `x_ij = x_i − x_j`; SI units throughout; plane strain, per metre of
//! thickness. See `docs/notation.md`.
//!
//! ```
//! use iksph::prelude::*;
//! let rock = Elastic::new(2600.0, 17e9, 0.14)?;
//! let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.02), 1e-3)?
//!     .with_velocity(|x| Vector::new(0.0, -0.01 * x.y / 0.02));
//! let mut sim = Simulation::builder(specimen).material(Material::elastic(rock)).build()?;
//! sim.run_steps(5)?;
//! assert!(sim.linear_momentum().is_finite());
//! # Ok::<(), iksph::Error>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod boundary;
pub mod checkpoint;
pub mod effects;
pub mod eos;
mod error;
pub mod failure;
pub mod fissure;
pub mod kernel;
pub mod mask;
pub mod material;
mod math;
pub mod neighbour;
pub mod output;
pub mod physics;
pub mod reference;
pub mod scenarios;
pub mod scene;
pub mod setup;
mod simulation;
pub mod specimens;
pub mod vtk;

pub use error::{Error, Result};

/// The README's embedding example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
pub use material::{Elastic, Material};
pub use math::{DIM, Matrix, Principal, Stress, Vector, at, outer};
pub use setup::Specimen;
pub use simulation::{Builder, MAX_COURANT, PairStatistics, PassTimes, Simulation, TimeStep};

/// The names an embedding program usually needs.
pub mod prelude {
    pub use crate::boundary::{Slip, Wall};
    pub use crate::effects::{
        ArtificialStress, ArtificialViscosity, CrackContact, EnergyEquation, Gravity,
        PrescribedVelocity, RepulsiveBoundary, Xsph,
    };
    pub use crate::eos::{Linear, MieGruneisen};
    pub use crate::failure::{FailureMode, MohrCoulomb, NoFailure};
    pub use crate::fissure::{Fissure, Pdsm, PdsmAction};
    pub use crate::kernel::{CubicSpline, WendlandC2};
    pub use crate::mask::{NoMask, PairMask, RowMask, StressDegradation};
    pub use crate::neighbour::{BruteForce, CellList};
    pub use crate::{Elastic, Error, Material, Simulation, Specimen, Stress, TimeStep, Vector};
}
