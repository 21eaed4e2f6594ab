//! The paper's specimens and the strength references at coarse resolution (the examples run
//! them at full resolution). Each checks numbers a wrong implementation would miss.

use iksph::Vector;
use iksph::cracks::{CrackOptions, CrackReport, FailureMap, analyse};
use iksph::failure::FailureMode;
use iksph::fissure::Fissure;
use iksph::loading::{LoadingOptions, Record, principal_axis_from_vertical};
use iksph::paper::{Brazilian, Compression};

fn opts() -> LoadingOptions {
    LoadingOptions {
        snapshots: false,
        max_strain: 2e-3,
        ..LoadingOptions::default()
    }
}

/// Failed particles (initial positions) and their modes.
fn failed(modes: &[FailureMode], x0: &[Vector]) -> Vec<(Vector, FailureMode)> {
    modes
        .iter()
        .zip(x0)
        .filter(|(m, _)| m.is_failed())
        .map(|(m, p)| (*p, *m))
        .collect()
}

fn tips(f: &Fissure) -> [Vector; 2] {
    [f.a, f.b]
}

#[test]
fn intact_ucs_within_ten_percent_first_failure_in_shear() {
    let test = Compression::intact(2.5e-3);
    let (mut sim, _) = test.build().unwrap();
    let rec = test.run(&mut sim, &opts(), &mut |_| {}).unwrap();
    let peak = rec.peak_sample();
    let ucs = test.strength.uniaxial_compressive_strength();
    println!(
        "intact UCS: peak {:.2} MPa vs {:.2} MPa; first failure {:?}",
        peak.stress / 1e6,
        ucs / 1e6,
        rec.first_failure.map(|f| f.mode)
    );
    assert!(
        (peak.stress / ucs - 1.0).abs() < 0.10,
        "peak {:.2} MPa",
        peak.stress / 1e6
    );
    assert_eq!(rec.first_failure.unwrap().mode, FailureMode::Shear);
    // Strain at peak near UCS/E' = 1.47e-3.
    assert!(
        (peak.strain / 1.47e-3 - 1.0).abs() < 0.15,
        "strain at peak {:e}",
        peak.strain
    );
    assert!(rec.max_kinetic_ratio_to_peak() < 0.05);
}

/// The crack analytics of a finished run, with `opts`.
fn cracks_of(
    sim: &dyn iksph::SimulationView,
    fissures: &[Fissure],
    rec: &Record,
    opts: &CrackOptions,
) -> CrackReport {
    let map = FailureMap::of(sim).unwrap();
    analyse(&map, fissures, rec, opts, true)
}

#[test]
fn brazilian_disc_splits_along_the_loaded_diameter() {
    let test = Brazilian::new(1.25e-3);
    let mut sim = test.build().unwrap();
    // Run until the load has fallen to half the peak (issue 16: no crack at the free sides
    // before then).
    let until_half = LoadingOptions {
        stop_below: 0.5,
        ..opts()
    };
    let rec = test.run(&mut sim, &until_half, &mut |_| {}).unwrap();
    // The analytics find the main crack (the longest) along the loaded diameter, through the
    // centre.
    let report = cracks_of(&sim, &[], &rec, &CrackOptions::default());
    let main = report
        .cracks
        .iter()
        .max_by(|a, b| a.length_m.total_cmp(&b.length_m))
        .unwrap();
    println!(
        "Brazilian main crack: {} particles, {:.1} mm long, {:.1} Δx wide, {:.1}° from the load axis, centroid ({:.1}, {:.1}) mm",
        main.particles,
        main.length_m * 1e3,
        main.width_dx,
        main.orientation_deg,
        main.centroid_m[0] * 1e3,
        main.centroid_m[1] * 1e3
    );
    assert!(!main.blob);
    assert!(main.orientation_deg.abs() < 10.0, "{main:?}");
    assert!(Vector::from(main.centroid_m).length() < 0.1 * test.diameter);
    assert!(main.length_m > 0.3 * test.diameter, "{main:?}");
    let ff = rec.first_failure.unwrap();
    let d = test.diameter;
    let dist = Vector::from(ff.position).length();
    let peak = rec.peak_sample().stress;
    let f = failed(sim.failure_modes().unwrap(), sim.initial_positions());
    let pts: Vec<Vector> = f.iter().map(|p| p.0).collect();
    let angle = principal_axis_from_vertical(&pts).unwrap().to_degrees();
    println!(
        "Brazilian: first failure {:?} at {:.3} D; peak {:.1} kN/m vs {:.1}; crack {angle:.1}° from vertical",
        ff.mode,
        dist / d,
        peak / 1e3,
        test.expected_peak_load() / 1e3
    );
    assert_eq!(ff.mode, FailureMode::Tensile);
    // With the crack band the centre softens first and the first particle to open fully lies
    // on the loaded diameter near the centre (0.11 D at 1.25 mm; without the band 0.09 D).
    assert!(
        dist < 0.15 * d && ff.position[0].abs() < 2.0 * test.dx,
        "first failure {:.3} D from the centre at {:?}",
        dist / d,
        ff.position
    );
    assert!(
        angle.abs() < 10.0,
        "crack at {angle}° from the loaded diameter"
    );
    // Nothing has failed at the free sides (the rim away from the platens, |x| > 0.3 D).
    let side = pts.iter().filter(|p| p.x.abs() > 0.3 * d).count();
    assert_eq!(side, 0, "{side} failed particles at the free sides");
    assert!(
        (peak / test.expected_peak_load() - 1.0).abs() < 0.15,
        "peak {peak:e}"
    );
}

