//! Issue 15, target 3: where a specimen whose faces are not lattice rows first fails — at the
//! platen contacts (a wall artefact) or at its flaw.

use super::Knobs;
use crate::coupling::StressDegradation;
use crate::effects::{ArtificialViscosity, CrackContact};
use crate::error::Result;
use crate::fissure::Pdsm;
use crate::kernel::Kernel;
use crate::loading::{axial_stress_strain, platens_between};
use crate::material::Material;
use crate::math::Vector;
use crate::paper::Compression;
use crate::simulation::Simulation;
use crate::specimen::Specimen;
use serde::Serialize;

/// The axial stress \[Pa\] at which a particle first starts to soften or fails (PDSM's seeded
/// particles excluded), and that particle's initial position \[m\].
pub type Onset = (f64, Vector);

/// First failures of [`first_failures`].
#[derive(Copy, Clone, Debug, Serialize)]
pub struct FirstFailures {
    /// The first anywhere.
    pub first: Option<Onset>,
    /// The first within 3Δx of a platen (its initial y).
    pub contact: Option<Onset>,
    /// The first farther from the platens.
    pub inner: Option<Onset>,
    /// Largest axial stress of the run \[Pa\].
    pub peak: f64,
}

/// Specimen (1) of the paper (50 × 100 mm, one flaw; [`Compression::single_flaw`] at `k.dx`) on
/// a square lattice rotated by `angle_deg` about the centre ([`super::rotated_lattice`]; 0: the
/// aligned fill), each particle's area its Voronoi cell in the box, PDSM as the specimen's,
/// between platens of `k.wall_model` on the box's faces y = 0 and y = H. Loaded until a
/// failure has been seen both at a contact and inside, or the strain reaches 1.2·10⁻³, or,
/// after a failure, the stress falls below 60 % of its peak. `k.h_over_dx`, `k.correction` and
/// `k.corrected_momentum` and `k.hourglass` apply; the kernel is `k.kernel`.
pub fn first_failures(k: &Knobs, angle_deg: f64) -> Result<FirstFailures> {
    with_kernel!(k, first_failures_with(k, angle_deg))
}

fn first_failures_with<K: Kernel>(kernel: K, k: &Knobs, angle_deg: f64) -> Result<FirstFailures> {
    let c = Compression::single_flaw(k.dx);
    let (w, h, dx) = (c.width, c.height, k.dx);
    let mut s = if angle_deg == 0.0 {
        Specimen::rectangle(Vector::ZERO, Vector::new(w, h), dx)?
    } else {
        Specimen::from_positions(super::rotated_lattice(w, h, dx, angle_deg), dx)?
            .with_voronoi_areas(Vector::ZERO, Vector::new(w, h))?
    };
    s.seed_fissures(
        &c.fissures,
        &Pdsm::new(c.pdsm_radius_over_h * k.h_over_dx * dx),
    )?;
    s.sort_spatially();
    let [b, t] = platens_between(0.0, h, c.platen_speed, 5.0 * c.transit_time())?;
    let mut builder = Simulation::builder(s)
        .kernel(kernel)
        .material(Material::elastic(c.rock).with_failure(c.strength))
        .coupling(StressDegradation)
        .smoothing_ratio(k.h_over_dx)
        .gradient_correction(k.correction)
        .corrected_momentum(k.corrected_momentum)
        .hourglass_control(k.hourglass)
        .wall(b.with_model(k.wall_model))
        .wall(t.with_model(k.wall_model))
        .effects((
            ArtificialViscosity::new(c.viscosity.0, c.viscosity.1)?,
            CrackContact::default(),
        ));
    if let Some(band) = c.crack_band {
        builder = builder.crack_band(band);
    }
    let mut sim = builder.build()?;
    let x0 = sim.initial_positions().to_vec();
    let seeded: Vec<bool> = sim.failure_modes().map_or_else(
        || vec![false; x0.len()],
        |m| m.iter().map(|m| m.is_failed()).collect(),
    );
    let mut out = FirstFailures {
        first: None,
        contact: None,
        inner: None,
        peak: 0.0,
    };
    loop {
        sim.run_steps(20)?;
        let (stress, strain) = axial_stress_strain(sim.walls(), w, h);
        out.peak = out.peak.max(stress);
        let modes = sim.failure_modes().unwrap_or(&[]);
        let damage = sim.damage();
        for (i, p) in x0.iter().enumerate() {
            let failed = modes.get(i).is_some_and(|m| m.is_failed()) && !seeded[i];
            if !(failed || damage.is_some_and(|d| d[i] > 0.0)) {
                continue;
            }
            let at_contact = p.y < 3.0 * dx || p.y > h - 3.0 * dx;
            out.first.get_or_insert((stress, *p));
            if at_contact {
                out.contact.get_or_insert((stress, *p));
            } else {
                out.inner.get_or_insert((stress, *p));
            }
        }
        if (out.contact.is_some() && out.inner.is_some())
            || strain > 1.2e-3
            || (out.first.is_some() && stress < 0.6 * out.peak)
        {
            return Ok(out);
        }
    }
}
