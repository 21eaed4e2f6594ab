//! Crack analytics on synthetic failure maps with known answers, and on the coarse specimens.

use crate::common;
use iksph::Vector;
use iksph::cracks::{Bridge, Crack, CrackOptions, CrackReport, FailureMap, Feature, analyse};
use iksph::failure::FailureMode;
use iksph::fissure::Fissure;
use iksph::loading::{Record, Sample};
use proptest::prelude::*;

const DX: f64 = 1e-3;

/// A 120 × 120 square lattice of spacing Δx with the particles `failed(x)` failed at t = 1.
fn lattice(failed: impl Fn(Vector) -> bool) -> (Vec<Vector>, Vec<FailureMode>, Vec<f64>) {
    let mut x = Vec::new();
    for j in 0..120 {
        for i in 0..120 {
            x.push(Vector::new(i as f64 * DX, j as f64 * DX));
        }
    }
    let modes: Vec<FailureMode> = x
        .iter()
        .map(|&p| {
            if failed(p) {
                FailureMode::Tensile
            } else {
                FailureMode::Intact
            }
        })
        .collect();
    let times = modes
        .iter()
        .map(|m| if m.is_failed() { 1.0 } else { f64::NAN })
        .collect();
    (x, modes, times)
}

fn record() -> Record {
    Record {
        samples: vec![Sample {
            time: 1.0,
            stress: 1e6,
            ..Sample::default()
        }],
        ..Record::default()
    }
}

/// A record of samples `(time, stress)` at steps 1, 2, …, its peak the sample at index `peak`.
fn loaded(samples: &[(f64, f64)], peak: usize) -> Record {
    Record {
        samples: samples
            .iter()
            .zip(1..)
            .map(|(&(time, stress), step)| Sample {
                step,
                time,
                stress,
                ..Sample::default()
            })
            .collect(),
        peak,
        ..Record::default()
    }
}

fn cracks_of(
    x: &[Vector],
    modes: &[FailureMode],
    times: &[f64],
    fissures: &[Fissure],
) -> Vec<Crack> {
    analysed(x, modes, times, fissures, &record()).cracks
}

/// The analysis of the lattice map `(x, modes, times)` with `fissures` and `record`.
fn analysed(
    x: &[Vector],
    modes: &[FailureMode],
    times: &[f64],
    fissures: &[Fissure],
    record: &Record,
) -> CrackReport {
    let map = FailureMap {
        positions: x,
        modes,
        times,
        dx: DX,
        h: 1.2 * DX,
    };
    analyse(&map, fissures, record, &CrackOptions::default(), false)
}

/// A band of length `l` and width `w` through the lattice's centre at `angle` from the load
/// axis (+y).
fn band(angle_deg: f64, l: f64, w: f64) -> impl Fn(Vector) -> bool {
    let c = Vector::splat(60.0 * DX);
    let t = Vector::new(angle_deg.to_radians().sin(), angle_deg.to_radians().cos());
    move |p| {
        let d = p - c;
        d.dot(t).abs() <= 0.5 * l && d.perp_dot(t).abs() <= 0.5 * w
    }
}

/// Bands rasterised on the square lattice at lattice and off-lattice angles: length and
/// orientation within 5 % and 2°; width (area / length) within 5 % of the band's particle area
/// over its length, and of the nominal width except along a lattice diagonal (at 45° the
/// particles fall on rows 0.71 Δx apart, so a 3 Δx band holds 5 of them: 3.54 Δx of area per
/// length, which the measure reports).
#[test]
fn straight_bands_are_measured_within_five_percent() {
    for angle in [0.0, 17.0, 30.0, 45.0, 63.0, -38.0, 90.0] {
        for w in [3.0 * DX, 4.0 * DX] {
            let l = 60.0 * DX;
            let (x, m, t) = lattice(band(angle, l, w));
            let area = m.iter().filter(|m| m.is_failed()).count() as f64 * DX * DX;
            let cracks = cracks_of(&x, &m, &t, &[]);
            assert_eq!(cracks.len(), 1, "angle {angle}: {cracks:?}");
            let c = &cracks[0];
            assert!(!c.blob);
            let dl = c.length_m / l - 1.0;
            let dw = c.width_dx * DX / (area / l) - 1.0;
            let dn = c.width_dx * DX / w - 1.0;
            let mut da = (c.orientation_deg - angle).abs();
            if da > 90.0 {
                da = 180.0 - da;
            }
            println!(
                "angle {angle:5.1}° width {:.0} Δx: length {:+.2} %, width {:+.2} % (nominal {:+.2} %), orientation {:+.2}°",
                w / DX,
                100.0 * dl,
                100.0 * dw,
                100.0 * dn,
                da
            );
            assert!(dl.abs() < 0.05, "angle {angle}, w {w}: length {dl:+.3}");
            assert!(dw.abs() < 0.05, "angle {angle}, w {w}: width {dw:+.3}");
            if angle != 45.0 {
                assert!(
                    dn.abs() < 0.05,
                    "angle {angle}, w {w}: nominal width {dn:+.3}"
                );
            }
            assert!(da < 2.0, "angle {angle}: orientation {}", c.orientation_deg);
        }
    }
}

