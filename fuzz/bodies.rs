//! The bodies of the fuzz targets, shared with the corpus replay test (`tests/it/fuzz_corpus.rs`
//! includes this file): each must return for every input, never panic, hang or exhaust memory.
#![allow(dead_code)] // each target uses one body

use iksph::scene::Scene;

/// The scene the checkpoint target restores into (its checkpoints are the seeds in
/// `fuzz/corpus/checkpoint/`): 10 × 20 particles, Mohr–Coulomb with stress degradation and a
/// crack band, a fissure cut, viscosity and crack contact, so that every part of a checkpoint is
/// non-empty.
pub const TINY_SCENE: &str = r#"name = "tiny"

[specimen]
shape = "rectangle"
width_m = 0.01
height_m = 0.02
dx_m = 0.001

[material]
density_kg_m3 = 2600.0
youngs_modulus_pa = 17e9
poisson_ratio = 0.14

[failure]
criterion = "mohr_coulomb"
cohesion_pa = 5.95e6
friction_angle_deg = 40.0
tensile_strength_pa = 2e5
fracture_energy_j_m2 = 0.05

[pdsm]
action = "cut"

[[fissures]]
centre_m = [0.005, 0.01]
length_m = 0.004
angle_deg = 45.0

[platens]
speed_m_s = 2.0
ramp_s = 1e-6

[effects]
viscosity = { alpha = 0.3, beta = 0.3 }
crack_contact = {}

[time]
max_steps = 400

[output]
sample_every_steps = 20
frame_every_steps = 100
checkpoint_every_steps = 100
checkpoint_every_minutes = 0.0
"#;

/// Scene parser and validator: any text, a 64 MB budget for what a scene may build.
pub fn scene(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = Scene::parse_within(text, "fuzz.toml", 64e6);
    }
}

/// Checkpoint reader: the file format (header, length, checksum), then the payload — the
/// file's own if it decodes, else the bytes as they are — restored into [`TINY_SCENE`] as
/// `iksph run --resume` restores.
pub fn checkpoint(data: &[u8]) {
    let payload = iksph::checkpoint::decode_file(data).unwrap_or(data);
    let scene = Scene::parse(TINY_SCENE, "tiny.toml").expect("the tiny scene is valid");
    let mut sim = scene.simulation().expect("the tiny scene builds");
    if iksph::scene::restore_checkpoint(TINY_SCENE, sim.as_mut(), payload).is_ok() {
        // A checkpoint that restores steps on.
        let _ = sim.run_steps(2);
    }
}

/// ParaView reader: a `.vtp` frame, and the same bytes as a `.pvd` collection.
pub fn vtk(data: &[u8]) {
    let _ = iksph::vtk::Frame::from_vtp(data);
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = iksph::vtk::Collection::from_pvd(text);
    }
}
