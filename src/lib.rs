//! # iksph — improved-kernel SPH for crack propagation in rock
//!
//! A 2-D plane-strain, updated-Lagrangian smoothed-particle-hydrodynamics library for
//! elastic–brittle rock, implementing the IKSPH method of *"An improved form of smoothed particle
//! hydrodynamics method for crack propagation simulation applied in rock mechanics"* (Int. J.
//! Mining Sci. Tech. 31 (2021)).
//!
//! The core [`Simulation`] is generic over a [`Kernel`](kernel::Kernel), an
//! [`EquationOfState`](eos::EquationOfState), a [`FailureCriterion`](failure::FailureCriterion),
//! a [`NeighbourSearch`](neighbour::NeighbourSearch), a fracture [`Coupling`](coupling::Coupling)
//! (how the fracture flag ξ acts) and a tuple of [`Effect`](effects::Effect)s, all resolved at
//! compile time; [`SimulationView`] is any of them behind one object-safe trait.
//!
//! **Sign convention.** Stresses are tension-positive, `σ = −p I + S`, with the pressure p
//! compression-positive; `x_ij = x_i − x_j`; SI units throughout; plane strain, per metre of
//! thickness. See `docs/notation.md`.
//!
//! ## Modules
//!
//! | module | what |
//! |---|---|
//! | [`simulation`] (re-exported at the root) | [`Simulation`], its [`Builder`], the step, [`SimulationView`] |
//! | [`kernel`], [`eos`], [`failure`], [`neighbour`], [`coupling`] | the plug-in traits and their implementations |
//! | [`effects`] | optional physics: viscosity, artificial stress, XSPH, gravity, energy, Type I boundaries, crack contact |
//! | [`material`], [`physics`] | elastic constants and materials; the stress update |
//! | [`specimen`] | [`Specimen`]: particle sets (lattice fills, shapes, Morton order) |
//! | [`fissure`] | PDSM fissure seeding |
//! | [`boundary`] | walls and rigid platens: mirror ghosts or a dummy lattice |
//! | [`loading`] | loading runs: platens, curves, samples, records, stop options |
//! | [`cracks`] | crack analytics: cracks, flaw tips, coalescence, the curve's thresholds |
//! | [`paper`] | the paper's specimens, one file each |
//! | `report` (feature `report`) | pictures, CSV and `summary.json` of a run |
//! | [`scene`] | scene files (TOML): checking, planning, running |
//! | [`checkpoint`], [`files`], [`vtk`] | checkpoints; atomic files; ParaView output |
//! | [`accuracy`] | what accuracy costs: reference problems with known answers, per knob |
//!
//! ## Features
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `report` | yes | the `report` module and `scene::run` (png, font8x8, serde_json) |
//! | `cli` | yes | the `iksph` command (clap), implies `report` |
//!
//! With `default-features = false` the library compiles the solver, scenes (parse, check,
//! simulation), checkpoints and VTK output only.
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

pub mod accuracy;
pub mod boundary;
pub mod checkpoint;
pub mod confinement;
pub mod coupling;
pub mod cracks;
pub mod damage;
pub mod effects;
pub mod eos;
mod error;
pub mod failure;
pub mod files;
pub mod fissure;
pub mod heterogeneity;
pub mod in_situ;
pub mod kernel;
pub mod loading;
pub mod material;
mod math;
mod memory;
pub mod neighbour;
pub mod opening;
pub mod paper;
pub mod peers;
pub mod physics;
#[cfg(feature = "report")]
pub mod report;
pub mod scene;
pub mod shielding;
pub mod simulation;
pub mod specimen;
pub mod tunnel;
pub mod vtk;

pub use error::{Error, Result};

/// The README's embedding example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
pub use material::{Elastic, Material};
pub use math::{DIM, Matrix, Principal, Stress, Vector, at, outer};
pub use simulation::{
    Builder, MAX_COURANT, PairStatistics, PassTimes, Simulation, SimulationView, TimeStep,
};
pub use specimen::Specimen;

/// The names an embedding program usually needs.
pub mod prelude {
    pub use crate::boundary::{Slip, Wall, WallModel};
    pub use crate::coupling::{Coupling, DefaultCoupling, PairMask, RowMask, StressDegradation};
    pub use crate::damage::{BandOnset, CrackBand, ResidualFriction};
    pub use crate::effects::{
        ArtificialStress, ArtificialViscosity, CrackContact, EnergyEquation, Gravity,
        PrescribedVelocity, RepulsiveBoundary, Xsph,
    };
    pub use crate::eos::{Linear, MieGruneisen};
    pub use crate::failure::{FailureMode, MohrCoulomb, NoFailure};
    pub use crate::fissure::{Fissure, Pdsm, PdsmAction};
    pub use crate::kernel::{CubicSpline, WendlandC2};
    pub use crate::neighbour::{BruteForce, CellList};
    pub use crate::{
        Elastic, Error, Material, Simulation, SimulationView, Specimen, Stress, TimeStep, Vector,
    };
}
