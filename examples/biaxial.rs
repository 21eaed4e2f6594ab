//! The strength envelope (issue 17): the intact 50 × 100 mm specimen in biaxial (plane-strain
//! "triaxial") tests at σ3 = 0, 2, 5 and 10 MPa against Mohr–Coulomb's line
//! `σ1 = UCS + σ3 tan²(45° + φ/2)` (UCS 25.52 MPa, φ = 40°: slope 4.60).
//!
//! Each test is the scene `iksph new biaxial` at its pressure (`Scene::biaxial(dx, σ3)`): the specimen starts in
//! the isotropic in-plane stress −σ3 (`[in_situ]`), the sides carry the confining pressure σ3
//! (`[confinement]`, a follower load on the outer particles), and the frictionless platens
//! close at 0.75 H/s; σ3 = 0 is the intact UCS test. Default Δx = 1.25 mm (the four runs take
//! ≈ 2 min on 2 cores; `--dx 0.625e-3` ≈ 8× longer).
//!
//! Writes `out/biaxial/s3_<σ3>MPa/` (every file of a scene run), `out/biaxial/envelope.csv` and
//! `out/biaxial/envelope.png` (the peaks against the Mohr–Coulomb line), and prints a table
//! ending with the line `largest envelope error: <pct>`.
//!
//! Flags: `--dx <m>`, `--pressures 0,2,5,10` (σ3 in MPa), `--out <dir>`, `--quiet`.
//!
//! Run: `cargo run --release --example biaxial`

use clap::Parser;
use iksph::paper::Compression;
use iksph::report::{Axis, Series, plot};
use iksph::scene::{RunOptions, Scene};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Command-line flags.
#[derive(Parser, Debug)]
struct Flags {
    /// Particle spacing Δx [m].
    #[arg(long, default_value_t = 1.25e-3)]
    dx: f64,
    /// Confining pressures σ3 [MPa], comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 2.0, 5.0, 10.0])]
    pressures: Vec<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/biaxial")]
    out: PathBuf,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

fn main() {
    let flags = Flags::parse();
    let mut rows = Vec::new();
    let mut csv = String::from(
        "sigma3_mpa,peak_sigma1_mpa,mohr_coulomb_mpa,error_pct,peak_strain_pct,tensile_end,shear_end,steps,wall_s\n",
    );
    for &s3_mpa in &flags.pressures {
        let s3 = s3_mpa * 1e6;
        let sc = Scene::biaxial(flags.dx, s3);
        let mc = Compression::biaxial(flags.dx, s3)
            .strength
            .confined_strength(s3);
        let text = sc.to_toml();
        let dir = flags.out.join(format!("s3_{s3_mpa}MPa"));
        if !flags.quiet {
            println!("σ3 = {s3_mpa} MPa: running into {}", dir.display());
        }
        let outcome = iksph::scene::run(&sc, &text, "biaxial", &RunOptions::new(&dir), &mut |_| {})
            .unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(1)
            });
        let rec = &outcome.record;
        let peak = rec.peak_sample();
        let end = rec.samples.last().copied().unwrap_or_default();
        let err = (peak.stress / mc - 1.0) * 100.0;
        writeln!(
            csv,
            "{s3_mpa},{:.4},{:.4},{err:.3},{:.4},{},{},{},{:.1}",
            peak.stress / 1e6,
            mc / 1e6,
            peak.strain * 100.0,
            end.tensile,
            end.shear,
            rec.steps,
            rec.wall_seconds
        )
        .expect("writing to a String");
        rows.push((
            s3_mpa,
            peak.stress / 1e6,
            mc / 1e6,
            err,
            peak.strain,
            end,
            rec.steps,
            rec.wall_seconds,
        ));
    }
    std::fs::create_dir_all(&flags.out).expect("output folder");
    std::fs::write(flags.out.join("envelope.csv"), &csv).expect("envelope.csv");
    let mc = Compression::biaxial(flags.dx, 0.0).strength;
    let top = flags.pressures.iter().copied().fold(0.0, f64::max);
    let line = Series {
        label: format!(
            "Mohr-Coulomb: UCS {:.2} MPa + {:.2} s3",
            mc.uniaxial_compressive_strength() / 1e6,
            mc.confined_strength(1.0) - mc.uniaxial_compressive_strength()
        ),
        points: (0..=20)
            .map(|k| {
                let s3 = top * k as f64 / 20.0;
                (s3, mc.confined_strength(s3 * 1e6) / 1e6)
            })
            .collect(),
        colour: [200, 40, 40],
        markers: false,
    };
    let measured = Series {
        label: format!("IKSPH peaks, dx {} mm", flags.dx * 1e3),
        points: rows.iter().map(|r| (r.0, r.1)).collect(),
        colour: [20, 60, 200],
        markers: true,
    };
    plot(
        &[line, measured],
        "Biaxial strength envelope, intact 50 x 100 mm",
        "confining pressure s3 [MPa]",
        "peak s1 [MPa]",
        (Axis::Linear, Axis::Linear),
        (800, 560),
    )
    .save(&flags.out.join("envelope.png"))
    .expect("envelope.png");
    println!(
        "| σ3 [MPa] | peak σ1 [MPa] | Mohr–Coulomb [MPa] | error | peak strain | failed at the end (t / s) | steps | wall |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {:.2} | {:.2} | {:+.2} % | {:.4} % | {} / {} | {} | {:.0} s |",
            r.0,
            r.1,
            r.2,
            r.3,
            r.4 * 100.0,
            r.5.tensile,
            r.5.shear,
            r.6,
            r.7
        );
    }
    let worst = rows
        .iter()
        .map(|r| r.3)
        .fold(0.0f64, |a, e| if e.abs() > a.abs() { e } else { a });
    println!(
        "wrote {} and {}",
        flags.out.join("envelope.csv").display(),
        flags.out.join("envelope.png").display()
    );
    println!("largest envelope error: {worst:+.2}");
}