#[test]
fn a_round_blob_is_a_blob_as_wide_as_it_is_long() {
    let c = Vector::splat(60.0 * DX);
    let d = 16.0 * DX;
    let (x, m, t) = lattice(|p| (p - c).length() <= 0.5 * d);
    let cracks = cracks_of(&x, &m, &t, &[]);
    assert_eq!(cracks.len(), 1);
    let b = &cracks[0];
    assert!(b.blob, "{b:?}");
    // Length: the diameter; width: area/length = πD/4 = 0.785 D.
    assert!((b.length_m / d - 1.0).abs() < 0.06, "{}", b.length_m / d);
    assert!((b.width_dx * DX / d - std::f64::consts::FRAC_PI_4).abs() < 0.06);
}

#[test]
fn sets_below_the_minimum_size_are_ignored() {
    let (x, m, t) = lattice(|p| {
        let q = p / DX;
        let at = |a: f64, b: f64| (q.x - a).abs() < 0.1 && (q.y - b).abs() < 0.1;
        at(10.0, 10.0) || at(11.0, 10.0) || at(50.0, 50.0)
    });
    assert!(cracks_of(&x, &m, &t, &[]).is_empty());
}

/// Two flaws linked by a band between their inner tips coalesce; the band is tensile.
#[test]
fn two_flaws_linked_by_a_band_coalesce() {
    let f0 = Fissure::new(Vector::new(0.020, 0.040), Vector::new(0.040, 0.050)).unwrap();
    let f1 = Fissure::new(Vector::new(0.060, 0.070), Vector::new(0.080, 0.080)).unwrap();
    let link = Fissure::new(f0.b, f1.a).unwrap();
    let (x, m, t) = lattice(|p| link.distance(p) <= 1.0 * DX);
    let report = analysed(&x, &m, &t, &[f0, f1], &record());
    let c = &report.coalescence;
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(
        c[0].between,
        [Feature::Flaw { fissure: 0 }, Feature::Flaw { fissure: 1 }]
    );
    assert_eq!(c[0].bridge, Bridge::Tensile);
    // Both inner tips have the linking crack; its initiation angle from flaw 0's outward
    // direction is the angle between the flaw and the link.
    let tip = &report.tips[1];
    assert_eq!(tip.crack, Some(0), "{:?}", report.tips);
    let expected = (f0.b - f0.a).angle_to(f1.a - f0.b).to_degrees().abs();
    assert!(
        (tip.initiation_angle_deg.unwrap() - expected).abs() < 8.0,
        "{tip:?}"
    );
    // The outer tips grew nothing.
    assert_eq!(report.tips[0].crack, None);
    assert_eq!(report.tips[3].crack, None);
}

