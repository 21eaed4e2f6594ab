//! Paper specimen (3): an echelon array of 15 flaws under uniaxial compression (IKSPH, IJMST 2021,
//! Fig. 8–9).
//!
//! Geometry 150 × 300 mm, default Δx = 1.875 mm (80 × 160 lattice, 12 800 particles before PDSM;
//! the paper used 11 570); 15 flaws of L = 40 mm at 45° in 3 columns (C = 45 mm) × 5 rows
//! (S = 40 mm). Paper rock and strength.
//!
//! Expect: wing cracks that grow most in the middle of the array and link neighbouring flaws
//! (en-echelon bridges).
//!
//! Flags: as `single_flaw` (`--dx`, `--rate`, `--coupling`, `--out`).
//!
//! Run: `cargo run --release --example flaw_array`
mod common;

fn main() {
    common::compression(
        "flaw_array",
        "flaw array",
        1.875e-3,
        iksph::specimens::Compression::flaw_array,
    );
}
