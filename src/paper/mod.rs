//! The paper's specimens (IKSPH 2021, Sec. 5) and the strength references, as public builders
//! shared by the examples, the scenes and the tests: one file each.
//!
//! | specimen | type | paper |
//! |---|---|---|
//! | intact 50 × 100 mm (UCS reference), specimens (1)–(3) | [`Compression`] | Fig. 4–9 |
//! | Brazilian disc | [`Brazilian`] | (validation, PHYSICS.md C5) |
//! | jointed slope under gravity overloading | [`Slope`] | Sec. 5.4, Fig. 10–11 |
//!
//! Paper material unless stated: ρ 2600 kg/m³, E 17 GPa, ν 0.14, Mohr–Coulomb c 5.95 MPa, φ 40°,
//! σ_t 2 MPa (slope: c 6 MPa, σ_t 0.3 MPa). All specimens use the cubic spline with h = 1.2 Δx,
//! the Mie–Grüneisen EOS with C0 = √(K/ρ0), Mohr–Coulomb with tension cut-off, the
//! Benz–Asphaug stress degradation of failed particles (the default coupling,
//! [`StressDegradation`](crate::coupling::StressDegradation): a failed particle keeps its
//! compressive pressure, carries no tension or shear), a light artificial viscosity, and the
//! compression-only [`CrackContact`]. Every builder also takes another coupling
//! (`build_with_coupling`), e.g. the pair mask ξ_iξ_j or the paper's literal row mask ξ_i.
//!
//! **Why stress degradation by default.** With the pair mask every failed particle becomes a void
//! that carries no compression; under uniaxial compression each void puts tension of the order of
//! the applied stress above and below it (Kirsch), so failure cascades: measured on the single-flaw
//! specimen at Δx = 1.25 mm, α = β = 0.3, the whole specimen failed in tension at 2.9 MPa (peak
//! 7 MPa only as a dynamic spike); with α = β = 1 the peak was 3.6 MPa with a broad damage zone.
//! With stress degradation the same specimen grows two clean tensile wing cracks from the tips that
//! turn parallel to the load and keeps carrying load (8.6 MPa at 0.065 % strain and rising). The
//! intact UCS (24.3 vs 26.4 MPa at Δx = 2.5 mm) and the Brazilian peak agree within a few per cent
//! for both couplings (docs/specimens.md).
//!
//! **Loading rate.** The paper loads at 5 mm/s with dt = 1e-8 s (2.9 × 10⁶ steps to peak). The
//! defaults here use a CFL-limited step (Courant 0.3, ≈ 9× the paper's dt) and a platen closing
//! speed per specimen chosen so that its peak is reached after ≈ 40–50 P-wave transit times:
//! 0.75 H/s for the intact specimen (peak strain 1.47e-3), 0.25 H/s for specimen (1), 0.15 H/s
//! and 0.04 H/s for specimens (2) and (3), whose peaks come at ≈ 0.03 % strain. The run
//! reports E_kin/E_strain to show how quasi-static it stayed (PHYSICS.md F: ≳ 50 transits is
//! usually fine).

use crate::coupling::DefaultCoupling;
use crate::damage::CrackBand;
use crate::effects::{ArtificialViscosity, CrackContact};
use crate::eos::MieGruneisen;
use crate::error::Result;
use crate::failure::MohrCoulomb;
use crate::kernel::CubicSpline;
use crate::material::{Elastic, Material};
use crate::neighbour::CellList;
use crate::simulation::Simulation;
use crate::specimen::Specimen;

mod brazilian;
mod compression;
mod slope;

pub use brazilian::Brazilian;
pub use compression::Compression;
pub use slope::{SLOPE_ZONE_M, Slope, SlopeObservations, SlopeSim, WeakSeam};

/// The paper's rock: ρ 2600 kg/m³, E 17 GPa, ν 0.14.
pub fn paper_rock() -> Elastic {
    Elastic::new(2600.0, 17e9, 0.14).expect("valid constants")
}

/// The paper's strength for specimens 1–3: c 5.95 MPa, φ 40°, σ_t 2 MPa (UCS 25.52 MPa).
pub fn paper_strength() -> MohrCoulomb {
    MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).expect("valid strength")
}

/// The paper's slope strength: c 6 MPa, φ 40°, σ_t 0.3 MPa.
pub fn slope_strength() -> MohrCoulomb {
    MohrCoulomb::new(6e6, 40f64.to_radians(), 0.3e6).expect("valid strength")
}

/// The specimens' crack band (issue 16, [`crate::damage`]): G_f = 5 J/m², E of the paper's rock,
/// h_b = 2 Δx. The paper gives no fracture energy; 5 J/m² is what the paper's σ_t = 2 MPa implies
/// through Zhang's (2002) rock correlation σ_t ≈ 6.88 K_Ic (K_Ic ≈ 0.29 MPa√m) and Irwin's
/// G = K_Ic² (1 − ν²)/E = 4.9 J/m² (plane strain). Why the specimens use it: docs/fracture.md.
pub fn paper_crack_band() -> CrackBand {
    CrackBand::new(
        5.0,
        paper_rock().youngs_modulus(),
        CrackBand::DEFAULT_BAND_WIDTH_OVER_DX,
    )
    .expect("valid crack band")
}

/// Effects every specimen runs with.
pub type SpecimenEffects = (ArtificialViscosity, CrackContact);

/// The simulation type of the specimens (the coupling can be swapped, e.g. for
/// [`RowMask`](crate::coupling::RowMask)).
pub type RockSim<C = DefaultCoupling, X = SpecimenEffects> =
    Simulation<CubicSpline, MieGruneisen, MohrCoulomb, CellList, C, X>;

/// h/Δx of every specimen.
pub const H_OVER_DX: f64 = 1.2;

/// A specimen between two frictionless rigid platens (its bottom and top faces), closing at
/// `speed` \[m/s\] after a ramp of `ramp` \[s\], with the specimens' numerics: cubic spline,
/// h = 1.2 Δx, Mie–Grüneisen, `strength` and the crack band (if any), the coupling, viscosity
/// (α, β) and crack contact.
fn platen_sim<C: crate::coupling::Coupling>(
    specimen: Specimen,
    confinement: Option<crate::confinement::Confinement>,
    rock: Elastic,
    (strength, crack_band): (MohrCoulomb, Option<CrackBand>),
    coupling: C,
    (speed, ramp): (f64, f64),
    viscosity: (f64, f64),
) -> Result<RockSim<C>> {
    let [bottom, top] = crate::loading::compression_platens(&specimen, speed, ramp)?;
    let mut b = Simulation::builder(specimen)
        .material(Material::elastic(rock).with_failure(strength))
        .coupling(coupling)
        .smoothing_ratio(H_OVER_DX)
        .wall(bottom)
        .wall(top)
        .effects((
            ArtificialViscosity::new(viscosity.0, viscosity.1)?,
            CrackContact::default(),
        ));
    if let Some(band) = crack_band {
        b = b.crack_band(band);
    }
    if let Some(c) = confinement {
        b = b.confinement(c);
    }
    b.build()
}