/// A wing grown by the peak, then a slanted band added to it after the peak: the tip's far
/// direction at the peak is the wing's (parallel to the load), the one at the end is tilted by
/// the band, and the length when the load first reached 90 % of the peak is the part failed by
/// then.
#[test]
fn the_far_direction_at_the_peak_is_the_grown_wing() {
    let flaw = Fissure::new(Vector::new(0.040, 0.040), Vector::new(0.050, 0.050)).unwrap();
    let wing = |p: Vector| (50.5e-3..=52.0e-3).contains(&p.x) && (50.5e-3..=80.0e-3).contains(&p.y);
    let after = Fissure::new(Vector::new(0.052, 0.080), Vector::new(0.075, 0.103)).unwrap();
    let (x, modes, _) = lattice(|p| wing(p) || after.distance(p) <= 1.0 * DX);
    // The wing's lower half fails at t = 0.5, its upper half by the peak (t = 1), the band after.
    let times: Vec<f64> = x
        .iter()
        .zip(&modes)
        .map(|(&p, m)| match (m.is_failed(), wing(p)) {
            (false, _) => f64::NAN,
            (true, true) if p.y <= 65.0e-3 => 0.5,
            (true, true) => 1.0,
            (true, false) => 2.0,
        })
        .collect();
    let record = loaded(
        &[(0.25, 0.5e6), (0.5, 0.9e6), (1.0, 1.0e6), (2.0, 0.5e6)],
        2,
    );
    let report = analysed(&x, &modes, &times, &[flaw], &record);
    let tip = &report.tips[1];
    println!("{tip:?}");
    let at_peak = tip.far_direction_at_peak_deg.expect("a wing by the peak");
    let at_end = tip.far_direction_deg.expect("a crack at the end");
    assert!(at_peak.abs() < 2.0, "at the peak {at_peak}");
    assert!(at_end > 15.0, "at the end {at_end}");
    let l90 = tip.length_at_90_percent_peak_m.unwrap();
    let lpk = tip.length_at_peak_m.unwrap();
    assert!((lpk - 0.030).abs() < 2.0 * DX, "at the peak {lpk}");
    assert!((l90 - 0.015).abs() < 2.0 * DX, "at 90 % {l90}");
    // The other tip grew nothing.
    assert_eq!(report.tips[0].crack, None);
    assert_eq!(report.tips[0].length_at_90_percent_peak_m, None);
}

/// A wing that runs: 4 mm long at half the peak, 6 mm at 80 %, 27 mm at 85 %, nothing more by
/// 90 %, 37 mm at the peak. The load at which it first reached one flaw length (10 mm) is the
/// 85 % sample's, although the length at 90 % of the peak already holds the run; a wing shorter
/// than a flaw length at the peak has no such load, even when it grows past one after the peak
/// (the load is a rising-branch measure).
#[test]
fn the_load_at_one_flaw_length_is_where_the_wing_ran() {
    let flaw = Fissure::new(Vector::new(0.040, 0.040), Vector::new(0.047_07, 0.047_07)).unwrap();
    let up = |p: Vector| (48.5e-3..=49.5e-3).contains(&p.x) && (47.5e-3..=85.0e-3).contains(&p.y);
    let down = |p: Vector| (38.5e-3..=39.5e-3).contains(&p.x) && (25.0e-3..=39.5e-3).contains(&p.y);
    let (x, modes, _) = lattice(|p| up(p) || down(p));
    let times: Vec<f64> = x
        .iter()
        .zip(&modes)
        .map(|(&p, m)| match (m.is_failed(), p.y) {
            (false, _) => f64::NAN,
            (true, y) if y < 0.035 => 2.0,
            (true, y) if y < 0.040 => 0.5,
            (true, y) if y <= 51.5e-3 => 0.25,
            (true, y) if y <= 53.5e-3 => 0.4,
            (true, y) if y <= 75.5e-3 => 0.5,
            (true, _) => 1.0,
        })
        .collect();
    let record = loaded(
        &[
            (0.25, 0.5e6),
            (0.4, 0.8e6),
            (0.5, 0.85e6),
            (0.75, 0.9e6),
            (1.0, 1.0e6),
            (2.0, 0.5e6),
        ],
        4,
    );
    let report = analysed(&x, &modes, &times, &[flaw], &record);
    let (short, ran) = (&report.tips[0], &report.tips[1]);
    println!("{short:?}\n{ran:?}");
    assert_eq!(ran.load_at_flaw_length, Some(0.85e6));
    assert_eq!(ran.load_at_flaw_length_ratio, Some(0.85));
    let l90 = ran.length_at_90_percent_peak_m.unwrap();
    assert!((l90 - 0.0296).abs() < DX, "at 90 % {l90}");
    assert!(short.crack.is_some(), "{short:?}");
    assert!(short.length_at_peak_m.unwrap() < 0.010, "{short:?}");
    assert!(short.length_at_end_m.unwrap() > 0.012, "{short:?}");
    assert_eq!(short.load_at_flaw_length, None);
    assert_eq!(short.load_at_flaw_length_ratio, None);
}

