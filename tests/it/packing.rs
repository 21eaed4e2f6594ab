//! Packings (issue 16): the square, hexagonal, jittered and relaxed fills of a region, as a
//! library and a scene option.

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

/// `Σ_j Δx² ∇_i W_ij` at `p` over the `points` other than `p` (cubic spline, Δx = 1 mm,
/// h = 1.2 Δx).
fn gradient_sum(p: Vector, points: &[Vector]) -> Vector {
    use iksph::kernel::{CubicSpline, Kernel};
    let (dx, h) = (1e-3, 1.2e-3);
    points
        .iter()
        .filter(|&&q| q != p && (p - q).length() < 2.0 * h)
        .map(|&q| CubicSpline.grad(p - q, (p - q).length(), h) * (dx * dx))
        .fold(Vector::ZERO, |a, b| a + b)
}

/// `|Σ_j Δx² ∇_i W_ij| Δx` (cubic spline, h = 1.2 Δx) of every particle of `s` at least
/// `margin` from the box's faces.
fn gradient_sums(s: &Specimen, margin: f64) -> Vec<f64> {
    let x = s.positions();
    let inner =
        |p: &Vector| p.x > margin && p.x < 0.05 - margin && p.y > margin && p.y < 0.1 - margin;
    x.iter()
        .filter(|p| inner(p))
        .map(|&p| gradient_sum(p, x).length() * 1e-3)
        .collect()
}

/// The same sum for every particle of `s`, with the mirror images of all particles across
/// the box's four faces and its four corners (the ghosts mirror walls on the faces would
/// add), without the component across the face for the particles of the outermost rows and
/// columns (which stay on their lattice row).
fn mirrored_gradient_sums(s: &Specimen) -> Vec<f64> {
    let (dx, x) = (1e-3, s.positions());
    let (w, ht) = (0.05, 0.1);
    let images: Vec<Vector> = x
        .iter()
        .flat_map(|&q| {
            [q.x, -q.x, 2.0 * w - q.x].into_iter().flat_map(move |ix| {
                [q.y, -q.y, 2.0 * ht - q.y]
                    .into_iter()
                    .map(move |iy| Vector::new(ix, iy))
            })
        })
        .collect();
    x.iter()
        .map(|&p| {
            let g = gradient_sum(p, &images);
            let free = Vector::new(
                if p.x < dx || p.x > w - dx { 0.0 } else { 1.0 },
                if p.y < dx || p.y > ht - dx { 0.0 } else { 1.0 },
            );
            (g * free).length() * dx
        })
        .collect()
}

