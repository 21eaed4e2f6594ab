//! The Brazilian disc (indirect tension, PHYSICS.md C5).

use super::{RockSim, paper_rock, paper_strength, platen_sim};
use crate::coupling::{Coupling, DefaultCoupling};
use crate::damage::CrackBand;
use crate::error::Result;
use crate::failure::MohrCoulomb;
use crate::loading::{Curve, LoadingOptions, Record, Sample};
use crate::material::Elastic;
use crate::math::Vector;
use crate::simulation::SimulationView;
use crate::specimen::Specimen;

/// Brazilian disc (indirect tension, PHYSICS.md C5): a disc of diameter D with two flats cut at
/// `y = ±R cos α`, so that two frictionless flat platens load it over an arc 2α (Hondros).
#[derive(Clone, Debug)]
pub struct Brazilian {
    /// Diameter D \[m\].
    pub diameter: f64,
    /// Particle spacing \[m\].
    pub dx: f64,
    /// Loading arc 2α \[rad\].
    pub arc: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength.
    pub strength: MohrCoulomb,
    /// Platen closing speed \[m/s\].
    pub platen_speed: f64,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
    /// Tensile softening over a crack band ([`paper_crack_band`](super::paper_crack_band) by
    /// default; `None`: tensile failure is instantaneous, the paper's method).
    pub crack_band: Option<CrackBand>,
}

impl Brazilian {
    /// D = 50 mm, 2α = 20°, paper rock and strength.
    pub fn new(dx: f64) -> Self {
        Self {
            diameter: 0.05,
            dx,
            arc: 20f64.to_radians(),
            rock: paper_rock(),
            strength: paper_strength(),
            platen_speed: 0.012,
            viscosity: (0.3, 0.3),
            crack_band: Some(super::paper_crack_band()),
        }
    }
    /// Hondros factor for the centre tensile stress, `(sin 2α − α)/α` (0.960 at 2α = 20°).
    pub fn hondros_factor(&self) -> f64 {
        let a = 0.5 * self.arc;
        ((2.0 * a).sin() - a) / a
    }
    /// Expected peak load per thickness `σ_t π D / (2 · Hondros factor)` \[N/m\].
    pub fn expected_peak_load(&self) -> f64 {
        self.strength.tensile_strength() * std::f64::consts::PI * self.diameter
            / (2.0 * self.hondros_factor())
    }
    /// One P-wave transit across the disc \[s\].
    pub fn transit_time(&self) -> f64 {
        self.diameter / self.rock.p_wave_speed()
    }
    /// The flattened disc, in Morton order ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<Specimen> {
        let r = 0.5 * self.diameter;
        let flat = r * (0.5 * self.arc).cos();
        let mut s = Specimen::disc(Vector::ZERO, r, self.dx)?;
        s.retain(|x| x.y.abs() < flat);
        s.sort_spatially();
        Ok(s)
    }
    /// Build the simulation with the default coupling.
    pub fn build(&self) -> Result<RockSim> {
        self.build_with_coupling(DefaultCoupling::default())
    }
    /// Build the simulation with another fracture coupling.
    pub fn build_with_coupling<C: Coupling>(&self, coupling: C) -> Result<RockSim<C>> {
        platen_sim(
            self.specimen()?,
            None,
            self.rock,
            (self.strength, self.crack_band),
            coupling,
            (self.platen_speed, 5.0 * self.transit_time()),
            self.viscosity,
        )
    }
    /// Run ([`Curve::LoadPerThickness`]): `strain` = platen closure / D, `stress` = load per
    /// thickness P' \[N/m\].
    pub fn run(
        &self,
        sim: &mut dyn SimulationView,
        opts: &LoadingOptions,
        observe: &mut dyn FnMut(&Sample),
    ) -> Result<Record> {
        let size = Vector::splat(self.diameter);
        crate::loading::run_curve(sim, opts, (Curve::LoadPerThickness, size, 0.0), observe)
    }
}
