//! Strength reference: intact 50 × 100 mm specimen in uniaxial compression (PHYSICS.md B.2, C2).
//!
//! The Mohr–Coulomb uniaxial compressive strength of the paper's rock is
//! 2c cos φ/(1 − sin φ) = 25.52 MPa at a plane-strain strain of 1.47e-3. Default Δx = 0.625 mm.
//!
//! Flags: as `single_flaw` (`--dx`, `--rate`, `--coupling`, `--out`).
//!
//! Run: `cargo run --release --example intact_ucs`
mod common;

fn main() {
    common::compression(
        "intact_ucs",
        "intact UCS",
        0.625e-3,
        iksph::specimens::Compression::intact,
    );
}