/// The relaxed packing (issue 16): its interior particles have a vanishing kernel-gradient
/// sum (max |E_i| Δx ≤ 0.005, against ≈ 0.03 mean on the jittered lattice at f = 0.05 and
/// ≈ 0.12 at f = 0.2), it stays disordered (its mean offset from the lattice 59 % of the
/// jittered one's at f = 0.05 and 42 % at f = 0.2, asked: 40 %; at f = 0.2 1.7× the jittered
/// f = 0.05 lattice's, asked: 1.5×, which has 90× its mean |E|), its skin is relaxed against
/// the mirror images across the box's faces (the sum with them vanishes at every particle) and
/// keeps its outermost rows on the lattice rows, its offsets stay within Δx/2 and its Voronoi
/// areas tile the box.
#[test]
fn relaxed_packing_cancels_the_kernel_gradient_sum_inside() {
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let sq = box_fill(Packing::Square);
    let mean_offset = |s: &Specimen| {
        let o: Vec<f64> = s
            .positions()
            .iter()
            .zip(sq.positions())
            .map(|(p, q)| (*p - *q).length())
            .collect();
        mean(&o)
    };
    let mut jittered_offset = Vec::new();
    for fraction in [0.05, 0.2] {
        let seed = 3;
        let jit = box_fill(Packing::Jittered { fraction, seed });
        let rel = box_fill(Packing::Relaxed {
            fraction,
            seed,
            h_over_dx: 1.2,
        });
        assert_eq!(rel.len(), jit.len());
        // Inside, without images: measured from 4.5 Δx (the skin is 2h + Δx, 4 rows).
        let (ej, er) = (gradient_sums(&jit, 4.5e-3), gradient_sums(&rel, 4.5e-3));
        let worst = er.iter().fold(0.0f64, |a, &b| a.max(b));
        let (mj, mr) = (mean_offset(&jit), mean_offset(&rel));
        println!(
            "f = {fraction}: |E| dx jittered mean {:.4}, relaxed mean {:.5} max {worst:.5}; mean offset from the lattice jittered {:.4} dx, relaxed {:.4} dx",
            mean(&ej),
            mean(&er),
            mj / 1e-3,
            mr / 1e-3
        );
        assert!(
            mean(&ej) > 0.4 * fraction,
            "f {fraction}: jittered {}",
            mean(&ej)
        );
        assert!(worst <= 0.005 + 1e-12, "f {fraction}: relaxed max {worst}");
        assert!(mr > 0.4 * mj, "f {fraction}: relaxed {mr}, jittered {mj}");
        jittered_offset.push((mj, mr, mean(&ej)));
        let offsets_bounded = rel
            .positions()
            .iter()
            .zip(sq.positions())
            .all(|(p, q)| (*p - *q).abs().max_element() <= 0.5e-3 + 1e-15);
        assert!(offsets_bounded);
        // The skin (within 4 rows of a face) is relaxed against its mirror images: with
        // them the sum vanishes at every particle, where on the jittered lattice it does not.
        let (mj_all, mr_all) = (mirrored_gradient_sums(&jit), mirrored_gradient_sums(&rel));
        let worst_all = mr_all.iter().fold(0.0f64, |a, &b| a.max(b));
        println!(
            "f = {fraction}: with mirror images, jittered mean {:.4}, relaxed max {worst_all:.5}",
            mean(&mj_all)
        );
        assert!(
            worst_all <= 0.005 + 1e-12,
            "f {fraction}: relaxed max {worst_all}"
        );
        assert!(
            mean(&mj_all) > 0.4 * fraction,
            "f {fraction}: jittered {}",
            mean(&mj_all)
        );
        // The outermost rows and columns stay lattice rows.
        for (p, l) in rel.positions().iter().zip(sq.positions()) {
            if l.y < 1e-3 || l.y > 0.099 {
                assert_eq!(p.y, l.y);
            }
            if l.x < 1e-3 || l.x > 0.049 {
                assert_eq!(p.x, l.x);
            }
        }
        let total: f64 = rel.areas().iter().sum();
        assert!((total / 0.005 - 1.0).abs() < 1e-12, "total area {total}");
    }
    // More disorder than the f = 0.05 jitter, with a far smaller gradient sum.
    let ((j05, _, _), (_, r20, _)) = (jittered_offset[0], jittered_offset[1]);
    assert!(
        r20 > 1.5 * j05,
        "relaxed f = 0.2 {r20}, jittered f = 0.05 {j05}"
    );
    let bad = Specimen::filled(
        Vector::ZERO,
        Vector::ONE,
        0.1,
        Packing::Relaxed {
            fraction: 0.1,
            seed: 1,
            h_over_dx: 2.5,
        },
        |_| true,
    );
    assert!(bad.unwrap_err().to_string().contains("h_over_dx"));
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
    let rel = single_flaw_with("packing = \"relaxed\"\njitter_fraction = 0.1\njitter_seed = 4\n")
        .unwrap()
        .build()
        .unwrap()
        .specimen;
    assert_ne!(sq.positions(), hex.positions());
    assert_ne!(sq.positions(), jit.positions());
    assert_ne!(jit.positions(), rel.positions());
    assert_eq!(jit.len(), rel.len());
    assert!((hex.len() as f64 / sq.len() as f64 - 1.0).abs() < 0.05);
    let e = single_flaw_with("jitter_fraction = 0.1\n").unwrap_err();
    assert_eq!(e.field, "specimen.jitter_fraction");
    let e = single_flaw_with("packing = \"jittered\"\njitter_fraction = 0.7\n").unwrap_err();
    assert_eq!(e.field, "specimen.jitter_fraction");
    let e = single_flaw_with("packing = \"triangular\"\n").unwrap_err();
    assert!(e.field.contains("packing"), "{e}");
}