fn run_flawed(test: &Compression) -> (Record, Vec<(Vector, FailureMode)>, CrackReport) {
    run_flawed_with(test, &opts())
}

fn run_flawed_with(
    test: &Compression,
    opts: &LoadingOptions,
) -> (Record, Vec<(Vector, FailureMode)>, CrackReport) {
    let (mut sim, _) = test.build().unwrap();
    let rec = test.run(&mut sim, opts, &mut |_| {}).unwrap();
    let f = failed(sim.failure_modes().unwrap(), sim.initial_positions());
    let report = cracks_of(&sim, &test.fissures, &rec, &test.crack_options());
    (rec, f, report)
}

#[test]
fn single_flaw_grows_tensile_wings_parallel_to_the_load() {
    let test = Compression::single_flaw(1.25e-3);
    let h = 1.2 * test.dx;
    let flaw = test.fissures[0];
    // With the snapshots: the stages' energies.
    let with_snapshots = LoadingOptions {
        snapshots: true,
        ..opts()
    };
    let (rec, f, report) = run_flawed_with(&test, &with_snapshots);
    // Each tip gets a crack, initiated below the peak.
    for tip in &report.tips {
        println!("tip {}.{}: {tip:?}", tip.fissure, tip.end);
        assert!(tip.crack.is_some(), "{tip:?}");
        assert!(tip.initiation_ratio.unwrap() < 1.0, "{tip:?}");
    }
    let ff = rec.first_failure.unwrap();
    let near_tip = |p: Vector| {
        tips(&flaw)
            .iter()
            .map(|t| (p - *t).length())
            .fold(f64::INFINITY, f64::min)
    };
    let d_first = near_tip(Vector::from(ff.position));
    // Wing paths: failed particles more than 2h from the flaw.
    let wing: Vec<_> = f
        .iter()
        .filter(|(p, _)| flaw.distance(*p) > 2.0 * h)
        .collect();
    let tensile = wing
        .iter()
        .filter(|(_, m)| *m == FailureMode::Tensile)
        .count() as f64
        / wing.len() as f64;
    // Beyond one flaw length from the tips: upper and lower wing directions.
    let far: Vec<Vector> = f
        .iter()
        .map(|p| p.0)
        .filter(|p| near_tip(*p) > flaw.length())
        .collect();
    let (upper, lower): (Vec<Vector>, Vec<Vector>) = far.iter().partition(|p| p.y > 0.05);
    let au = principal_axis_from_vertical(&upper).unwrap().to_degrees();
    let al = principal_axis_from_vertical(&lower).unwrap().to_degrees();
    println!(
        "single flaw: peak {:.2} MPa; first failure {:?} {:.2} h from a tip; {} wing particles, {:.0} % tensile; far wings at {au:.1}° and {al:.1}° from the load axis",
        rec.peak_sample().stress / 1e6,
        ff.mode,
        d_first / h,
        wing.len(),
        100.0 * tensile
    );
    assert!(
        d_first < 2.0 * h,
        "first failure {:.2} h from the nearest tip",
        d_first / h
    );
    assert!(
        wing.len() > 30 && tensile >= 0.8,
        "{} wing particles, {tensile} tensile",
        wing.len()
    );
    assert!(
        upper.len() > 5 && lower.len() > 5,
        "wings did not grow beyond one flaw length"
    );
    assert!(au.abs() < 20.0 && al.abs() < 20.0, "wings at {au}° / {al}°");
    assert!(rec.peak_sample().stress < 0.8 * test.strength.uniaxial_compressive_strength());
    // The crack band's energy at each stage: split without loss between the cracks, the blobs
    // and the diffuse rest, summing to the sample's dissipated energy; at the end the cracks
    // hold most of it, at an energy per unit crack length of the order of G_f (1.4–2.2 G_f
    // at 0.42–1.25 mm in docs/fracture.md: cracks wider than the band dissipate more).
    let g_f = test
        .crack_band
        .expect("the specimens' crack band")
        .fracture_energy();
    for stage in &report.stages {
        let e = stage.energy.expect("a stage with a crack band");
        let split = e.cracks_j_per_m + e.blobs_j_per_m + e.diffuse_j_per_m;
        println!(
            "{}: {e:?}, {:?} G_f",
            stage.label,
            e.per_crack_length().map(|g| g / g_f)
        );
        assert!((split - e.total_j_per_m).abs() <= 1e-12 * e.total_j_per_m.max(1e-30));
        let sampled = stage.sample.fracture_energy;
        assert!((e.total_j_per_m - sampled).abs() <= 1e-12 * sampled.max(1e-30));
        let cracks: f64 = stage
            .cracks
            .iter()
            .filter_map(|c| c.fracture_energy_j_per_m)
            .sum();
        assert!((cracks - e.cracks_j_per_m - e.blobs_j_per_m).abs() <= 1e-12 * split.max(1e-30));
    }
    assert_eq!(
        report.stages.len(),
        4,
        "first failure, peak, post-peak, end"
    );
    let end = report.stages.last().unwrap().energy.unwrap();
    let per_length = end.per_crack_length().unwrap() / g_f;
    assert!(
        end.cracks_j_per_m > 0.8 * end.total_j_per_m && (0.8..2.5).contains(&per_length),
        "at the end {end:?}: {per_length} G_f per unit crack length"
    );
    assert!(
        report
            .cracks
            .iter()
            .all(|c| c.fracture_energy_j_per_m.is_some())
    );
}

