//! Three-point crack shielding (issue 16, `iksph::shielding`): it cuts the tension that jumps a
//! failed column of a pulled bar, it changes no bit before the first failure, the pair terms
//! stay antisymmetric, the result does not depend on the thread count, and the scene field is
//! checked.

use crate::common;
use iksph::fissure::{Fissure, Pdsm, PdsmAction};
use iksph::prelude::*;

const DX: f64 = 0.5e-3;
const L: f64 = 0.02;
const H: f64 = 0.006;

/// A 20 × 6 mm bar of the paper's rock at Δx 0.5 mm whose column at x = 10.25 mm is flagged
/// failed through its full height (a crack one particle wide); nothing else can fail (strengths
/// of 1 GPa).
fn cracked_bar() -> Specimen {
    let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(L, H), DX).unwrap();
    let x = 10.25e-3;
    let crack = Fissure::new(Vector::new(x, -1e-3), Vector::new(x, H + 1e-3)).unwrap();
    s.seed_fissures(&[crack], &Pdsm::new(0.3 * DX).with_action(PdsmAction::Flag))
        .unwrap();
    s
}

fn strong_rock() -> Material<MieGruneisen, MohrCoulomb> {
    Material::elastic(iksph::paper::paper_rock())
        .with_failure(MohrCoulomb::new(1e9, 40f64.to_radians(), 1e9).unwrap())
}

/// The bar's ends (4 mm grips) pulled apart at ±0.05 m/s for `t` seconds: the mean σ_xx of the
/// bar between the grips and the column (x in 5–9 and 11.5–15 mm) over the second half of the
/// run \[Pa\], the state digest and the number of failed particles.
fn pulled(shielding: bool, threads: usize, t: f64) -> (f64, u64, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let pull = iksph::accuracy::grips(L, 0.05);
        let mut sim = Simulation::builder(cracked_bar())
            .material(strong_rock())
            .crack_shielding(shielding)
            .effects((pull, ArtificialViscosity::new(0.3, 0.3).unwrap()))
            .build()
            .unwrap();
        let failed = sim
            .failure_modes()
            .unwrap()
            .iter()
            .filter(|m| m.is_failed())
            .count();
        // σ_xx of the bar between the grips (away from the column), averaged over the second
        // half of the run (the halves ring once free).
        let mid: Vec<usize> = (0..sim.len())
            .filter(|&i| {
                let x = sim.initial_positions()[i].x;
                (0.005..0.009).contains(&x) || (0.0115..0.015).contains(&x)
            })
            .collect();
        sim.run_until(0.5 * t).unwrap();
        let mut sxx = 0.0;
        let samples = 20;
        for k in 1..=samples {
            sim.run_until(0.5 * t * (1.0 + k as f64 / samples as f64))
                .unwrap();
            sxx += mid.iter().map(|&i| sim.stress(i).xx).sum::<f64>() / mid.len() as f64;
        }
        let sxx = sxx / samples as f64;
        (sxx, sim.state_digest(), failed)
    })
}

/// Without shielding a failed column still joins the two halves: the pairs that jump over it
/// (2 Δx < 2h = 2.4 Δx) carry tension across, and the intact particles beside it pull on it
/// with their own stress, so the pulled bar stays in tension (measured 2.23 MPa between the
/// grips over 20–40 µs). Shielding cuts the jumping pairs: 0.95 MPa, less than 60 % of it. The
/// rest goes through the failed particles themselves, whose own pairs are not cut
/// (`iksph::shielding`: cutting them too was measured and not kept).
#[test]
fn shielding_cuts_the_tension_that_jumps_a_failed_column() {
    let (plain, _, failed) = pulled(false, 2, 40e-6);
    let (shielded, _, _) = pulled(true, 2, 40e-6);
    println!(
        "mean σ_xx between the grips of a bar cut by a failed column ({failed} particles): {:.3} MPa without, {:.3} MPa with shielding",
        plain / 1e6,
        shielded / 1e6
    );
    assert_eq!(failed, (H / DX).round() as usize, "one column");
    assert!(plain > 1e6, "joined without shielding: {plain:e}");
    assert!(shielded.abs() < 0.6 * plain, "with shielding: {shielded:e}");
}

/// The shielding factors are formed per row from the lower index of each pair, so 1 and 2
/// threads give the same bits.
#[test]
fn shielding_does_not_depend_on_the_thread_count() {
    let (_, a, _) = pulled(true, 1, 10e-6);
    let (_, b, _) = pulled(true, 2, 10e-6);
    assert_eq!(a, b);
}

/// Before the first failure shielding changes no bit (a bar with nothing failed, pulled for
/// 10 µs, same digest). This guards the skip's correctness — the pass and P^c are left out until
/// a particle has failed — not its saving, which only a count of instructions shows
/// (docs/fracture.md, callgrind −6.4 %).
#[test]
fn shielding_changes_nothing_before_the_first_failure() {
    let digest = |shielding: bool| {
        let bar = Specimen::rectangle(Vector::ZERO, Vector::new(L, H), DX).unwrap();
        let mut sim = Simulation::builder(bar)
            .material(strong_rock())
            .crack_shielding(shielding)
            .effects((
                iksph::accuracy::grips(L, 0.05),
                ArtificialViscosity::new(0.3, 0.3).unwrap(),
            ))
            .build()
            .unwrap();
        sim.run_until(10e-6).unwrap();
        assert!(!sim.failure_modes().unwrap().iter().any(|m| m.is_failed()));
        sim.state_digest()
    };
    assert_eq!(digest(true), digest(false));
}

/// A free cracked bar vibrating with shielding keeps its linear momentum to round-off: every
/// shielded pair term stays antisymmetric (s_ij = s_ji).
#[test]
fn shielding_conserves_momentum() {
    let k = std::f64::consts::PI / L;
    let specimen = cracked_bar().with_velocity(|x| {
        Vector::new(
            0.5 * (k * x.x).sin() * (k * x.y).cos(),
            0.3 * (k * x.x).cos() - 0.2 * (k * x.y).sin(),
        )
    });
    let mut sim = Simulation::builder(specimen)
        .material(strong_rock())
        .crack_shielding(true)
        .effects((ArtificialViscosity::new(0.3, 0.3).unwrap(),))
        .build()
        .unwrap();
    let p0 = sim.linear_momentum();
    let scale = common::momentum_scale(sim.velocities(), sim.masses());
    sim.run_steps(300).unwrap();
    let dp = (sim.linear_momentum() - p0).length() / scale;
    println!("shielded free bar: relative momentum change {dp:.2e}");
    assert!(dp < 1e-12, "relative momentum change {dp:e}");
}

/// `[failure] shielding = true` reaches the build; without a criterion it is refused at its field.
#[test]
fn scene_shielding_field() {
    let mut s = iksph::scene::Scene::example("single_flaw").unwrap();
    s.specimen.dx_m = 0.0025;
    let text = s.to_toml().replace(
        "coupling = \"stress_degradation\"\n",
        "coupling = \"stress_degradation\"\nshielding = true\n",
    );
    let b = iksph::scene::Scene::parse(&text, "shield.toml")
        .unwrap()
        .build()
        .unwrap();
    assert!(b.crack_shielding);
    let elastic = iksph::scene::Scene::example("elastic_compression")
        .unwrap()
        .to_toml()
        .replace("[failure]\n", "[failure]\nshielding = true\n");
    let e = iksph::scene::Scene::parse(&elastic, "shield.toml").unwrap_err();
    assert_eq!(e.field, "failure.shielding", "{e}");
    assert!(e.to_string().contains("criterion"), "{e}");
}
