//! Tunnel breakout (issue 17): a circular tunnel (a = 1 m) in a brittle granite under an
//! anisotropic in-situ field (σ_3 = K0 σ_1, K0 = 0.5, σ_1 horizontal), excavated by relaxing
//! its support, at σ_max/σ_c = 0.6, 0.8 and 1.0 (σ_max = 3σ_1 − σ_3, σ_c = 200 MPa). The failed
//! notches' depth is compared with Martin, Kaiser & McCreath's (1999) empirical line
//! R_f/a = 0.49 + 1.25 σ_max/σ_c and with the elastic brittle-Hoek–Brown depth (m = 0,
//! s = 0.11). The set-up, the rock and the crack band are `iksph::tunnel::Breakout::granite`.
//!
//! Default a/Δx = 20 (the block 160 × 160 Δx, ≈ 24 k particles after the cut; the three runs
//! take a few minutes on 2 cores); `--radius-over-dx 10` is ≈ 8× faster.
//!
//! Writes `out/tunnel_breakout/ratio_<r>_{start,first_failure,end}.png` (particles coloured
//! by failure mode: grey intact, red tensile, blue shear) and `out/tunnel_breakout/summary.csv`,
//! and prints a table ending with the line `largest depth error: <pct>` (against Martin's
//! line, over the ratios run).
//!
//! Flags: `--radius-over-dx <n>`, `--ratios 0.6,0.8,1.0`, `--packing
//! square|hexagonal|jittered|relaxed` (with `--jitter-fraction <f>`, `--jitter-seed <n>`),
//! `--residual-friction <μ_r>`, `--out <dir>`.
//!
//! Run: `cargo run --release --example tunnel_breakout`

use clap::Parser;
use iksph::SimulationView;
use iksph::report::{Decorations, MapView, mode_colour, particle_map};
use iksph::scene::PackingKind;
use iksph::tunnel::{Breakout, Stage};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Command-line flags.
#[derive(Parser, Debug)]
struct Flags {
    /// Particles across the tunnel radius.
    #[arg(long, default_value_t = 20.0)]
    radius_over_dx: f64,
    /// σ_max/σ_c of each run, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.6, 0.8, 1.0])]
    ratios: Vec<f64>,
    /// `square` (default), `hexagonal`, `jittered` or `relaxed` (`[specimen] packing`).
    /// Neither hexagonal nor jittered holds the in-situ stress in this set-up
    /// (docs/rock-tests.md): the hexagonal packing's staggered side faces do not suit the
    /// mirror-wall rollers, and on the jittered packing plain SPH's divergence of the 64 MPa
    /// field breaks the rock before the excavation.
    #[arg(long, default_value = "square")]
    packing: PackingKind,
    /// Largest jitter offset over Δx, with `--packing jittered` or `relaxed`.
    #[arg(long, default_value_t = 0.2)]
    jitter_fraction: f64,
    /// Seed of the jitter, with `--packing jittered` or `relaxed`.
    #[arg(long, default_value_t = 1)]
    jitter_seed: u64,
    /// Coulomb friction μ_r of the failed rock (`tunnel::Breakout::friction`; default none).
    #[arg(long)]
    residual_friction: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/tunnel_breakout")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let flags = Flags::parse();
    std::fs::create_dir_all(&flags.out)?;
    let mut csv = String::from(
        "ratio,kinetic_ratio_before,failed_before,support_at_first_failure,first_failure_angle_deg,failed,share_in_notches,depth_crown,depth_invert,martin,elastic,particles,steps\n",
    );
    println!(
        "{:>6} {:>10} {:>9} {:>9} {:>7} {:>7} {:>7} {:>7} {:>7} {:>8}",
        "ratio",
        "KE/SE",
        "s(first)",
        "angle",
        "failed",
        "crown",
        "invert",
        "martin",
        "elastic",
        "error"
    );
    let mut worst = 0.0f64;
    for &ratio in &flags.ratios {
        let mut run = Breakout::granite(ratio, flags.radius_over_dx)?;
        run.packing = flags.packing.packing(
            flags.jitter_fraction,
            flags.jitter_seed,
            iksph::paper::H_OVER_DX,
        );
        run.friction = flags
            .residual_friction
            .map(iksph::damage::ResidualFriction::new)
            .transpose()?;
        let a = run.radius;
        let dx = a / run.radius_over_dx;
        let out = flags.out.clone();
        let mut saved: std::io::Result<()> = Ok(());
        let o = run.run_with(|stage, sim: &dyn SimulationView| {
            let name = match stage {
                Stage::Start => "start",
                Stage::FirstFailure => "first_failure",
                Stage::End => "end",
            };
            let modes = sim.failure_modes().unwrap_or(&[]).to_vec();
            let view = MapView {
                lo: iksph::Vector::splat(-2.5 * a),
                hi: iksph::Vector::splat(2.5 * a),
                width_px: 700,
                dx,
            };
            let title = format!(
                "sigma_max/sigma_c = {ratio}: {name}, t = {:.2} ms",
                sim.time() * 1e3
            );
            let img = particle_map(
                sim.positions(),
                &view,
                &title,
                &Decorations::default(),
                |i| modes.get(i).map_or([205, 205, 205], |&m| mode_colour(m)),
            );
            if saved.is_ok() {
                saved = img.save(&out.join(format!("ratio_{ratio}_{name}.png")));
            }
        })?;
        saved?;
        let profile: Vec<String> = [1.1, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0]
            .iter()
            .filter_map(|&r| {
                o.crown_width
                    .iter()
                    .min_by(|p, q| (p.0 - r).abs().total_cmp(&(q.0 - r).abs()))
            })
            .map(|(y, w)| format!("{y:.2}:{w:.2}"))
            .collect();
        println!(
            "  failed width over a above the crown (y/a:width/a): {}",
            profile.join(" ")
        );
        let depth = 0.5 * (o.depth_crown + o.depth_invert);
        let error = depth / o.martin - 1.0;
        if error.abs() > worst.abs() {
            worst = error;
        }
        println!(
            "{:>6} {:>10.2e} {:>9.3} {:>9.1} {:>7} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>+7.1}%",
            ratio,
            o.kinetic_ratio_before,
            o.support_at_first_failure,
            o.first_failure_angle_deg,
            o.failed,
            o.depth_crown,
            o.depth_invert,
            o.martin,
            o.elastic,
            100.0 * error
        );
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            o.ratio,
            o.kinetic_ratio_before,
            o.failed_before,
            o.support_at_first_failure,
            o.first_failure_angle_deg,
            o.failed,
            o.share_in_notches,
            o.depth_crown,
            o.depth_invert,
            o.martin,
            o.elastic,
            o.particles,
            o.steps
        )?;
    }
    std::fs::write(flags.out.join("summary.csv"), csv)?;
    println!("largest depth error: {:+.1}%", 100.0 * worst);
    Ok(())
}
