//! Rectangular specimens under uniaxial compression between frictionless platens: the intact
//! UCS reference and the paper's specimens (1)–(3).

use super::{H_OVER_DX, RockSim, paper_rock, paper_strength, platen_sim};
use crate::coupling::{Coupling, DefaultCoupling};
use crate::cracks::CrackOptions;
use crate::damage::CrackBand;
use crate::error::Result;
use crate::failure::MohrCoulomb;
use crate::fissure::{Fissure, Pdsm, PdsmReport};
use crate::loading::{Curve, LoadingOptions, Record, Sample};
use crate::material::Elastic;
use crate::math::Vector;
use crate::simulation::SimulationView;
use crate::specimen::Specimen;

/// A rectangular specimen with pre-existing fissures under uniaxial compression between two
/// frictionless rigid platens (paper specimens 1–3 and the intact UCS reference).
#[derive(Clone, Debug)]
pub struct Compression {
    /// Name used for output files.
    pub name: &'static str,
    /// Width W \[m\].
    pub width: f64,
    /// Height H \[m\].
    pub height: f64,
    /// Particle spacing Δx \[m\].
    pub dx: f64,
    /// Fissures, seeded by PDSM.
    pub fissures: Vec<Fissure>,
    /// PDSM search radius as a multiple of h (the paper: 1).
    pub pdsm_radius_over_h: f64,
    /// Elastic constants.
    pub rock: Elastic,
    /// Strength.
    pub strength: MohrCoulomb,
    /// Platen closing speed (both platens together) \[m/s\].
    pub platen_speed: f64,
    /// Artificial viscosity (α, β).
    pub viscosity: (f64, f64),
    /// Tensile softening over a crack band ([`paper_crack_band`](super::paper_crack_band) by
    /// default; `None`: tensile failure is instantaneous, the paper's method).
    pub crack_band: Option<CrackBand>,
    /// Confining pressure σ3 ≥ 0 on the two sides \[Pa\] (issue 17; 0: uniaxial). With σ3 > 0
    /// the specimen starts in the isotropic in-plane stress −σ3 (σ_zz = −2νσ3, plane strain),
    /// held by the platens (which start from rest over their ramp) and by a
    /// [`Confinement`](crate::confinement::Confinement) of σ3 on the left and right faces, so
    /// the platens' axial stress reads σ1 directly.
    pub confining_pressure: f64,
}

impl Compression {
    fn base(name: &'static str, width: f64, height: f64, dx: f64) -> Self {
        Self {
            name,
            width,
            height,
            dx,
            fissures: Vec::new(),
            pdsm_radius_over_h: 1.0,
            rock: paper_rock(),
            strength: paper_strength(),
            platen_speed: 0.75 * height,
            viscosity: (0.3, 0.3),
            crack_band: Some(super::paper_crack_band()),
            confining_pressure: 0.0,
        }
    }

    /// Intact 50 × 100 mm specimen: the UCS reference (Mohr–Coulomb: 25.52 MPa).
    pub fn intact(dx: f64) -> Self {
        Self::base("intact_ucs", 0.05, 0.1, dx)
    }

    /// The intact specimen in a biaxial (plane-strain "triaxial") test at confinement σ3 \[Pa\]
    /// (issue 17): the strength envelope's reference, `σ1 = UCS + σ3 tan²(45° + φ/2)`.
    pub fn biaxial(dx: f64, sigma3: f64) -> Self {
        Self::base("biaxial", 0.05, 0.1, dx).confined(sigma3)
    }

    /// Specimen (1), paper Fig. 4–5: 50 × 100 mm, one 15 mm flaw at 45° through the centre.
    /// Platens close at 0.25 H/s (≈ 50 transits to its peak near 0.05 % strain).
    pub fn single_flaw(dx: f64) -> Self {
        let mut s = Self::base("single_flaw", 0.05, 0.1, dx);
        s.platen_speed = 0.25 * s.height;
        s.fissures = vec![
            Fissure::centred(Vector::new(0.025, 0.05), 0.015, 45f64.to_radians()).expect("valid"),
        ];
        s
    }

    /// Specimen (2), paper Fig. 6–7 (Bobet & Einstein 1998 geometry): 76.2 × 152.4 mm, two
    /// 12.7 mm flaws at 45°, stepped: the inner tips are 12.7 mm apart on a vertical ligament
    /// (bridging angle 90°; our reconstruction, the paper gives no ligament).
    /// Platens close at 0.15 H/s (≈ 40 transits to its peak near 0.035 % strain).
    pub fn two_flaws(dx: f64) -> Self {
        let mut s = Self::base("two_flaws", 0.0762, 0.1524, dx);
        s.platen_speed = 0.15 * s.height;
        let (a, lig) = (0.0127, 0.0127);
        let d = Vector::from_angle(45f64.to_radians()) * (0.5 * a);
        let c = Vector::new(0.0381, 0.0762);
        // Inner tips at c ∓ (0, lig/2).
        let lower = c - Vector::new(0.0, 0.5 * lig) - d;
        let upper = c + Vector::new(0.0, 0.5 * lig) + d;
        s.fissures = vec![
            Fissure::centred(lower, a, 45f64.to_radians()).expect("valid"),
            Fissure::centred(upper, a, 45f64.to_radians()).expect("valid"),
        ];
        s
    }

