//! The crack band's energy (issue 16): a notched bar pulled apart until it separates, at three
//! spacings and two band widths, against the fracture energy G_f — what the dissipated energy
//! per unit crack depends on, and what each resolution costs.
//!
//! Run: `cargo run --release --example crack_band [-- --fracture-energy 5 --shielding --nonlocal]`
use clap::Parser;
use iksph::accuracy::NotchedBar;
use iksph::damage::CrackBand;

#[derive(Parser)]
#[command(about = "Crack-band energy per unit ligament of a notched bar against G_f")]
struct Flags {
    /// G_f [J/m²].
    #[arg(long, default_value_t = 5.0)]
    fracture_energy: f64,
    /// With the three-point crack shielding (`Builder::crack_shielding`).
    #[arg(long)]
    shielding: bool,
    /// With the nonlocal failure check (`Builder::nonlocal_failure`).
    #[arg(long)]
    nonlocal: bool,
}

fn main() -> iksph::Result<()> {
    let f = Flags::parse();
    let e = iksph::paper::paper_rock().youngs_modulus();
    println!(
        "| Δx [mm] | h_b / Δx | particles | energy per ligament [J/m²] | / G_f | crack length [mm] | energy per crack length / G_f | diffuse | failed | softening | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for band_width in [1.0, CrackBand::DEFAULT_BAND_WIDTH_OVER_DX] {
        for dx in [1e-3, 0.5e-3, 0.25e-3] {
            let band = CrackBand::new(f.fracture_energy, e, band_width)?;
            let o = NotchedBar {
                dx,
                band: Some(band),
                shielding: f.shielding,
                nonlocal: f.nonlocal,
            }
            .run()?;
            println!(
                "| {:.2} | {band_width} | {} | {:.2} | {:.3} | {:.2} | {} | {:.1} % | {} | {} | {:.1} |",
                dx * 1e3,
                o.particles,
                o.energy_per_ligament,
                o.energy_per_ligament / f.fracture_energy,
                o.crack_length * 1e3,
                o.energy_per_crack_length
                    .map_or("–".into(), |g| format!("{:.3}", g / f.fracture_energy)),
                100.0 * o.diffuse_share,
                o.failed,
                o.softening,
                o.seconds
            );
        }
    }
    Ok(())
}
