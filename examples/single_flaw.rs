//! Paper specimen (1): single inclined flaw under uniaxial compression (IKSPH, IJMST 2021,
//! Fig. 4–5).
//!
//! Geometry 50 × 100 mm, default Δx = 0.625 mm (80 × 160 lattice, 12 800 particles before PDSM;
//! the paper used 12 675), h = 1.2 Δx; one 15 mm flaw at 45° through the centre, opened by PDSM
//! deletion with r_d = h (aperture ≈ 1.5 mm). Material: ρ 2600, E 17 GPa, ν 0.14; Mohr–Coulomb
//! c 5.95 MPa, φ 40°, σ_t 2 MPa; Mie–Grüneisen C0 = √(K/ρ0). Frictionless rigid platens close at
//! 25 mm/s (paper: 5 mm/s), i.e. ≈ 50 P-wave transits to the peak; the summary reports
//! E_kin/E_strain to show the run stays quasi-static. Runs to 0.2 % strain or until the stress
//! falls below 60 % of the peak.
//!
//! Expect: tensile wing cracks from the flaw tips that turn parallel to the load; peak well below
//! the intact 25.5 MPa.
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
//! Run: `cargo run --release --example single_flaw`
mod common;

fn main() {
    common::run("single_flaw");
}
