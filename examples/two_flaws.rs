//! Paper specimen (2): two stepped 45° flaws under uniaxial compression (IKSPH, IJMST 2021,
//! Fig. 6–7; Bobet & Einstein 1998 geometry).
//!
//! Geometry 76.2 × 152.4 mm, default Δx = 0.9525 mm (80 × 160 lattice, 12 800 particles before PDSM;
//! the paper used 12 738); two 12.7 mm flaws at 45° whose inner tips lie 12.7 mm apart on a vertical
//! ligament (our reconstruction: the paper does not give the ligament). Paper rock and strength.
//!
//! Expect: wing cracks from all four tips; the inner wings link the flaws (coalescence).
//!
//! Flags: as `single_flaw` (`--dx`, `--rate`, `--coupling`, `--out`).
//!
//! Run: `cargo run --release --example two_flaws`
mod common;

fn main() {
    common::compression(
        "two_flaws",
        "two flaws",
        0.9525e-3,
        iksph::specimens::Compression::two_flaws,
    );
}