    /// Specimen (3), paper Fig. 8–9: 150 × 300 mm, 15 flaws of L = 40 mm at 45° in an echelon
    /// array of 3 columns (transverse spacing C = 45 mm) × 5 rows (longitudinal spacing
    /// S = 40 mm), centred (PHYSICS.md C6: our reading of the figure).
    /// Platens close at 0.04 H/s (≈ 60 transits to its peak near 0.03 % strain).
    pub fn flaw_array(dx: f64) -> Self {
        let mut s = Self::base("flaw_array", 0.15, 0.3, dx);
        s.platen_speed = 0.04 * s.height;
        let (c, sp) = (0.045, 0.04);
        for row in 0..5 {
            for col in 0..3 {
                let centre = Vector::new(
                    0.075 + (col as f64 - 1.0) * c,
                    0.15 + (row as f64 - 2.0) * sp,
                );
                s.fissures
                    .push(Fissure::centred(centre, 0.04, 45f64.to_radians()).expect("valid"));
            }
        }
        s
    }

    /// The same test under a confining pressure σ3 \[Pa\] on the two sides (a biaxial,
    /// plane-strain "triaxial" test; issue 17). Mohr–Coulomb's peak is then
    /// `σ1 = UCS + σ3 tan²(45° + φ/2)` ([`MohrCoulomb::confined_strength`]).
    pub fn confined(mut self, sigma3: f64) -> Self {
        self.confining_pressure = sigma3;
        self
    }

    /// One P-wave transit time H/c_P \[s\].
    pub fn transit_time(&self) -> f64 {
        self.height / self.rock.p_wave_speed()
    }

    /// PDSM as this test seeds its fissures: deleting the particles within
    /// r_d = `pdsm_radius_over_h` · h of each.
    pub fn pdsm(&self) -> Pdsm {
        Pdsm::new(self.pdsm_radius_over_h * H_OVER_DX * self.dx)
    }

    /// The crack analytics' settings for this test's flaws: a flaw tip's zone reaching h past
    /// the surface of the slot PDSM leaves ([`CrackOptions::for_pdsm`]; the default options at
    /// the paper's r_d = h).
    pub fn crack_options(&self) -> CrackOptions {
        CrackOptions::for_pdsm(&self.pdsm(), H_OVER_DX * self.dx)
    }

    /// The particles, after PDSM ([`Self::pdsm`]), in Morton order
    /// ([`Specimen::sort_spatially`]).
    pub fn specimen(&self) -> Result<(Specimen, PdsmReport)> {
        let mut s =
            Specimen::rectangle(Vector::ZERO, Vector::new(self.width, self.height), self.dx)?;
        let report = if self.fissures.is_empty() {
            PdsmReport::default()
        } else {
            s.seed_fissures(&self.fissures, &self.pdsm())?
        };
        s.sort_spatially();
        Ok((s, report))
    }

    /// Build the simulation with the default coupling ([`DefaultCoupling`]).
    pub fn build(&self) -> Result<(RockSim, PdsmReport)> {
        self.build_with_coupling(DefaultCoupling::default())
    }

    /// Build the simulation with another fracture coupling.
    pub fn build_with_coupling<C: Coupling>(
        &self,
        coupling: C,
    ) -> Result<(RockSim<C>, PdsmReport)> {
        let (specimen, report) = self.specimen()?;
        Ok((self.build_from(specimen, coupling)?, report))
    }

    /// Build the simulation of this test around a specimen you prepared yourself (for example
    /// [`Compression::specimen`] reordered, or with extra fissures), with `coupling`.
    pub fn build_from<C: Coupling>(&self, specimen: Specimen, coupling: C) -> Result<RockSim<C>> {
        let s3 = crate::error::non_negative("confining_pressure", self.confining_pressure)?;
        let (specimen, confinement) = if s3 > 0.0 {
            let field = crate::in_situ::InSitu::uniform(-s3, -s3, 0.0)?;
            let faces = [
                crate::confinement::Face::Left,
                crate::confinement::Face::Right,
            ];
            (
                specimen.with_in_situ(&field, self.rock.poisson_ratio()),
                Some(crate::confinement::Confinement::new(s3, &faces)?),
            )
        } else {
            (specimen, None)
        };
        platen_sim(
            specimen,
            confinement,
            self.rock,
            (self.strength, self.crack_band),
            coupling,
            (self.platen_speed, 5.0 * self.transit_time()),
            self.viscosity,
        )
    }

    /// Run the compression test: sample (strain, stress) from the platens
    /// ([`Curve::AxialStress`]), stop by `opts`. Works for any simulation whose first two walls
    /// are this specimen's bottom and top platens (e.g. one built with a user's own failure
    /// criterion, `examples/custom_failure.rs`).
    pub fn run(
        &self,
        sim: &mut dyn SimulationView,
        opts: &LoadingOptions,
        observe: &mut dyn FnMut(&Sample),
    ) -> Result<Record> {
        let size = Vector::new(self.width, self.height);
        crate::loading::run_curve(sim, opts, (Curve::AxialStress, size, 0.0), observe)
    }
}