/// The command-line names of the packings (`PackingKind`'s `FromStr`, used by the examples'
/// `--packing`) are the scene file's, and each builds the library packing it names.
#[test]
fn packing_names_are_the_scene_names() {
    use iksph::scene::PackingKind;
    for kind in PackingKind::ALL {
        assert_eq!(kind.name().parse::<PackingKind>(), Ok(kind));
        let scene = single_flaw_with(&format!("packing = \"{}\"\n", kind.name())).unwrap();
        assert_eq!(scene.specimen.packing, kind);
        let p = kind.packing(0.1, 3, 1.5);
        let expected = match kind {
            PackingKind::Square => Packing::Square,
            PackingKind::Hexagonal => Packing::Hexagonal,
            PackingKind::Jittered => Packing::Jittered {
                fraction: 0.1,
                seed: 3,
            },
            PackingKind::Relaxed => Packing::Relaxed {
                fraction: 0.1,
                seed: 3,
                h_over_dx: 1.5,
            },
        };
        assert_eq!(p, expected);
        assert_eq!(
            kind.is_jittered(),
            matches!(kind, PackingKind::Jittered | PackingKind::Relaxed)
        );
    }
    let e = "triangular".parse::<PackingKind>().unwrap_err();
    assert!(e.contains("triangular") && e.contains("relaxed"), "{e}");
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
    run_scene(&s)
}

