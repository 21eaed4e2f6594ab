//! Flags and output shared by the specimen examples.
#![allow(dead_code)]

use iksph::mask::{KernelMask, PairMask, RowMask, StressDegradation};
use iksph::specimens::{Compression, CurveLabels, Record, RunOptions, Sample, write_report};
use std::path::PathBuf;

/// Command-line flags of a specimen example.
pub struct Flags {
    pub dx: f64,
    pub coupling: String,
    pub rate: Option<f64>,
    pub out: PathBuf,
    pub quiet: bool,
}

/// Parse `--dx <m>`, `--rate <m/s>`, `--out <dir>`, `--quiet`, with the example's default spacing.
pub fn flags(name: &str, default_dx: f64) -> Flags {
    let args: Vec<String> = std::env::args().collect();
    let get = |k: &str| {
        args.iter()
            .position(|a| a == k)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let num = |k: &str| {
        get(k).map(|v| {
            v.parse::<f64>().unwrap_or_else(|_| {
                eprintln!("error: {k} expects a number, got {v:?}");
                std::process::exit(2)
            })
        })
    };
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!(
            "usage: cargo run --release --example {name} -- [--dx <m>] [--rate <m/s>] [--coupling degrade|pair|row] [--out <dir>] [--quiet]"
        );
        std::process::exit(0);
    }
    Flags {
        dx: num("--dx").unwrap_or(default_dx),
        coupling: get("--coupling").unwrap_or_else(|| "degrade".into()),
        rate: num("--rate"),
        out: PathBuf::from(get("--out").unwrap_or_else(|| format!("out/{name}"))),
        quiet: args.iter().any(|a| a == "--quiet"),
    }
}

/// A progress printer: one line every `every` samples.
pub fn progress(
    quiet: bool,
    every: usize,
    x_name: &'static str,
    x_scale: f64,
    y_name: &'static str,
    y_scale: f64,
) -> impl FnMut(&Sample) {
    let mut k = 0usize;
    move |s: &Sample| {
        k += 1;
        if !quiet && k % every == 0 {
            println!(
                "t = {:.3e} s  {x_name} {:.4}  {y_name} {:.3}  failed: {} tensile, {} shear",
                s.time,
                s.strain * x_scale,
                s.stress * y_scale,
                s.tensile,
                s.shear
            );
        }
    }
}

/// Write the report and list what was written.
pub fn report(
    flags: &Flags,
    title: &str,
    rec: &Record,
    dx: f64,
    labels: CurveLabels<'_>,
    extra: serde_json::Map<String, serde_json::Value>,
) {
    match write_report(&flags.out, title, rec, dx, labels, extra) {
        Ok(paths) => {
            println!("wrote:");
            for p in paths {
                println!("  {}", p.display());
            }
        }
        Err(e) => {
            eprintln!(
                "error: cannot write the report into {}: {e}",
                flags.out.display()
            );
            std::process::exit(1);
        }
    }
}

/// A run that can be done with any fracture coupling.
pub trait WithCoupling {
    /// Run with `mask`.
    fn run<M: KernelMask>(self, mask: M) -> Result<(), iksph::Error>;
}

/// Run `job` with the coupling named by `--coupling` (degrade, pair or row); exit non-zero with a
/// message on a bad name or an error.
pub fn dispatch(coupling: &str, job: impl WithCoupling) {
    let result = match coupling {
        "degrade" => job.run(StressDegradation),
        "pair" => job.run(PairMask),
        "row" => job.run(RowMask),
        other => {
            eprintln!("error: --coupling must be degrade, pair or row, got {other:?}");
            std::process::exit(2)
        }
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

struct CompressionJob<'a> {
    flags: &'a Flags,
    title: &'a str,
    test: Compression,
}

impl WithCoupling for CompressionJob<'_> {
    fn run<M: KernelMask>(self, mask: M) -> Result<(), iksph::Error> {
        run_compression(self.flags, self.title, &self.test, mask)
    }
}

/// Run a compression specimen with the coupling named by `--coupling`, print a summary and write
/// the report.
pub fn compression(name: &str, title: &str, default_dx: f64, make: fn(f64) -> Compression) {
    let flags = flags(name, default_dx);
    let mut test = make(flags.dx);
    if let Some(r) = flags.rate {
        test.platen_speed = r;
    }
    let coupling = flags.coupling.clone();
    dispatch(
        &coupling,
        CompressionJob {
            flags: &flags,
            title,
            test,
        },
    );
}

fn run_compression<M: KernelMask>(
    flags: &Flags,
    title: &str,
    test: &Compression,
    mask: M,
) -> Result<(), iksph::Error> {
    let (mut sim, pdsm) = test.build_with_mask(mask)?;
    println!(
        "{title}: {} particles ({} removed by PDSM), dx {} m, platen closing speed {} m/s ({:.1} µs per P-wave transit), coupling {}",
        sim.len(),
        pdsm.marked,
        test.dx,
        test.platen_speed,
        test.transit_time() * 1e6,
        flags.coupling
    );
    let opts = RunOptions {
        max_strain: 2e-3,
        ..RunOptions::default()
    };
    let rec = test.run(
        &mut sim,
        &opts,
        progress(flags.quiet, 20, "strain %", 100.0, "stress MPa", 1e-6),
    )?;
    // The platens' reaction and the internal force imbalance at the end (row mask diagnostic).
    let imbalance =
        sim.net_internal_force().length() / sim.walls()[1].reaction().length().max(1e-300);
    let peak = rec.peak_sample();
    let last = rec.samples.last().copied().unwrap_or_default();
    println!(
        "peak {:.2} MPa at strain {:.3e}; at the end {} tensile, {} shear failures; max E_kin/E_strain to peak {:.1e}; {} steps in {:.0} s",
        peak.stress / 1e6,
        peak.strain,
        last.tensile,
        last.shear,
        rec.max_kinetic_ratio_to_peak(),
        rec.steps,
        rec.wall_seconds
    );
    let mut extra = serde_json::Map::new();
    extra.insert("removed_by_pdsm".into(), pdsm.marked.into());
    extra.insert("dx_m".into(), test.dx.into());
    extra.insert("platen_speed_m_per_s".into(), test.platen_speed.into());
    extra.insert("coupling".into(), flags.coupling.clone().into());
    extra.insert(
        "net_internal_force_over_platen_force_at_end".into(),
        imbalance.into(),
    );
    let labels = CurveLabels {
        x: "axial strain (%)",
        y: "axial stress (MPa)",
        x_scale: 100.0,
        y_scale: 1e-6,
    };
    report(flags, title, &rec, test.dx, labels, extra);
    Ok(())
}