/// Is there a path of failed particles (steps ≤ 1.5 Δx) from near `a` to near `b`?
fn linked(failed: &[Vector], a: Vector, b: Vector, dx: f64, near: f64) -> bool {
    let mut seen = vec![false; failed.len()];
    let mut stack: Vec<usize> = (0..failed.len())
        .filter(|&i| (failed[i] - a).length() < near)
        .collect();
    for &i in &stack {
        seen[i] = true;
    }
    while let Some(i) = stack.pop() {
        if (failed[i] - b).length() < near {
            return true;
        }
        for j in 0..failed.len() {
            if !seen[j] && (failed[j] - failed[i]).length() < 1.5 * dx {
                seen[j] = true;
                stack.push(j);
            }
        }
    }
    false
}

#[test]
fn two_flaws_grow_wings_and_coalesce() {
    let test = Compression::two_flaws(1.905e-3);
    let h = 1.2 * test.dx;
    let (lower, upper) = (test.fissures[0], test.fissures[1]);
    let (rec, f, _) = run_flawed(&test);
    let pts: Vec<Vector> = f.iter().map(|p| p.0).collect();
    let near = |t: Vector| pts.iter().filter(|p| (**p - t).length() < 3.0 * h).count();
    let (outer_lo, inner_lo, inner_up, outer_up) = (lower.a, lower.b, upper.a, upper.b);
    let counts = [
        near(outer_lo),
        near(inner_lo),
        near(inner_up),
        near(outer_up),
    ];
    // The PDSM gap (r_d = h) and the flaws themselves separate failed particles by up to 2h.
    let link = linked(&pts, inner_lo, inner_up, test.dx, 3.0 * h);
    println!(
        "two flaws: peak {:.2} MPa; failures near the tips {counts:?}; inner tips linked: {link}",
        rec.peak_sample().stress / 1e6
    );
    assert!(
        counts.iter().all(|&c| c > 0),
        "a tip did not crack: {counts:?}"
    );
    // Wings grew beyond the tip zones.
    let away = pts
        .iter()
        .filter(|p| lower.distance(**p) > 4.0 * h && upper.distance(**p) > 4.0 * h)
        .count();
    assert!(away > 20, "wings did not grow: {away}");
    assert!(link, "the failed zone does not link the inner tips");
}