/// Run `s` through the scene path; the summary the run writes.
fn run_scene(s: &Scene) -> serde_json::Value {
    let text = s.to_toml();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    iksph::scene::run(
        s,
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

/// Why the relaxed packing's intact specimen is weak, and what cures it (docs/fracture.md,
/// "The relaxed packing's strength"). The intact specimen fails at its first shear failure, so its
/// UCS is the load at which the *most* loaded particle reaches the envelope. On the square
/// lattice every interior particle carries the same stress; on the relaxed packing the
/// particle-scale stress scatters (Mohr–Coulomb utilisation 3.5 % about its mean inside, at
/// 1.25 mm), and its weakest link fails early: 2.5 mm, scene defaults (crack band, local check),
/// seed 1, measured 21.996 against 24.186 MPa on the square lattice (−9.1 %; −10.8 % at 1.25 mm,
/// −14.4 % at 0.625 mm). Checked on the kernel average (`[failure] nonlocal`, spread 0.3 %), the
/// relaxed specimen reaches 24.021 MPa (−0.7 %; −1.3 % at 1.25 mm, −1.3 % at 0.625 mm).
#[test]
fn the_nonlocal_check_gives_the_relaxed_packing_its_intact_strength() {
    let ucs = |packing, nonlocal| {
        let mut s = Scene::example_at("intact_ucs", 2.5e-3).unwrap();
        s.specimen.packing = packing;
        if matches!(packing, iksph::scene::PackingKind::Relaxed) {
            s.specimen.jitter_fraction = Some(0.05);
            s.specimen.jitter_seed = Some(1);
        }
        s.failure.nonlocal = nonlocal;
        let v = run_scene(&s);
        assert_eq!(v["first_failure"]["mode"], "Shear");
        v["peak_stress"].as_f64().unwrap()
    };
    use iksph::scene::PackingKind::{Relaxed, Square};
    let square = ucs(Square, false);
    let local = ucs(Relaxed, false);
    let nonlocal = ucs(Relaxed, true);
    println!(
        "intact UCS at 2.5 mm: square {:.3} MPa, relaxed {:.3} (local check), {:.3} (nonlocal)",
        square / 1e6,
        local / 1e6,
        nonlocal / 1e6
    );
    assert!(local < 0.94 * square, "the relaxed packing's weakest link");
    assert!(
        (nonlocal / square - 1.0).abs() < 0.03,
        "nonlocal {nonlocal:e}"
    );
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

/// Issue 16: specimen (1) with the four measures together (relaxed packing f = 0.05, residual
/// friction μ_r = 0.6, three-point shielding, the nonlocal check) keeps its crack band's energy in
/// cracks. At 1.25 mm, seed 1 (docs/fracture.md, "The relaxed packing's strength, and the nonlocal
/// check with the band"), measured: peak 8.472 MPa; 85 % after the peak 2.3 % of the dissipated
/// energy diffuse (outside every crack), 1.11 G_f per unit crack length; at the peak both wings
/// 1.5 Δx wide and within 5° of the load axis, each past one flaw length at 0.84 / 0.85 of the
/// peak (the wings run before the peak). The notched bar does not tell the coupling
/// apart: when the kernel average also drove the softening, or only the softening neighbours were
/// left in the average, the bar still read about G_f while this specimen's damage spread as a
/// cloud, 34–46 % of the energy diffuse at the same stage (39 % with 344 softening particles
/// scattered over the specimen).
#[test]
fn the_four_measures_together_keep_specimen_one_s_damage_in_cracks() {
    let mut s = Scene::example_at("single_flaw", 1.25e-3).unwrap();
    s.specimen.packing = iksph::scene::PackingKind::Relaxed;
    s.specimen.jitter_fraction = Some(0.05);
    s.specimen.jitter_seed = Some(1);
    s.failure.residual_friction = Some(0.6);
    s.failure.shielding = true;
    s.failure.nonlocal = true;
    let v = run_scene(&s);
    let g_f = s
        .failure
        .fracture_energy_j_m2
        .expect("the scene's crack band");
    let stage = v["stage_energies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["stage"] == "post-peak 85 %")
        .expect("a stage 85 % after the peak");
    let total = stage["total_j_per_m"].as_f64().unwrap();
    let diffuse = stage["diffuse_j_per_m"].as_f64().unwrap() / total;
    let per_length = stage["per_crack_length_j_per_m2"].as_f64().unwrap() / g_f;
    let peak = v["peak_stress"].as_f64().unwrap();
    println!(
        "specimen (1), four together, 1.25 mm: peak {:.3} MPa; 85 % after it {:.1} % diffuse, {per_length:.2} G_f per unit crack length",
        peak / 1e6,
        100.0 * diffuse
    );
    assert_eq!(v["first_failure"]["mode"], "Tensile");
    assert!(
        diffuse < 0.10,
        "{:.1} % of the energy diffuse",
        100.0 * diffuse
    );
    assert!((0.7..1.5).contains(&per_length), "{per_length} G_f");
    for tip in v["tips"].as_array().unwrap() {
        let far = tip["far_direction_at_peak_deg"].as_f64();
        let width = tip["width_at_peak_dx"].as_f64();
        // The wing runs past one flaw length before the peak, not after it (reads 0.84 and
        // 0.85; docs/fracture.md, "The wing's run").
        let run = tip["load_at_flaw_length_ratio"].as_f64();
        println!(
            "tip: far direction at the peak {far:?}°, width {width:?} Δx, one flaw length at {run:?} of the peak"
        );
        assert!(far.is_some_and(|f| f.abs() < 15.0), "far direction {far:?}");
        assert!(width.is_some_and(|w| w <= 3.0), "width {width:?} Δx");
        assert!(
            run.is_some_and(|r| (0.75..0.95).contains(&r)),
            "one flaw length at {run:?} of the peak"
        );
    }
}
