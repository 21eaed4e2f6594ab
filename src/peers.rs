//! The two cases iksph's speed is compared on with other codes (issue 18; `docs/performance.md`):
//! the same physics, resolution and neighbour count as the peer's input, so that particle-steps
//! per second compare like with like. Neither peer is a dependency: `examples/peers.rs` and
//! `cargo bench -p iksph-benches --bench peers` time iksph's side; the peers' command lines are
//! in `docs/performance.md`.
//!
//! | case | peer | what |
//! |---|---|---|
//! | [`lammps_plate`] | LAMMPS MACHDYN `smd/ulsph` (`../shared/peers/lammps-ulsph-plate.in`) | an elastic N × N plate in slow compression |
//! | [`pysph_rings`] | PySPH's colliding elastic rings (Gray, Monaghan & Swift 2001) | two rubber rings meeting at 0.059 c0 |

use crate::coupling::DefaultCoupling;
use crate::effects::{ArtificialStress, ArtificialViscosity, EnergyEquation, Xsph};
use crate::eos::Linear;
use crate::error::{Result, positive};
use crate::failure::NoFailure;
use crate::kernel::CubicSpline;
use crate::material::{Elastic, Material};
use crate::math::Vector;
use crate::neighbour::CellList;
use crate::simulation::{Simulation, TimeStep};
use crate::specimen::Specimen;

/// The simulation of [`lammps_plate`]: linear EOS, no failure, artificial viscosity only.
pub type PlateSim =
    Simulation<CubicSpline, Linear, NoFailure, CellList, DefaultCoupling, (ArtificialViscosity,)>;

/// The effects of [`pysph_rings`]: viscosity, artificial stress, XSPH and the energy equation.
pub type RingsEffects = (ArtificialViscosity, ArtificialStress, Xsph, EnergyEquation);

/// The simulation of [`pysph_rings`].
pub type RingsSim =
    Simulation<CubicSpline, Linear, NoFailure, CellList, DefaultCoupling, RingsEffects>;

/// LAMMPS's plate (`../shared/peers/lammps-ulsph-plate.in`, MACHDYN `smd/ulsph` with
/// `*DENSITY_CONTINUITY *VELOCITY_GRADIENT *NO_GRADIENT_CORRECTION`): an `n × n` square lattice
/// of spacing Δx = 0.5 mm (n = 200: 40 000 particles), ρ0 = 2600 kg/m³, E = 17 GPa, ν = 0.14,
/// the linear EOS `p = K (ρ/ρ0 − 1)` (LAMMPS `*EOS_LINEAR`) and linear elastic shear
/// (`*STRENGTH_LINEAR`), cubic spline with h = 1.2 Δx (support 2.4 Δx, ≈ 20 neighbours), a Verlet
/// skin of 0.1 h, artificial viscosity α = 0.3, β = 0 (LAMMPS's Q1 = 0.3), no failure and no
/// walls, with the initial velocity `v_y = −0.01 y/H` \[m/s\] of a slow compression, H = n Δx.
///
/// The time step is [`TimeStep::Courant`] at 0.3. LAMMPS's fixed `0.3 h/c0` with the bulk sound
/// speed `c0 = √(K/ρ0)` = 1 740 m/s is Courant 0.61 by iksph's measure, which counts the
/// longitudinal signal speed `√(c0² + 4G/3ρ0)` = 2 617 m/s and the viscosity's signal, above its
/// limit [`crate::simulation::MAX_COURANT`]; a step costs the same whatever its length.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming `n` (< 4).
pub fn lammps_plate(n: usize) -> Result<PlateSim> {
    if n < 4 {
        return Err(crate::Error::InvalidParameter {
            name: "n",
            value: n as f64,
            reason: "the plate needs at least 4 × 4 particles",
        });
    }
    let dx = 0.5e-3;
    let rock = Elastic::new(2600.0, 17.0e9, 0.14)?;
    let height = n as f64 * dx;
    // Lattice points at (i + ½)Δx, i = 0 … n−1 (LAMMPS: `lattice sq` in the box −½Δx … (n−½)Δx,
    // the same lattice shifted by ½Δx).
    let plate = Specimen::rectangle(Vector::ZERO, Vector::splat(height), dx)?
        .with_velocity(|x| Vector::new(0.0, -0.01 * x.y / height));
    let material = Material::elastic(rock).with_eos(Linear::from_elastic(&rock));
    Simulation::builder(plate)
        .material(material)
        .smoothing_ratio(1.2)
        .time_step(TimeStep::Courant(0.3))
        .effects((ArtificialViscosity::new(0.3, 0.0)?,))
        .build()
}

/// PySPH's colliding rubber rings (`pysph/examples/solid_mech/rings.py`; Gray, Monaghan &
/// Swift 2001): two rings of inner radius 30 mm and outer radius 40 mm, centres 82 mm apart,
/// ρ0 = 1, E = 10⁷, ν = 0.3975 (model units), meeting at ±237.9 m/s (0.059 c0); square lattice
/// of spacing `dx` (PySPH: 0.5 mm, 17 608 particles), cubic spline with h = 1.5 Δx, the linear
/// EOS `p = c0² (ρ − ρ0)`, artificial viscosity α = β = 1, XSPH ε = 0.5, artificial stress
/// ε = 0.3 with n = 4, and the energy equation; Courant 0.3.
///
/// PySPH integrates with a predictor–corrector (two force evaluations per step); iksph's leapfrog
/// evaluates once per step, so compare particle-steps per second per force evaluation.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming `dx` (not finite and positive).
pub fn pysph_rings(dx: f64) -> Result<RingsSim> {
    let rubber = ring_rubber();
    let material = Material::elastic(rubber).with_eos(Linear::from_elastic(&rubber));
    Simulation::builder(colliding_rings(dx)?)
        .material(material)
        .smoothing_ratio(1.5)
        .time_step(TimeStep::Courant(0.3))
        .domain(Vector::splat(-0.5), Vector::splat(0.5))
        .effects((
            ArtificialViscosity::new(1.0, 1.0)?,
            ArtificialStress::new(0.3, 4)?,
            Xsph::new(0.5)?,
            EnergyEquation,
        ))
        .build()
}

/// The rings' rubber of Gray, Monaghan & Swift (2001), in model units: ρ0 = 1, E = 10⁷,
/// ν = 0.3975.
pub fn ring_rubber() -> Elastic {
    Elastic::new(1.0, 1.0e7, 0.3975).expect("valid constants")
}

/// The two rings of Gray, Monaghan & Swift (2001) on a square lattice of spacing `dx` \[m\]:
/// inner radius 30 mm, outer 40 mm, centres at x = ∓41 mm, moving at ±237.9 m/s towards each
/// other (0.059 c0). The left ring's particles come first (the first half).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming `dx` (not finite and positive).
pub fn colliding_rings(dx: f64) -> Result<Specimen> {
    let dx = positive("dx", dx)?;
    let v = 237.9;
    let left = Specimen::ring(Vector::new(-0.041, 0.0), 0.03, 0.04, dx)?
        .with_velocity(|_| Vector::new(v, 0.0));
    let right = Specimen::ring(Vector::new(0.041, 0.0), 0.03, 0.04, dx)?
        .with_velocity(|_| Vector::new(-v, 0.0));
    left.merge(right)
}
