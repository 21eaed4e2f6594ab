//! Packings (issue 16): the square, hexagonal and jittered fills of a region, as a library and a
//! scene option.

use iksph::Vector;
use iksph::scene::Scene;
use iksph::specimen::{Packing, Specimen};

fn box_fill(packing: Packing) -> Specimen {
    let inside = |p: Vector| p.x > 0.0 && p.x < 0.05 && p.y > 0.0 && p.y < 0.1;
    Specimen::filled(Vector::ZERO, Vector::new(0.05, 0.1), 1e-3, packing, inside).unwrap()
}

fn nearest_distances(x: &[Vector]) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, a)| {
            x.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| (*a - *b).length())
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The square fill is `Specimen::rectangle`, bit for bit.
#[test]
fn square_fill_is_the_rectangle() {
    let r = Specimen::rectangle(Vector::ZERO, Vector::new(0.05, 0.1), 1e-3).unwrap();
    assert_eq!(box_fill(Packing::Square).positions(), r.positions());
}

/// Every packing has the square lattice's area per particle: the count fills the box to
/// within its boundary rows, and the hexagonal nearest-neighbour distance is √(2/√3) Δx.
#[test]
fn packings_have_the_same_area_per_particle() {
    let hex = box_fill(Packing::Hexagonal);
    assert!(
        (hex.len() as f64 / 5000.0 - 1.0).abs() < 0.02,
        "{} hexagonal particles",
        hex.len()
    );
    let d = nearest_distances(&hex.positions()[..400]);
    let a = 1e-3 * (2.0 / 3f64.sqrt()).sqrt();
    assert!(
        d.iter().all(|&d| (d / a - 1.0).abs() < 1e-9),
        "hexagonal side"
    );
    let jit = box_fill(Packing::Jittered {
        fraction: 0.2,
        seed: 3,
    });
    assert_eq!(jit.len(), 5000);
}

/// A jittered particle's area is its Voronoi cell, clipped to the box: the cells tile the box
/// (the total is its area to round-off), they vary with the jitter, and the lattice fills keep
/// dx² each. The masses the simulation gives the particles are ρ0 × area.
#[test]
fn jittered_areas_are_voronoi_cells_that_tile_the_box() {
    let dx2 = 1e-6;
    for fraction in [0.05, 0.2, 0.5] {
        let jit = box_fill(Packing::Jittered { fraction, seed: 3 });
        let a = jit.areas();
        let total: f64 = a.iter().sum();
        assert!(
            (total / 0.005 - 1.0).abs() < 1e-12,
            "f {fraction}: total {total}"
        );
        let (lo, hi) = a
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(x, y), &v| (x.min(v), y.max(v)));
        // An offset of f Δx moves a bisector by at most f Δx: cells within (1 ± 2f)² dx².
        assert!(lo < dx2 * (1.0 - 0.5 * fraction) && hi > dx2 * (1.0 + 0.5 * fraction));
        assert!(lo > 0.0 && hi <= dx2 * (1.0 + 2.0 * fraction).powi(2) + 1e-18);
    }
    for packing in [Packing::Square, Packing::Hexagonal] {
        assert!(box_fill(packing).areas().iter().all(|&a| a == dx2));
    }
    let jit = box_fill(Packing::Jittered {
        fraction: 0.2,
        seed: 3,
    });
    let areas = jit.areas();
    let sim = iksph::Simulation::builder(jit)
        .material(iksph::Material::elastic(iksph::paper::paper_rock()))
        .build()
        .unwrap();
    for (m, a) in sim.masses().iter().zip(&areas) {
        assert_eq!(*m, 2600.0 * a);
    }
}

/// The jitter is seeded (the same seed gives the same bits, another seed others) and bounded by
/// its fraction of Δx.
#[test]
fn jitter_is_seeded_and_bounded() {
    let j = |seed| {
        box_fill(Packing::Jittered {
            fraction: 0.25,
            seed,
        })
    };
    let (a, b, c) = (j(7), j(7), j(8));
    assert_eq!(a.positions(), b.positions());
    assert_ne!(a.positions(), c.positions());
    let sq = box_fill(Packing::Square);
    let worst = a
        .positions()
        .iter()
        .zip(sq.positions())
        .map(|(p, q)| (*p - *q).abs().max_element())
        .fold(0.0f64, f64::max);
    assert!(
        worst <= 0.25e-3 + 1e-15 && worst > 0.2e-3,
        "largest offset {worst}"
    );
    let bad = Specimen::filled(
        Vector::ZERO,
        Vector::ONE,
        0.1,
        Packing::Jittered {
            fraction: 0.6,
            seed: 1,
        },
        |_| true,
    );
    assert!(bad.unwrap_err().to_string().contains("jitter_fraction"));
}

fn single_flaw_with(extra: &str) -> Result<Scene, iksph::scene::SceneError> {
    let text = Scene::example("single_flaw")
        .unwrap()
        .to_toml()
        .replace("dx_m = 0.000625\n", &format!("dx_m = 0.0025\n{extra}"));
    Scene::parse(&text, "packing.toml")
}

