//! The crack band's energy check (issue 16): a notched bar pulled apart until it has separated,
//! and the energy the band dissipated per unit ligament against G_f.

use crate::cracks::{CrackOptions, FailureMap, StageEnergy, analyse};
use crate::damage::CrackBand;
use crate::effects::{ArtificialViscosity, PrescribedVelocity};
use crate::error::Result;
use crate::fissure::{Fissure, Pdsm, PdsmAction};
use crate::loading::{Record, Sample, snapshot};
use crate::material::Material;
use crate::math::Vector;
use crate::simulation::{Simulation, SimulationView};
use crate::specimen::Specimen;
use serde::Serialize;
use std::time::Instant;

/// A 40 × 10 mm bar of the paper's rock (σ_t 2 MPa, Mohr–Coulomb) with a 2 mm edge notch (a
/// zero-thickness cut) at mid-length, its 4 mm end grips pulled apart at 2 × 0.05 m/s until the
/// opening is 40 µm (α = β = 0.3 viscosity). With a crack band of G_f the separated bar should
/// have dissipated G_f per unit ligament (8 mm), whatever Δx.
///
/// ```no_run
/// use iksph::accuracy::NotchedBar;
/// use iksph::damage::CrackBand;
/// let band = CrackBand::new(5.0, 17e9, 2.0).unwrap();
/// let o = NotchedBar { dx: 1e-3, band: Some(band), shielding: false, nonlocal: false }
///     .run()
///     .unwrap();
/// println!("{:.2} J/m² per unit ligament", o.energy_per_ligament);
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct NotchedBar {
    /// Particle spacing \[m\].
    pub dx: f64,
    /// The crack band (`None`: instantaneous failure).
    pub band: Option<CrackBand>,
    /// Three-point crack shielding (`Builder::crack_shielding`).
    pub shielding: bool,
    /// The nonlocal failure check (`Builder::nonlocal_failure`).
    pub nonlocal: bool,
}

/// What the pulled bar did.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct BarOutcome {
    /// Energy the band dissipated per unit ligament \[J/m²\].
    pub energy_per_ligament: f64,
    /// The crack analytics' energy of the cracks per unit crack length \[J/m²\]
    /// ([`StageEnergy::per_crack_length`]): the same against the crack as measured, not the
    /// nominal ligament; `None` without a band or a crack.
    pub energy_per_crack_length: Option<f64>,
    /// The crack length the analytics measure \[m\] (the ligament is 8 mm).
    pub crack_length: f64,
    /// The share of the dissipated energy in no crack's fringe (0 without a band).
    pub diffuse_share: f64,
    /// Mean σ_xx across the ligament (within 2 Δx of it) at the end \[Pa\].
    pub sigma_mid: f64,
    /// Failed particles at the end.
    pub failed: usize,
    /// Particles still softening (0 < D < 1) at the end.
    pub softening: usize,
    /// State digest at the end.
    pub digest: u64,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// The end grips of a bar of length `length` \[m\] along x from x = 0: the particles within
/// [`GRIP`] of either end move apart at `speed` \[m/s\] each (−speed at x = 0, +speed at the
/// other end); the rest is free. The notched bar's loading, shared by the tests that pull bars.
pub fn grips(
    length: f64,
    speed: f64,
) -> PrescribedVelocity<impl Fn(f64, Vector) -> Option<Vector> + Send + Sync + Copy> {
    PrescribedVelocity::new(move |_t, x: Vector| {
        if x.x < GRIP {
            Some(Vector::new(-speed, 0.0))
        } else if x.x > length - GRIP {
            Some(Vector::new(speed, 0.0))
        } else {
            None
        }
    })
}

/// Length of each end grip of [`grips`] \[m\].
pub const GRIP: f64 = 0.004;

impl NotchedBar {
    /// Bar length \[m\].
    pub const LENGTH: f64 = 0.04;
    /// Bar height \[m\].
    pub const HEIGHT: f64 = 0.01;
    /// Notch depth \[m\].
    pub const NOTCH: f64 = 0.002;

    /// Pull the bar apart (on the calling thread pool).
    pub fn run(&self) -> Result<BarOutcome> {
        let clock = Instant::now();
        let (l, w, dx) = (Self::LENGTH, Self::HEIGHT, self.dx);
        let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(l, w), dx)?;
        let notch = Fissure::new(
            Vector::new(0.5 * l, -0.001),
            Vector::new(0.5 * l, Self::NOTCH),
        )?;
        s.seed_fissures(&[notch], &Pdsm::new(dx).with_action(PdsmAction::Cut))?;
        let v = 0.05;
        let pull = grips(l, v);
        let b = Simulation::builder(s)
            .material(
                Material::elastic(crate::paper::paper_rock())
                    .with_failure(crate::paper::paper_strength()),
            )
            .crack_shielding(self.shielding)
            .nonlocal_failure(self.nonlocal)
            .effects((pull, ArtificialViscosity::new(0.3, 0.3)?));
        let b = match self.band {
            Some(band) => b.crack_band(band),
            None => b,
        };
        let mut sim = b.build()?;
        sim.run_until(20e-6 / v)?;
        let n = sim.len();
        let mid: Vec<usize> = (0..n)
            .filter(|&i| (sim.initial_positions()[i].x - 0.5 * l).abs() < 2.0 * dx)
            .collect();
        let sigma_mid = mid.iter().map(|&i| sim.stress(i).xx).sum::<f64>() / mid.len() as f64;
        let energy = crack_energy(&sim, notch);
        let failed = sim
            .failure_modes()
            .map_or(0, |m| m.iter().filter(|m| m.is_failed()).count());
        Ok(BarOutcome {
            energy_per_ligament: sim.fracture_dissipation() / (w - Self::NOTCH),
            energy_per_crack_length: energy.and_then(|e| e.per_crack_length()),
            crack_length: energy.map_or(0.0, |e| e.crack_length_m),
            diffuse_share: energy
                .filter(|e| e.total_j_per_m > 0.0)
                .map_or(0.0, |e| e.diffuse_j_per_m / e.total_j_per_m),
            sigma_mid,
            failed,
            softening: sim
                .damage()
                .map_or(0, |d| d.iter().filter(|&&d| d > 0.0 && d < 1.0).count()),
            digest: sim.state_digest(),
            particles: n,
            steps: sim.steps(),
            seconds: clock.elapsed().as_secs_f64(),
        })
    }
}

/// The crack analytics' split of the dissipated energy of `sim` now (one end-of-run stage);
/// `None` without a crack band.
fn crack_energy(sim: &dyn SimulationView, notch: Fissure) -> Option<StageEnergy> {
    let map = FailureMap::of(sim)?;
    let sample = Sample {
        step: sim.steps(),
        time: sim.time(),
        fracture_energy: sim.fracture_dissipation(),
        ..Sample::default()
    };
    let record = Record {
        samples: vec![sample],
        snapshots: vec![snapshot(sim, "end", sample)],
        particles: sim.len(),
        ..Record::default()
    };
    analyse(&map, &[notch], &record, &CrackOptions::default(), false).stages[0].energy
}
