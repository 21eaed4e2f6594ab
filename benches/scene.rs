//! What a scene does not ask for costs nothing: one step of the single-flaw scene (Δx 1.25 mm,
//! 3 172 particles) as dispatched by the scene runner, with the effects the scene names:
//! `scene/elastic` (no failure, no effects), `scene/default` (the scene file: viscosity, crack
//! contact, Mohr–Coulomb), `scene/all` (also artificial stress and XSPH). Each runs the
//! monomorphised type the scene dispatches to (viscosity and crack contact as run-time options,
//! `src/scene/dispatch.rs`); `scene/four`: the default with the four fracture measures that
//! docs/fracture.md measures together (relaxed packing f = 0.05, residual friction μ_r 0.6,
//! three-point shielding, the nonlocal check). Compare the medians as ratios within one run.
//!
//! Run: `cargo bench -p iksph-benches --bench scene`

use criterion::{Criterion, criterion_group, criterion_main};
use iksph::scene::{ArtificialStressSpec, EffectsSpec, FailureSpec, PackingKind, Scene, XsphSpec};

fn scene() -> Scene {
    // The benches are their own workspace member (benches/): the scenes are one folder up.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/single_flaw.toml");
    let (mut s, _) = Scene::read(std::path::Path::new(path)).expect("scene");
    s.specimen.dx_m = 1.25e-3;
    s
}

fn bench(c: &mut Criterion, name: &str, s: &Scene) {
    let mut sim = s.simulation().expect("valid scene");
    sim.run_steps(20).unwrap();
    c.bench_function(&format!("scene/{name}"), |b| {
        b.iter(|| sim.run_steps(1).unwrap())
    });
}

fn scenes(c: &mut Criterion) {
    let default = scene();
    let mut elastic = default.clone();
    // No criterion and nothing that needs one (crack band, friction, shielding, nonlocal check).
    elastic.failure = FailureSpec::default();
    elastic.effects = EffectsSpec::default();
    let mut all = default.clone();
    all.effects.artificial_stress = Some(ArtificialStressSpec {
        epsilon: 0.3,
        exponent: 4,
    });
    all.effects.xsph = Some(XsphSpec { epsilon: 0.5 });
    let mut four = default.clone();
    four.specimen.packing = PackingKind::Relaxed;
    four.specimen.jitter_fraction = Some(0.05);
    four.specimen.jitter_seed = Some(1);
    four.failure.residual_friction = Some(0.6);
    four.failure.shielding = true;
    four.failure.nonlocal = true;
    bench(c, "elastic", &elastic);
    bench(c, "default", &default);
    bench(c, "all", &all);
    bench(c, "four", &four);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = scenes
}
criterion_main!(benches);