proptest! {
    #![proptest_config(common::fuzz_config(24))]

    /// Rotating and translating the whole map changes no length or width, and turns the
    /// orientation by the rotation.
    #[test]
    fn measures_are_invariant_under_rotation_and_translation(
        angle in -80.0f64..80.0,
        length in 20.0f64..70.0,
        width in 2.0f64..5.0,
        turn in -3.1f64..3.1,
        shift in (-1.0f64..1.0, -1.0f64..1.0),
    ) {
        let (x, m, t) = lattice(band(angle, length * DX, width * DX));
        let rot = Vector::from_angle(turn);
        let moved: Vec<Vector> = x.iter().map(|&p| rot.rotate(p) + Vector::new(shift.0, shift.1)).collect();
        let a = cracks_of(&x, &m, &t, &[]);
        let b = cracks_of(&moved, &m, &t, &[]);
        prop_assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            prop_assert!((p.length_m - q.length_m).abs() < 1e-9 * p.length_m);
            prop_assert!((p.width_dx - q.width_dx).abs() < 1e-9 * p.width_dx);
            prop_assert_eq!(p.particles, q.particles);
            // The axis turns by −turn from +y (a counter-clockwise turn leans it to −x).
            let mut d = q.orientation_deg - (p.orientation_deg - turn.to_degrees());
            d = (d + 90.0).rem_euclid(180.0) - 90.0;
            prop_assert!(d.abs() < 1e-6, "{} vs {} turned by {}", q.orientation_deg, p.orientation_deg, turn.to_degrees());
        }
    }
}

/// A crack that grows along its length, one column per sample, has a growth history whose
/// lengths rise by Δx per sample and end at the crack's length.
#[test]
fn growth_history_follows_a_growing_crack() {
    let (x, modes, _) =
        lattice(|p| (20e-3..=59.5e-3).contains(&p.x) && (60e-3..=61.5e-3).contains(&p.y));
    // The column at x fails at t = x/Δx − 19 (1, 2, …, 40).
    let times: Vec<f64> = x
        .iter()
        .zip(&modes)
        .map(|(p, m)| {
            if m.is_failed() {
                (p.x / DX).round() - 19.0
            } else {
                f64::NAN
            }
        })
        .collect();
    let samples: Vec<Sample> = (1..=40)
        .map(|k| Sample {
            step: k,
            time: k as f64,
            stress: 1e5 * k as f64,
            ..Sample::default()
        })
        .collect();
    let record = Record {
        samples,
        ..Record::default()
    };
    let report = analysed(&x, &modes, &times, &[], &record);
    assert_eq!(report.cracks.len(), 1);
    let g = &report.growth;
    assert_eq!(g.len(), 40, "one point per sample it grew");
    for (k, p) in g.iter().enumerate() {
        assert_eq!(p.particles, 2 * (k + 1));
        assert_eq!(p.load, 1e5 * (k + 1) as f64);
        if k > 0 {
            assert!(p.length_m > g[k - 1].length_m, "{p:?}");
        }
        // Long against its width of 2Δx: the length is the columns' extent.
        if k >= 9 {
            assert!(
                (p.length_m / ((k + 1) as f64 * DX) - 1.0).abs() < 0.05,
                "{p:?}"
            );
        }
    }
    assert!((g[39].length_m - report.cracks[0].length_m).abs() < 1e-12);
}

