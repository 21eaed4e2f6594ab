//! A failure criterion written outside the crate — Hoek–Brown for intact rock — plugged into the
//! single-flaw specimen (walk-through in docs/custom-criteria.md).
//!
//! Hoek–Brown (Hoek & Brown 1980; Hoek, Carranza-Torres & Corkum 2002), compression-positive
//! principal stresses s1 ≥ s3:
//!
//! ```text
//! failure in shear when  s1 ≥ s3 + σ_ci (m s3/σ_ci + s)^a,
//! failure in tension when  −s3 ≥ σ_t = s σ_ci / m   (the Hoek–Brown tensile strength)
//! ```
//!
//! With intact rock (s = 1, a = 0.5), σ_ci = 25.5 MPa and m = 12.75, the uniaxial compressive
//! strength equals the paper's Mohr–Coulomb value and the tensile strength is 2 MPa, so the two
//! criteria differ only in the curvature of the envelope.
//!
//! Default Δx = 1.25 mm (3 200 particles, about a minute); `--dx 0.625e-3` for the paper's
//! resolution. Writes the same report as `single_flaw` into `out/custom_failure`.
//!
//! Run: `cargo run --release --example custom_failure`
use clap::Parser;
use iksph::coupling::StressDegradation;
use iksph::cracks::{FailureMap, analyse};
use iksph::effects::{ArtificialViscosity, CrackContact};
use iksph::failure::{FailureCriterion, FailureInput, FailureMode};
use iksph::loading::{Curve, LoadingOptions};
use iksph::paper::{Compression, H_OVER_DX};
use iksph::report::Report;
use iksph::{Error, Material, Simulation};
use std::path::PathBuf;

/// The single-flaw specimen with a Hoek–Brown criterion.
#[derive(Parser)]
struct Flags {
    /// Particle spacing Δx [m].
    #[arg(long, default_value_t = 1.25e-3)]
    dx: f64,
    /// Platen closing speed [m/s] (default: the specimen's).
    #[arg(long)]
    rate: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/custom_failure")]
    out: PathBuf,
}

/// Hoek–Brown criterion for intact rock with a tension cut-off at its own tensile strength.
#[derive(Copy, Clone, Debug)]
struct HoekBrown {
    /// Uniaxial compressive strength of the intact rock σ_ci [Pa].
    sigma_ci: f64,
    /// Material constant m (m_i for intact rock).
    m: f64,
    /// Rock-mass constant s (1 for intact rock).
    s: f64,
    /// Exponent a (0.5 for intact rock).
    a: f64,
}

impl HoekBrown {
    fn new(sigma_ci: f64, m: f64) -> Result<Self, Error> {
        for (name, v) in [("sigma_ci", sigma_ci), ("hoek_brown_m", m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(Self {
            sigma_ci,
            m,
            s: 1.0,
            a: 0.5,
        })
    }
    fn tensile_strength(&self) -> f64 {
        self.s * self.sigma_ci / self.m
    }
}

impl FailureCriterion for HoekBrown {
    type History = ();
    fn check(&self, input: &FailureInput, _: &mut ()) -> FailureMode {
        // Tension-positive principal stresses → compression-positive s1 ≥ s3.
        let (s1, s3) = (-input.principal.minor, -input.principal.major);
        if -s3 >= self.tensile_strength() {
            return FailureMode::Tensile;
        }
        let inner = (self.m * s3 / self.sigma_ci + self.s).max(0.0);
        if s1 >= s3 + self.sigma_ci * inner.powf(self.a) {
            FailureMode::Shear
        } else {
            FailureMode::Intact
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let flags = Flags::parse();
    let hb = HoekBrown::new(25.5e6, 12.75)?;
    // The single-flaw geometry and loading from the library; our own material.
    let test = Compression::single_flaw(flags.dx);
    let (specimen, pdsm) = test.specimen()?;
    let [bottom, top] = iksph::loading::compression_platens(
        &specimen,
        flags.rate.unwrap_or(test.platen_speed),
        5.0 * test.transit_time(),
    )?;
    let mut sim = Simulation::builder(specimen)
        .material(Material::elastic(test.rock).with_failure(hb))
        .coupling(StressDegradation)
        .smoothing_ratio(H_OVER_DX)
        .wall(bottom)
        .wall(top)
        .effects((ArtificialViscosity::new(0.3, 0.3)?, CrackContact::default()))
        .build()?;
    println!(
        "single flaw with Hoek–Brown (σ_ci 25.5 MPa, m 12.75, σ_t {:.2} MPa): {} particles",
        hb.tensile_strength() / 1e6,
        sim.len()
    );
    let opts = LoadingOptions {
        max_strain: 2e-3,
        ..LoadingOptions::default()
    };
    let rec = test.run(&mut sim, &opts, &mut |_| {})?;
    let peak = rec.peak_sample();
    println!(
        "peak {:.2} MPa at strain {:.3e}; {} tensile, {} shear failures at the peak",
        peak.stress / 1e6,
        peak.strain,
        peak.tensile,
        peak.shear
    );
    let mut extra = iksph::report::Extra::new();
    extra.insert(
        "criterion".into(),
        "Hoek-Brown sigma_ci 25.5 MPa, m 12.75, s 1, a 0.5".into(),
    );
    extra.insert("removed_by_pdsm".into(), pdsm.marked.into());
    // The crack analytics work on any simulation, whatever its criterion.
    let map = FailureMap::of(&sim).ok_or("the Hoek–Brown run holds failure state")?;
    let cracks = analyse(&map, &test.fissures, &rec, &test.crack_options(), true);
    for tip in &cracks.tips {
        println!(
            "tip {}.{}: initiation at {:.2} MPa ({:.2} of the peak), initial angle {:.0}° from the flaw, far direction {:.0}° from the load axis",
            tip.fissure,
            tip.end,
            tip.initiation_load.unwrap_or(f64::NAN) / 1e6,
            tip.initiation_ratio.unwrap_or(f64::NAN),
            tip.initiation_angle_deg.unwrap_or(f64::NAN),
            tip.far_direction_deg.unwrap_or(f64::NAN)
        );
    }
    let report = Report {
        title: "single flaw, Hoek-Brown",
        record: &rec,
        dx: flags.dx,
        labels: Curve::AxialStress.labels(),
        cracks: Some(&cracks),
        map: Some(map),
    };
    let files = iksph::report::write_report(&flags.out, &report, extra)?;
    println!("wrote {} files into {}", files.len(), flags.out.display());
    Ok(())
}
