//! One dispatch at start-up from a checked scene ([`Built`]) to the monomorphised simulation
//! it needs, handed back as a [`SimulationView`].
//!
//! What is chosen at compile time, and so costs nothing when a scene leaves it out: the failure
//! criterion and the fracture coupling (none, or Mohr–Coulomb with one of the three couplings),
//! artificial stress (it needs W per pair and a per-particle scratch) and XSPH (W per pair and
//! a position-velocity array): 4 × 2 × 2 = 16 simulation types. What is chosen at run time, as an
//! `Option` effect: artificial viscosity and crack contact (pair terms only; when absent, one
//! predictable branch per pair), gravity and damping (one branch per particle each). Measured with
//! `cargo bench -p iksph-benches --bench scene`.

use super::SceneEos;
use super::validate::Built;
use crate::coupling::{Coupling, CouplingKind, PairMask, RowMask, StressDegradation};
use crate::effects::{ArtificialViscosity, CrackContact, Damping, Effect, Gravity};
use crate::failure::{FailureCriterion, NoFailure};
use crate::kernel::CubicSpline;
use crate::material::Material;
use crate::neighbour::CellList;
use crate::simulation::{Simulation, SimulationView};

/// The simulation type of a scene: everything but the failure criterion, the coupling and the
/// effects tuple is fixed.
pub type SceneSim<F, C, X> = Simulation<CubicSpline, SceneEos, F, CellList, C, X>;

/// The effects tuple of a scene with artificial stress `S` and XSPH `P` (each the effect or
/// `()`): viscosity, artificial stress, crack contact, XSPH, gravity, damping, in the order
/// their terms are summed.
type Effects<S, P> = (
    Option<ArtificialViscosity>,
    S,
    Option<CrackContact>,
    P,
    Option<Gravity>,
    Option<Damping>,
);

/// Build the simulation of a checked scene.
///
/// # Errors
/// What [`Builder::build`](crate::Builder::build) finds only with the whole particle set
/// (coincident particles, say).
pub(super) fn simulation(b: &Built) -> crate::Result<Box<dyn SimulationView>> {
    match (b.strength, b.coupling) {
        (None, _) => stress(b, NoFailure, StressDegradation),
        (Some(mc), CouplingKind::StressDegradation) => stress(b, mc, StressDegradation),
        (Some(mc), CouplingKind::PairMask) => stress(b, mc, PairMask),
        (Some(mc), CouplingKind::RowMask) => stress(b, mc, RowMask),
    }
}

/// The failure criterion of a `[[regions]]` or `[[bodies]]` material, from its Mohr–Coulomb strength (`None`
/// without a criterion).
trait FromStrength: Sized {
    fn of(strength: &Option<crate::failure::MohrCoulomb>) -> Self;
}

impl FromStrength for NoFailure {
    fn of(_: &Option<crate::failure::MohrCoulomb>) -> Self {
        NoFailure
    }
}

impl FromStrength for crate::failure::MohrCoulomb {
    fn of(strength: &Option<crate::failure::MohrCoulomb>) -> Self {
        strength.expect("a region of a scene with a criterion has a strength")
    }
}

fn stress<F, C>(b: &Built, f: F, c: C) -> crate::Result<Box<dyn SimulationView>>
where
    F: FailureCriterion + FromStrength + 'static,
    C: Coupling,
{
    match b.effects.artificial_stress {
        Some(s) => xsph(b, f, c, s),
        None => xsph(b, f, c, ()),
    }
}

fn xsph<F, C, S>(b: &Built, f: F, c: C, s: S) -> crate::Result<Box<dyn SimulationView>>
where
    F: FailureCriterion + FromStrength + 'static,
    C: Coupling,
    S: Effect + 'static,
{
    match b.effects.xsph {
        Some(p) => build(b, f, c, s, p),
        None => build(b, f, c, s, ()),
    }
}

fn build<F, C, S, P>(b: &Built, f: F, c: C, s: S, p: P) -> crate::Result<Box<dyn SimulationView>>
where
    F: FailureCriterion + FromStrength + 'static,
    C: Coupling,
    S: Effect + 'static,
    P: Effect + 'static,
{
    let e = &b.effects;
    let effects: Effects<S, P> = (e.viscosity, s, e.crack_contact, p, e.gravity, e.damping);
    let mut materials = vec![Material::new(b.eos, b.rock.shear_modulus(), f)?];
    for (rock, eos, strength) in &b.materials {
        materials.push(Material::new(*eos, rock.shear_modulus(), F::of(strength))?);
    }
    let mut builder = Simulation::builder(b.specimen.clone())
        .materials(materials)
        .coupling(c)
        .nonlocal_failure(b.nonlocal_failure)
        .band_onset(b.band_onset)
        .crack_shielding(b.crack_shielding)
        .smoothing_ratio(b.h_over_dx)
        .time_step(b.time_step)
        .gradient_correction(e.gradient_correction)
        .corrected_momentum(e.corrected_momentum);
    if !b.crack_bands.is_empty() {
        builder = builder.crack_bands(b.crack_bands.clone());
    }
    if let Some(w) = b.weibull {
        builder = builder.strength_heterogeneity(w);
    }
    if let Some(f) = b.friction {
        builder = builder.residual_friction(f);
    }
    if let Some(l) = b.nonlocal_radius {
        builder = builder.nonlocal_radius(l);
    }
    if let Some(c) = &b.confinement {
        builder = builder.confinement(c.clone());
    }
    for e in &b.excavations {
        builder = builder.excavation(e.clone());
    }
    for w in &b.walls {
        builder = builder.wall(w.clone());
    }
    let sim: SceneSim<F, C, Effects<S, P>> = builder.effects(effects).build()?;
    Ok(Box::new(sim))
}
