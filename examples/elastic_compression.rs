//! Elastic plane-strain compression between frictionless platens (PHYSICS.md C2).
//!
//! A 25 × 50 mm block of the paper's rock (ρ 2600 kg/m³, E 17 GPa, ν 0.14) is squeezed between two
//! rigid, frictionless mirror-wall platens to 0.05 % axial strain. Prints the measured
//! stress–strain slope against the plane-strain modulus E/(1−ν²) = 17.34 GPa and the lateral to
//! axial strain ratio against −ν/(1−ν) = −0.163, and writes the curve as CSV.
//!
//! Run: `cargo run --release --example elastic_compression -- [--dx 0.5e-3] [--out DIR]`
use iksph::prelude::*;
use iksph::scenarios::{axial_stress_strain, compression_platens};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| args.iter().position(|a| a == name).map(|k| args[k + 1].clone());
    let dx: f64 = arg("--dx").map(|s| s.parse()).transpose()?.unwrap_or(0.5e-3);
    let out = std::path::PathBuf::from(arg("--out").unwrap_or_else(|| "out/elastic_compression".into()));
    std::fs::create_dir_all(&out)?;

    let rock = Elastic::new(2600.0, 17e9, 0.14)?;
    let (w, h) = (0.025, 0.05);
    let specimen = Specimen::rectangle(Vector::ZERO, Vector::new(w, h), dx)?;
    let transit = h / rock.p_wave_speed();
    let target = 5e-4;
    let t_load = 200.0 * transit;
    let speed = target * h / t_load;
    let [bottom, top] = compression_platens(&specimen, speed, 20.0 * transit)?;
    let mut sim = Simulation::builder(specimen)
        .material(Material::elastic(rock))
        .wall(bottom)
        .wall(top)
        .effects((ArtificialViscosity::new(0.2, 0.0)?,))
        .gradient_correction(std::env::var("CORR").is_ok())
        .build()?;
    println!("{} particles, h = {:.3e} m, platen speed {:.3e} m/s", sim.len(), sim.smoothing_length(), speed);
    let mut csv = std::fs::File::create(out.join("stress_strain.csv"))?;
    writeln!(csv, "time_s,axial_strain,axial_stress_pa,lateral_strain")?;
    let width_of = |x: &[Vector]| {
        let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
        hi - lo
    };
    let w0 = width_of(sim.positions());
    let mut samples = Vec::new();
    while sim.time() < t_load + 20.0 * transit {
        sim.run_steps(20)?;
        let (stress, strain) = axial_stress_strain(sim.walls(), w, h);
        let lateral = (width_of(sim.positions()) - w0) / w0;
        writeln!(csv, "{:.6e},{:.6e},{:.6e},{:.6e}", sim.time(), strain, stress, lateral)?;
        samples.push((strain, stress, lateral));
    }
    // Least-squares slope between 10 % and 90 % of the final strain.
    let emax = samples.last().map(|s| s.0).unwrap_or(0.0);
    let fit: Vec<_> = samples.iter().filter(|s| s.0 > 0.1 * emax && s.0 < 0.9 * emax).collect();
    let slope = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        let n = fit.len() as f64;
        let (sx, sy) = fit.iter().fold((0.0, 0.0), |(a, b), s| (a + s.0, b + f(s)));
        let (mx, my) = (sx / n, sy / n);
        let (num, den) = fit.iter().fold((0.0, 0.0), |(a, b), s| (a + (s.0 - mx) * (f(s) - my), b + (s.0 - mx).powi(2)));
        num / den
    };
    let modulus = slope(&|s| s.1);
    let ratio = -slope(&|s| s.2);
    let e_ref = rock.plane_strain_modulus();
    let r_ref = -rock.poisson_ratio() / (1.0 - rock.poisson_ratio());
    println!("measured modulus  {:.3} GPa   reference E/(1-nu^2) = {:.3} GPa   error {:+.2} %", modulus / 1e9, e_ref / 1e9, 100.0 * (modulus / e_ref - 1.0));
    println!("lateral/axial     {:.4}       reference -nu/(1-nu) = {:.4}       error {:+.2} %", ratio, r_ref, 100.0 * (ratio / r_ref - 1.0));
    println!("wrote {}", out.join("stress_strain.csv").display());
    Ok(())
}
