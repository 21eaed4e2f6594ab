//! Paper specimen (2): two stepped 45° flaws under uniaxial compression (IKSPH, IJMST 2021,
//! Fig. 6–7; Bobet & Einstein 1998 geometry).
//!
//! Geometry 76.2 × 152.4 mm, default Δx = 0.9525 mm (80 × 160 lattice, 12 800 particles before PDSM;
//! the paper used 12 738); two 12.7 mm flaws at 45° whose inner tips lie 12.7 mm apart on a vertical
//! ligament (our reconstruction: the paper does not give the ligament). Paper rock and strength.
//!
//! Expect: wing cracks from all four tips; the inner wings link the flaws (coalescence).
//!
//! Flags: `--dx <m>` (particle spacing), `--rate <m/s>` (platen closing speed; cost ∝ 1/rate),
//! `--coupling degrade|pair|row` (fracture coupling, default degrade), `--packing
//! square|hexagonal|jittered|relaxed` (with `--jitter-fraction <f>`, `--jitter-seed <n>`), `--shielding`, `--nonlocal`,
//! `--residual-friction <μ_r>`, `--pdsm-radius <m>` (the flaws' PDSM radius r_d in metres,
//! so that their aperture 2 r_d stays the same at every `--dx`),
//! `--out <dir>`, `--quiet`. The example runs the specimen's scene (`cargo run --release -- new
//! NAME`) with the flags applied, through the same path as `iksph run`, and writes the same files.
//!
//! What the flags cost and buy (measured on the intact UCS, docs/accuracy-cost.md): `--dx
//! 1.25e-3` is ≈ 6× faster than the default 0.625 mm for 2.8 % instead of 1.9 % UCS error
//! (`--dx 2.5e-3`: ≈ 35× faster, 5.1 %); a 2× faster `--rate` halves the time and moves the
//! UCS by < 1 point; `--coupling pair` / `row` over-predict the UCS by 11 % / 20 % at 2.5 mm.
//!
//! Run: `cargo run --release --example two_flaws`
mod common;

fn main() {
    common::run("two_flaws");
}