/// Specimen (3), paper Sec. 5.3: the wings grow most in the middle of the echelon array and
/// least at its sides. The crack length at the tips of the middle column's five flaws against
/// each outer column's, when the run stops (the load fallen to 60 % of the peak), at Δx 3.75 mm:
/// measured 138.4 against 71.6 mm (1.9×; 188.5 against 106.0 mm at 2.5 mm). At the peak the
/// reading depends on Δx (middle 15.6 against 14.3 mm at 3.75 mm, 16.7 against 27.2 mm at
/// 2.5 mm, 58 against 19 mm at the default 1.875 mm: docs/specimens.md), so it is not asserted.
#[test]
fn flaw_array_cracks_grow_most_in_the_middle_column() {
    let test = Compression::flaw_array(3.75e-3);
    let (rec, _, report) = run_flawed(&test);
    // Fissures are numbered row by row, three columns each (Compression::flaw_array).
    let column = |at: fn(&iksph::cracks::Tip) -> Option<f64>| {
        let mut c = [0.0; 3];
        for tip in &report.tips {
            c[tip.fissure % 3] += at(tip).unwrap_or(0.0) * 1e3;
        }
        c
    };
    let (end, peak) = (
        column(|t| t.length_at_end_m),
        column(|t| t.length_at_peak_m),
    );
    println!(
        "flaw array: peak {:.2} MPa; crack length at the tips by column (outer, middle, outer) at the peak {peak:.1?} mm, at the end {end:.1?} mm",
        rec.peak_sample().stress / 1e6
    );
    assert_eq!(report.tips.len(), 30, "every tip analysed");
    assert!(
        end[1] > 1.5 * end[0] && end[1] > 1.5 * end[2],
        "the middle column's cracks are not the longest: {end:?} mm"
    );
}

#[test]
fn jointed_slope_fails_at_joint_tips_then_mobilises() {
    // Issue 16, target 5 (coarse): the first failures on the joints, and at mobilisation a
    // failed step path from the toe to the top surface with less than 40 % of the particles
    // failed. The quasi-static overload rate (1 /s) is what keeps the body whole: at 10 /s this
    // slope is 67.7 % failed when it mobilises (docs/specimens.md).
    let slope = iksph::paper::Slope::new(0.7);
    assert!(slope.overload_rate <= slope.quasi_static_rate());
    let (mut sim, pdsm) = slope.build().unwrap();
    assert!(pdsm.marked > 50 && slope.joints.len() >= 5);
    let opts = LoadingOptions {
        sample_every: 100,
        max_strain: 20.0,
        stop_below: 0.0,
        max_stress: 2.0 * slope.dx,
        snapshots: false,
        ..LoadingOptions::default()
    };
    let rec = slope.run(&mut sim, &opts, &mut |_| {}).unwrap();
    let ff = rec.first_failure.unwrap();
    let obs = slope.observations(&FailureMap::of(&sim).unwrap(), &rec);
    println!("slope: first failure {:?}, {obs:?}", ff.mode);
    assert_eq!(ff.mode, FailureMode::Tensile);
    // The opened joint reaches r_d = h from its centre line: within 2 h of its face.
    let (first, to_joint) = (
        obs.first_failure_overload.unwrap(),
        obs.first_failure_from_joint_h.unwrap(),
    );
    assert!(
        to_joint < 3.0,
        "first failure {to_joint:.2} h from the nearest joint"
    );
    assert!(obs.first_ten_near_joints >= 8, "{obs:?}");
    let mobilised = obs.mobilisation_overload.unwrap();
    assert!(
        first > 0.05 && first < mobilised && mobilised < 10.0,
        "{obs:?}"
    );
    assert!(obs.failed_at_mobilisation.unwrap() < 0.4, "{obs:?}");
    assert_eq!(obs.toe_to_top_path, Some(true), "{obs:?}");
}