/// `[specimen] packing` builds the fill it names; the jitter fields are refused elsewhere and
/// out of range, with their field.
#[test]
fn scene_packing_builds_its_fill() {
    let sq = single_flaw_with("").unwrap().build().unwrap().specimen;
    let hex = single_flaw_with("packing = \"hexagonal\"\n")
        .unwrap()
        .build()
        .unwrap()
        .specimen;
    let jit = single_flaw_with("packing = \"jittered\"\njitter_fraction = 0.1\njitter_seed = 4\n")
        .unwrap()
        .build()
        .unwrap()
        .specimen;
    assert_ne!(sq.positions(), hex.positions());
    assert_ne!(sq.positions(), jit.positions());
    assert!((hex.len() as f64 / sq.len() as f64 - 1.0).abs() < 0.05);
    let e = single_flaw_with("jitter_fraction = 0.1\n").unwrap_err();
    assert_eq!(e.field, "specimen.jitter_fraction");
    let e = single_flaw_with("packing = \"jittered\"\njitter_fraction = 0.7\n").unwrap_err();
    assert_eq!(e.field, "specimen.jitter_fraction");
    let e = single_flaw_with("packing = \"triangular\"\n").unwrap_err();
    assert!(e.field.contains("packing"), "{e}");
}

/// Run the single-flaw scene (or `name`) at `dx` with `packing`; with `nonlocal`, the nonlocal
/// failure check and the corrected momentum instead of the crack band; the summary the run
/// writes.
fn run_specimen(name: &str, dx: f64, packing: &str, nonlocal: bool) -> serde_json::Value {
    let mut s = Scene::example(name).unwrap();
    s.specimen.dx_m = dx;
    s.specimen.packing = match packing {
        "hexagonal" => iksph::scene::PackingKind::Hexagonal,
        _ => iksph::scene::PackingKind::Square,
    };
    s.failure.nonlocal = nonlocal;
    s.effects.corrected_momentum = nonlocal;
    if nonlocal {
        // The nonlocal check as measured before the crack band (docs/fracture.md).
        s.failure.fracture_energy_j_m2 = None;
        s.failure.band_width_dx = None;
    }
    let text = s.to_toml();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    iksph::scene::run(
        &s,
        &text,
        "packing.toml",
        &iksph::scene::RunOptions::new(&out),
        &mut |_| {},
    )
    .unwrap();
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

/// The nonlocal check averages a uniform stress to itself (Shepard normalisation), so the
/// intact specimen, which reaches the envelope everywhere at once, keeps its strength: within 5 %
/// of Mohr–Coulomb's UCS (issue 16, target 6) with the corrected momentum (measured −0.4 %; the
/// plain local form −5.2 % at this 2.5 mm spacing).
#[test]
fn nonlocal_failure_keeps_the_intact_strength() {
    let v = run_specimen("intact_ucs", 2.5e-3, "square", true);
    let b = v["peak_stress"].as_f64().unwrap();
    println!("intact UCS at 2.5 mm, nonlocal + corrected momentum: {b:.4e} Pa");
    assert!((b / 25.52e6 - 1.0).abs() < 0.05, "nonlocal UCS {b:e}");
    assert_eq!(v["first_failure"]["mode"], "Shear");
}

/// Specimen (1) at `dx` on the square and the hexagonal packing (`nonlocal` as in
/// [`run_specimen`]), their peaks asserted within 7 % of each other; the two summaries.
fn packing_pair(dx: f64, nonlocal: bool) -> (serde_json::Value, serde_json::Value) {
    let sq = run_specimen("single_flaw", dx, "square", nonlocal);
    let hex = run_specimen("single_flaw", dx, "hexagonal", nonlocal);
    let peak = |v: &serde_json::Value| v["peak_stress"].as_f64().unwrap();
    println!(
        "single flaw at {} mm, {}: square {:.3} MPa, hexagonal {:.3} MPa",
        dx * 1e3,
        if nonlocal {
            "nonlocal + corrected momentum"
        } else {
            "crack band"
        },
        peak(&sq) / 1e6,
        peak(&hex) / 1e6
    );
    assert!((peak(&hex) / peak(&sq) - 1.0).abs() < 0.07);
    (sq, hex)
}

/// Issue 16, target 1 at 1.25 mm (docs/fracture.md): with the nonlocal check and the corrected
/// momentum, specimen (1) on the square and the hexagonal packing peaks within 7 % (plain:
/// 10.4 against 3.9 MPa), fails first in tension at the tips, and both wings turn within 15° of
/// the load axis. (At 2.5 mm the two packings still differ by 31 %: see the doc.)
#[test]
fn square_and_hexagonal_packings_agree_with_the_nonlocal_check() {
    let (sq, hex) = packing_pair(1.25e-3, true);
    for v in [&sq, &hex] {
        assert_eq!(v["first_failure"]["mode"], "Tensile");
        for tip in v["tips"].as_array().unwrap() {
            let far = tip["far_direction_deg"].as_f64();
            println!(
                "tip far direction {far:?}, initiation at {} of the peak",
                tip["initiation_ratio"]
            );
            assert!(far.is_some_and(|f| f.abs() < 15.0), "far direction {far:?}");
        }
    }
}

/// Issue 16, target 1 with the specimens' default crack band (docs/fracture.md): specimen (1) at
/// 2.5 mm on the square and the hexagonal packing peaks within 7 % (measured 6.26 and
/// 6.22 MPa; without the band 7.05 and 5.74), first fails in tension, and the wings' far
/// directions agree within 10°. (At 1.25 mm they differ by 9.6 %, at 0.625 mm by 2.2 %.)
#[test]
fn square_and_hexagonal_packings_agree_with_the_crack_band() {
    let (sq, hex) = packing_pair(2.5e-3, false);
    let far = |v: &serde_json::Value| -> Vec<f64> {
        v["tips"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                t["far_direction_deg"]
                    .as_f64()
                    .expect("a wing at every tip")
            })
            .collect()
    };
    let (a, b) = (far(&sq), far(&hex));
    println!("far directions: square {a:?}, hexagonal {b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 10.0, "far directions {a:?} vs {b:?}");
    }
    for v in [&sq, &hex] {
        assert_eq!(v["first_failure"]["mode"], "Tensile");
    }
}