/// A flaw deleted as a wide slot (PDSM radius r_d = 2h, as a flaw of fixed aperture has at a
/// finer Δx): its wing starts at the slot's surface, 2.6h from the tip, outside the default
/// zone of 2h, so the default options attach no crack to the tip; with the zone reaching h past
/// the surface (`tip_over_h` = r_d/h + 1, what a scene sets) the tip has its wing: vertical,
/// 30 mm from the tip to its far end. The other tip grew nothing either way.
#[test]
fn a_tip_zone_reaches_past_a_wide_slot() {
    let flaw = Fissure::new(Vector::new(0.040, 0.040), Vector::new(0.050, 0.050)).unwrap();
    let h = 1.2 * DX;
    let r = 2.0 * h;
    let wing = |p: Vector| (50.5e-3..=52.0e-3).contains(&p.x) && (52.5e-3..=80.0e-3).contains(&p.y);
    let (x, modes, times) = lattice(wing);
    // PDSM deleted the slot's particles.
    let keep: Vec<usize> = (0..x.len()).filter(|&i| flaw.distance(x[i]) > r).collect();
    let x: Vec<Vector> = keep.iter().map(|&i| x[i]).collect();
    let modes: Vec<FailureMode> = keep.iter().map(|&i| modes[i]).collect();
    let times: Vec<f64> = keep.iter().map(|&i| times[i]).collect();
    let nearest = x
        .iter()
        .zip(&modes)
        .filter(|(_, m)| m.is_failed())
        .map(|(p, _)| (*p - flaw.b).length())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest > 2.0 * h && nearest < r + h, "{nearest}");
    let map = FailureMap {
        positions: &x,
        modes: &modes,
        times: &times,
        dx: DX,
        h,
    };
    let default = analyse(&map, &[flaw], &record(), &CrackOptions::default(), false);
    assert_eq!(default.tips[1].crack, None);
    let opts = CrackOptions {
        tip_over_h: r / h + 1.0,
        ..CrackOptions::default()
    };
    let wide = analyse(&map, &[flaw], &record(), &opts, false);
    let tip = &wide.tips[1];
    println!("{tip:?}");
    assert!(tip.crack.is_some(), "{tip:?}");
    let length = tip.length_at_end_m.expect("a length");
    assert!((length - 0.030).abs() < 2.0 * DX, "{length}");
    assert!(tip.far_direction_deg.expect("a far direction").abs() < 2.0);
    assert_eq!(wide.tips[0].crack, None);
}

/// The first crack to reach a flaw length is read off its growth, attached to a tip or not: a
/// one-particle-wide wing 5 mm beside a 14.1 mm flaw's upper tip (outside the tip's zone of 2h,
/// so the tip has no crack), failing upwards at 10 particles per unit time from t = 1, reaches
/// 15 particles, 15 mm ≥ 14.1, at t = 2.4 and so is first seen at the sample t = 2.5 (load
/// 2.5 MPa, half the peak's 5 MPa at t = 5). Without fissures, or with a flaw longer than any
/// crack, there is none.
#[test]
fn the_first_crack_at_a_flaw_length_needs_no_tip() {
    let flaw = Fissure::new(Vector::new(0.040, 0.040), Vector::new(0.050, 0.050)).unwrap();
    let on_wing = |p: Vector| (p.x - 0.055).abs() < 0.25 * DX && (0.0495..0.0905).contains(&p.y);
    let (x, modes, at_one) = lattice(on_wing);
    // Failing upwards: the lattice's t = 1 (NaN where intact) plus 0.1 per Δx above y = 50 mm.
    let times: Vec<f64> = x
        .iter()
        .zip(&at_one)
        .map(|(p, &t)| t + (p.y - 0.050) / DX * 0.1)
        .collect();
    let samples: Vec<(f64, f64)> = (2..=10)
        .map(|k| (0.5 * k as f64, 0.5e6 * k as f64))
        .collect();
    let rec = loaded(&samples, samples.len() - 1);
    let report = analysed(&x, &modes, &times, &[flaw], &rec);
    println!("{:?}", report.first_at_flaw_length);
    assert!(report.tips.iter().all(|t| t.crack.is_none()));
    let first = report
        .first_at_flaw_length
        .expect("the wing passed a flaw length");
    assert_eq!(first.crack, report.cracks[0].id);
    assert!((first.flaw_length_m - flaw.length()).abs() < 1e-15);
    assert_eq!((first.time, first.load), (2.5, 2.5e6));
    assert_eq!(first.load_ratio, Some(0.5));
    let g = report
        .growth
        .iter()
        .find(|g| g.time == 2.5)
        .expect("a growth point at t = 2.5");
    assert!(g.length_m >= flaw.length(), "{g:?}");
    let before = report.growth.iter().find(|g| g.time == 2.0).unwrap();
    assert!(before.length_m < flaw.length(), "{before:?}");
    assert_eq!(
        analysed(&x, &modes, &times, &[], &rec).first_at_flaw_length,
        None
    );
    let long = Fissure::new(Vector::new(0.010, 0.010), Vector::new(0.010, 0.060)).unwrap();
    assert_eq!(
        analysed(&x, &modes, &times, &[long], &rec).first_at_flaw_length,
        None
    );
}
