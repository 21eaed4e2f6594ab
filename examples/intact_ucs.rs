//! Strength reference: intact 50 × 100 mm specimen in uniaxial compression (PHYSICS.md B.2, C2).
//!
//! The Mohr–Coulomb uniaxial compressive strength of the paper's rock is
//! 2c cos φ/(1 − sin φ) = 25.52 MPa at a plane-strain strain of 1.47e-3. Default Δx = 0.625 mm.
//!
//! Flags: `--dx <m>` (particle spacing), `--rate <m/s>` (platen closing speed; cost ∝ 1/rate),
//! `--coupling degrade|pair|row` (fracture coupling, default degrade), `--packing
//! square|hexagonal|jittered|relaxed` (with `--jitter-fraction <f>`, `--jitter-seed <n>`), `--shielding`, `--nonlocal`,
//! `--residual-friction <μ_r>`,
//! `--out <dir>`, `--quiet`. The example runs the specimen's scene (`cargo run --release -- new
//! NAME`) with the flags applied, through the same path as `iksph run`, and writes the same files.
//!
//! What the flags cost and buy (measured on the intact UCS, docs/accuracy-cost.md): `--dx
//! 1.25e-3` is ≈ 6× faster than the default 0.625 mm for 2.8 % instead of 1.9 % UCS error
//! (`--dx 2.5e-3`: ≈ 35× faster, 5.1 %); a 2× faster `--rate` halves the time and moves the
//! UCS by < 1 point; `--coupling pair` / `row` over-predict the UCS by 11 % / 20 % at 2.5 mm.
//!
//! Run: `cargo run --release --example intact_ucs`
mod common;

fn main() {
    common::run("intact_ucs");
}
