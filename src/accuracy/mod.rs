//! Reference problems with known answers (PHYSICS.md §C), each run with a set of numerical
//! knobs and reported as (value, reference, relative error, wall time): what accuracy costs.
//! `examples/accuracy_cost.rs` sweeps the knobs and writes docs/accuracy-cost.md;
//! the accuracy test (`tests/it/accuracy.rs`) runs the quick sweep against recorded tolerances.
//!
//! | problem | reference | knobs that apply |
//! |---|---|---|
//! | [`p_wave_speed`] (C1): a Gaussian velocity pulse in a confined strip | c_P = √((K + 4G/3)/ρ) | Δx, h/Δx, kernel, correction, Courant |
//! | [`plane_strain_modulus`] (C2): a block between frictionless platens | E' = E/(1 − ν²) | the same |
//! | [`plate_period`] (C3): a clamped plate in its first bending mode, V_f = 0.01 | Euler–Bernoulli T = 2π/ω, ω² = E H² k⁴/(12 ρ (1 − ν²)) | the same |
//! | [`intact_ucs`] (B.2): the intact specimen to its peak | 2c cos φ/(1 − sin φ) | Δx, platen speed, coupling |
//! | [`Hole::run`] (issue 15): a circular hole in a uniform far field, elastic | Kirsch (1898): σ_θθ, σ_rr, σ_rθ | Δx (a/Δx), packing, correction, corrected momentum |
//! | [`brazilian`] (C5): the flattened disc to its peak | σ_t π D/(2 · Hondros factor) | Δx, platen speed, coupling |
//! | [`NotchedBar::run`] (issue 16): a notched bar pulled apart | G_f per unit ligament | Δx, the crack band (G_f, h_b) |
//! | [`first_failures`] (issue 15): specimen (1) on a rotated lattice between platens | the aligned specimen's first failure, none at the contacts | Δx, angle, wall model, correction |

use crate::boundary::{Slip, Wall, WallModel};
use crate::coupling::{Coupling, CouplingKind, PairMask, RowMask, StressDegradation};
use crate::effects::{ArtificialStress, ArtificialViscosity, PrescribedVelocity, Xsph};
use crate::error::Result;
use crate::kernel::Kernel;
use crate::loading::{
    LoadingOptions, Record, axial_stress_strain, least_squares_slope, platens_between,
};
use crate::material::{Elastic, Material};
use crate::math::Vector;
use crate::paper::{Brazilian, Compression};
use crate::simulation::{Simulation, TimeStep};
use crate::specimen::Specimen;
use serde::Serialize;
use std::time::Instant;

mod bar;
mod hole;
pub use bar::{BarOutcome, GRIP, NotchedBar, grips};
pub use contacts::{FirstFailures, Onset, first_failures};
pub use hole::{Hole, HoleOutcome, HolePacking, kirsch_displacement, kirsch_stress};

/// Kernel choice.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
pub enum KernelChoice {
    /// Cubic B-spline.
    CubicSpline,
    /// Wendland C2.
    WendlandC2,
}

/// The numerical knobs of one run.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Knobs {
    /// Particle spacing \[m\].
    pub dx: f64,
    /// h/Δx.
    pub h_over_dx: f64,
    /// Kernel.
    pub kernel: KernelChoice,
    /// Bonet–Lok gradient correction.
    pub correction: bool,
    /// The corrected gradient in the momentum equation too ([`crate::Builder::corrected_momentum`]).
    pub corrected_momentum: bool,
    /// Courant number.
    pub courant: f64,
    /// Platen speed as a multiple of the specimen's default (strength problems).
    pub rate: f64,
    /// Fracture coupling (strength problems).
    pub coupling: CouplingKind,
    /// How the platens and walls appear in the pair sums (problems with walls).
    pub wall_model: WallModel,
    /// Hourglass coefficient α ([`crate::Builder::hourglass_control`]; 0: off).
    pub hourglass: f64,
}

impl Knobs {
    /// The library's defaults at spacing `dx`: cubic spline, h = 1.2 Δx, no correction,
    /// Courant 0.3, the default platen speed, stress degradation.
    pub fn at(dx: f64) -> Self {
        Self {
            dx,
            h_over_dx: 1.2,
            kernel: KernelChoice::CubicSpline,
            correction: false,
            corrected_momentum: false,
            courant: 0.3,
            rate: 1.0,
            coupling: CouplingKind::StressDegradation,
            wall_model: WallModel::Mirror,
            hourglass: 0.0,
        }
    }
}

/// One run's result.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// Measured value (SI units of the reference).
    pub value: f64,
    /// The reference.
    pub reference: f64,
    /// |value/reference − 1|.
    pub error: f64,
    /// Wall-clock seconds of the run (set-up included).
    pub seconds: f64,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Largest kinetic / strain energy up to the peak (the quasi-static check of the strength
    /// problems; `None` for the elastic ones).
    pub kinetic_ratio: Option<f64>,
}

impl Outcome {
    fn new(value: f64, reference: f64, clock: Instant, particles: usize, steps: u64) -> Self {
        Self {
            value,
            reference,
            error: (value / reference - 1.0).abs(),
            seconds: clock.elapsed().as_secs_f64(),
            particles,
            steps,
            kinetic_ratio: None,
        }
    }
    fn with_kinetic_ratio(mut self, rec: &Record) -> Self {
        self.kinetic_ratio = Some(rec.max_kinetic_ratio_to_peak());
        self
    }
}

/// The paper's rock.
fn rock() -> Elastic {
    crate::paper::paper_rock()
}

fn builder<K: Kernel>(
    kernel: K,
    s: Specimen,
    k: &Knobs,
    m: Elastic,
) -> crate::Builder<
    K,
    crate::eos::MieGruneisen,
    crate::failure::NoFailure,
    crate::neighbour::CellList,
    crate::coupling::DefaultCoupling,
    (),
> {
    Simulation::builder(s)
        .kernel(kernel)
        .material(Material::elastic(m))
        .smoothing_ratio(k.h_over_dx)
        .gradient_correction(k.correction)
        .corrected_momentum(k.corrected_momentum)
        .hourglass_control(k.hourglass)
        .time_step(TimeStep::Courant(k.courant))
}

/// Run `f` with the kernel of `k`.
macro_rules! with_kernel {
    ($k:expr, $f:ident($($arg:expr),*)) => {
        match $k.kernel {
            $crate::accuracy::KernelChoice::CubicSpline => {
                $f($crate::kernel::CubicSpline, $($arg),*)
            }
            $crate::accuracy::KernelChoice::WendlandC2 => $f($crate::kernel::WendlandC2, $($arg),*),
        }
    };
}

// After the macro, which it uses.
mod contacts;

/// C1: speed of a Gaussian velocity pulse (σ = 16 mm, 0.1 m/s) along a 0.3 × 0.01 m strip
/// between free-slip walls (plane strain, laterally confined: the P-wave speed), from the
/// peak's travel between 15 and 60 µs.
pub fn p_wave_speed(k: &Knobs) -> Result<Outcome> {
    with_kernel!(k, p_wave_with(k))
}

fn p_wave_with<K: Kernel>(kernel: K, k: &Knobs) -> Result<Outcome> {
    let clock = Instant::now();
    let r = rock();
    let (l, w, x0, sigma) = (0.3, 0.01, 0.08, 16e-3);
    let s = Specimen::rectangle(Vector::ZERO, Vector::new(l, w), k.dx)?
        .with_velocity(|x| Vector::new(0.1 * (-((x.x - x0) / sigma).powi(2)).exp(), 0.0));
    let (lo, hi) = s.bounds();
    let mut sim = builder(kernel, s, k, r)
        .wall(Wall::new(lo, Vector::Y, Slip::Free))
        .wall(Wall::new(hi, -Vector::Y, Slip::Free))
        .build()?;
    let peak = |sim: &Simulation<K, _, _, _, _, ()>| {
        peak_position(sim.positions(), sim.velocities(), x0 + 5e-3, k.dx)
    };
    sim.run_until(15e-6)?;
    let (t1, p1) = (sim.time(), peak(&sim));
    sim.run_until(60e-6)?;
    let (t2, p2) = (sim.time(), peak(&sim));
    let c = (p2 - p1) / (t2 - t1);
    Ok(Outcome::new(
        c,
        r.p_wave_speed(),
        clock,
        sim.len(),
        sim.steps(),
    ))
}

/// x of the right-going velocity peak: row-averaged v_x in bins of Δx, parabola through the
/// largest bin.
fn peak_position(x: &[Vector], v: &[Vector], x_min: f64, dx: f64) -> f64 {
    let nbins = (0.3 / dx).ceil() as usize + 2;
    let mut sum = vec![0.0; nbins];
    let mut cnt = vec![0usize; nbins];
    for (p, u) in x.iter().zip(v) {
        let b = (p.x / dx).floor();
        if p.x > x_min && b >= 0.0 && (b as usize) < nbins {
            sum[b as usize] += u.x;
            cnt[b as usize] += 1;
        }
    }
    let prof: Vec<f64> = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
        .collect();
    let b = (1..nbins - 1)
        .max_by(|&a, &b| prof[a].total_cmp(&prof[b]))
        .unwrap_or(1);
    let (a, m, c) = (prof[b - 1], prof[b], prof[b + 1]);
    let den = a - 2.0 * m + c;
    let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
    (b as f64 + 0.5 + off) * dx
}

/// C2: plane-strain modulus from a 25 × 25 mm block between frictionless platens loaded to
/// 0.04 % strain in 100 P-wave transits (α = 0.2 viscosity), least-squares slope after 20
/// transits.
pub fn plane_strain_modulus(k: &Knobs) -> Result<Outcome> {
    with_kernel!(k, modulus_with(k, 0.0))
}

/// C2 on a square lattice rotated by `angle_deg` about the block's centre and clipped to the
/// block ([`rotated_lattice`]), so the faces against the platens are not lattice rows
/// (issue 15). Each particle's area is its Voronoi cell in the block
/// ([`Specimen::with_voronoi_areas`]: the mass is the block's whatever the angle) and the
/// platens stand on the block's faces y = 0 and y = H ([`platens_between`]), so stress and
/// strain are read on the same 25 × 25 mm as the aligned block's; the reference is still
/// E/(1 − ν²).
pub fn plane_strain_modulus_rotated(k: &Knobs, angle_deg: f64) -> Result<Outcome> {
    with_kernel!(k, modulus_with(k, angle_deg))
}

/// Square-lattice points at spacing `dx`, rotated by `angle_deg` about the centre of the
/// rectangle `[0, w] × [0, h]` (one node on the centre) and kept where their centres lie inside
/// it by at least Δx/2 (as the aligned fill's are).
pub fn rotated_lattice(w: f64, h: f64, dx: f64, angle_deg: f64) -> Vec<Vector> {
    let c = Vector::new(0.5 * w, 0.5 * h);
    let q = crate::math::Matrix::from_angle(angle_deg.to_radians());
    let n = ((w.hypot(h) / dx).ceil() as i64) / 2 + 1;
    let mut out = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let p = c + q * Vector::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            if p.x >= 0.5 * dx - 1e-12
                && p.x <= w - 0.5 * dx + 1e-12
                && p.y >= 0.5 * dx - 1e-12
                && p.y <= h - 0.5 * dx + 1e-12
            {
                out.push(p);
            }
        }
    }
    out
}

fn modulus_with<K: Kernel>(kernel: K, k: &Knobs, angle_deg: f64) -> Result<Outcome> {
    let clock = Instant::now();
    let r = rock();
    let (w, h) = (0.025, 0.025);
    let s = if angle_deg == 0.0 {
        Specimen::rectangle(Vector::ZERO, Vector::new(w, h), k.dx)?
    } else {
        Specimen::from_positions(rotated_lattice(w, h, k.dx, angle_deg), k.dx)?
            .with_voronoi_areas(Vector::ZERO, Vector::new(w, h))?
    };
    let transit = h / r.p_wave_speed();
    let t_load = 100.0 * transit;
    let [b, t] = platens_between(0.0, h, 4e-4 * h / t_load, 10.0 * transit)?;
    let mut sim = builder(kernel, s, k, r)
        .wall(b.with_model(k.wall_model))
        .wall(t.with_model(k.wall_model))
        .effects((ArtificialViscosity::new(0.2, 0.0)?,))
        .build()?;
    let mut pts = Vec::new();
    while sim.time() < t_load {
        sim.run_steps(25)?;
        if sim.time() > 20.0 * transit {
            let (s, e) = axial_stress_strain(sim.walls(), w, h);
            pts.push((e, s));
        }
    }
    let e = least_squares_slope(&pts);
    Ok(Outcome::new(
        e,
        r.plane_strain_modulus(),
        clock,
        sim.len(),
        sim.steps(),
    ))
}

/// C3: a 0.2 × 0.02 m plate (ρ 1000, E 2 MPa, ν 0.3975) clamped over 0.05 m behind x = 0,
/// started in its first bending mode with V_f = 0.01; the period from the first two zero
/// crossings of the tip velocity (T/4 and 3T/4), against Euler–Bernoulli (0.2540 s).
/// Viscosity α = β = 1, artificial stress ε = 0.3, XSPH 0.5 (Gray et al. 2001).
pub fn plate_period(k: &Knobs) -> Result<Outcome> {
    with_kernel!(k, plate_with(k))
}

fn plate_with<K: Kernel>(kernel: K, k: &Knobs) -> Result<Outcome> {
    let clock = Instant::now();
    let m = Elastic::new(1000.0, 2e6, 0.3975)?;
    let (l, hh, clamp) = (0.2, 0.02, 0.05);
    let kl: f64 = 1.875;
    let kk = kl / l;
    let (mm, nn) = (kl.sin() + kl.sinh(), kl.cos() + kl.cosh());
    let q = 2.0 * (kl.cos() * kl.sinh() - kl.sin() * kl.cosh());
    let c0 = m.bulk_sound_speed();
    let vf = 0.01;
    let s = Specimen::rectangle(
        Vector::new(-clamp, -0.5 * hh),
        Vector::new(l + clamp, hh),
        k.dx,
    )?
    .with_velocity(|p| {
        if p.x <= 0.0 {
            return Vector::ZERO;
        }
        let x = kk * p.x;
        let shape = (mm * (x.cos() - x.cosh()) - nn * (x.sin() - x.sinh())) / q;
        Vector::new(0.0, vf * c0 * shape)
    });
    let tip: Vec<usize> = (0..s.len())
        .filter(|&i| s.positions()[i].x > l - k.dx)
        .collect();
    let hold = PrescribedVelocity::new(|_t, p: Vector| (p.x <= 0.0).then_some(Vector::ZERO));
    let mut sim = builder(kernel, s, k, m)
        .domain(Vector::new(-0.1, -0.3), Vector::new(0.4, 0.3))
        .effects((
            ArtificialViscosity::new(1.0, 1.0)?,
            ArtificialStress::new(0.3, 4)?,
            Xsph::new(0.5)?,
            hold,
        ))
        .build()?;
    let omega = (m.youngs_modulus() * hh * hh * kk.powi(4)
        / (12.0 * m.density() * (1.0 - m.poisson_ratio().powi(2))))
    .sqrt();
    let t_ref = 2.0 * std::f64::consts::PI / omega;
    let tip_v = |sim: &Simulation<K, _, _, _, _, _>| {
        tip.iter().map(|&i| sim.velocities()[i].y).sum::<f64>() / tip.len() as f64
    };
    let mut crossings = Vec::new();
    let (mut t_prev, mut v_prev) = (0.0, tip_v(&sim));
    while crossings.len() < 2 && sim.time() < 1.5 * t_ref {
        sim.run_steps(10)?;
        let v = tip_v(&sim);
        if v_prev.signum() != v.signum() && v != 0.0 {
            crossings.push(t_prev + (sim.time() - t_prev) * v_prev / (v_prev - v));
        }
        (t_prev, v_prev) = (sim.time(), v);
    }
    let period = match crossings[..] {
        [a, b] => 2.0 * (b - a),
        _ => f64::NAN,
    };
    Ok(Outcome::new(period, t_ref, clock, sim.len(), sim.steps()))
}

fn strength_run<C: Coupling>(
    coupling: C,
    test: &Compression,
    opts: &LoadingOptions,
    clock: Instant,
) -> Result<Outcome> {
    let (mut sim, _) = test.build_with_coupling(coupling)?;
    let rec = test.run(&mut sim, opts, &mut |_| {})?;
    Ok(Outcome::new(
        rec.peak_sample().stress,
        test.strength.uniaxial_compressive_strength(),
        clock,
        sim.len(),
        sim.steps(),
    )
    .with_kinetic_ratio(&rec))
}

fn brazilian_run<C: Coupling>(
    coupling: C,
    test: &Brazilian,
    opts: &LoadingOptions,
    clock: Instant,
) -> Result<Outcome> {
    let mut sim = test.build_with_coupling(coupling)?;
    let rec = test.run(&mut sim, opts, &mut |_| {})?;
    Ok(Outcome::new(
        rec.peak_sample().stress,
        test.expected_peak_load(),
        clock,
        sim.len(),
        sim.steps(),
    )
    .with_kinetic_ratio(&rec))
}

fn strength_options() -> LoadingOptions {
    LoadingOptions {
        snapshots: false,
        max_strain: 2.5e-3,
        stop_below: 0.8,
        ..LoadingOptions::default()
    }
}

/// B.2: the intact 50 × 100 mm specimen's peak stress against the Mohr–Coulomb UCS 25.52 MPa
/// (cubic spline, h = 1.2 Δx, Courant 0.3 as the specimens use; the knobs that apply are Δx,
/// the platen speed and the coupling).
pub fn intact_ucs(k: &Knobs) -> Result<Outcome> {
    let clock = Instant::now();
    let mut test = Compression::intact(k.dx);
    test.platen_speed *= k.rate;
    let o = strength_options();
    match k.coupling {
        CouplingKind::StressDegradation => strength_run(StressDegradation, &test, &o, clock),
        CouplingKind::PairMask => strength_run(PairMask, &test, &o, clock),
        CouplingKind::RowMask => strength_run(RowMask, &test, &o, clock),
    }
}

/// C5: the Brazilian disc's peak load per thickness against σ_t π D/(2 · Hondros factor)
/// (163.7 kN/m at 2α = 20°).
pub fn brazilian(k: &Knobs) -> Result<Outcome> {
    let clock = Instant::now();
    let mut test = Brazilian::new(k.dx);
    test.platen_speed *= k.rate;
    let o = LoadingOptions {
        max_strain: 3e-3,
        ..strength_options()
    };
    match k.coupling {
        CouplingKind::StressDegradation => brazilian_run(StressDegradation, &test, &o, clock),
        CouplingKind::PairMask => brazilian_run(PairMask, &test, &o, clock),
        CouplingKind::RowMask => brazilian_run(RowMask, &test, &o, clock),
    }
}

/// A reference problem.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
pub enum Problem {
    /// [`p_wave_speed`].
    PWave,
    /// [`plane_strain_modulus`].
    Modulus,
    /// [`plate_period`].
    Plate,
    /// [`intact_ucs`].
    Ucs,
    /// [`brazilian`].
    Brazilian,
}

impl Problem {
    /// Every problem.
    pub const ALL: [Problem; 5] = [
        Problem::PWave,
        Problem::Modulus,
        Problem::Plate,
        Problem::Ucs,
        Problem::Brazilian,
    ];
    /// Run it.
    pub fn run(self, k: &Knobs) -> Result<Outcome> {
        match self {
            Problem::PWave => p_wave_speed(k),
            Problem::Modulus => plane_strain_modulus(k),
            Problem::Plate => plate_period(k),
            Problem::Ucs => intact_ucs(k),
            Problem::Brazilian => brazilian(k),
        }
    }
    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Problem::PWave => "P-wave speed (C1)",
            Problem::Modulus => "plane-strain modulus (C2)",
            Problem::Plate => "plate period (C3)",
            Problem::Ucs => "intact UCS (B.2)",
            Problem::Brazilian => "Brazilian strength (C5)",
        }
    }
    /// A characteristic length for the resolution (H/Δx = this/Δx).
    pub fn length(self) -> f64 {
        match self {
            Problem::PWave => 16e-3,
            Problem::Modulus => 0.025,
            Problem::Plate => 0.02,
            Problem::Ucs => 0.05,
            Problem::Brazilian => 0.05,
        }
    }
}

/// One row of a sweep: which problem and knobs, and the outcome.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Problem.
    pub problem: Problem,
    /// Which knob this row varies (`"resolution"`, `"h/dx"`, …).
    pub varies: &'static str,
    /// The knobs.
    pub knobs: Knobs,
    /// Result.
    pub outcome: Outcome,
}

/// The sweep: per problem, the resolution levels, then one knob at a time from the defaults
/// at the middle resolution. `quick` keeps two resolutions and a few knob values (CI).
pub fn sweep(quick: bool, mut each: impl FnMut(&Row)) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let mut push = |problem: Problem, varies: &'static str, knobs: Knobs| -> Result<()> {
        let outcome = problem.run(&knobs)?;
        let row = Row {
            problem,
            varies,
            knobs,
            outcome,
        };
        each(&row);
        rows.push(row);
        Ok(())
    };
    for p in Problem::ALL {
        let levels: &[f64] = match (p, quick) {
            (Problem::PWave, false) => &[2e-3, 1e-3, 0.5e-3, 0.25e-3],
            (Problem::PWave, true) => &[2e-3, 1e-3],
            (Problem::Modulus, false) => &[2.5e-3, 1.25e-3, 0.625e-3, 0.3125e-3],
            (Problem::Modulus, true) => &[2.5e-3, 1.25e-3],
            (Problem::Plate, false) => &[8e-3, 4e-3, 2e-3, 1e-3],
            (Problem::Plate, true) => &[4e-3],
            (Problem::Ucs, false) => &[5e-3, 2.5e-3, 1.25e-3, 0.625e-3],
            (Problem::Ucs, true) => &[5e-3],
            (Problem::Brazilian, false) => &[4e-3, 2e-3, 1e-3, 0.5e-3],
            (Problem::Brazilian, true) => &[2e-3],
        };
        for &dx in levels {
            push(p, "resolution", Knobs::at(dx))?;
        }
        // The knobs vary at the second level (the plate: at H/Δx 10, its criterion's resolution).
        let mid_index = if p == Problem::Plate && levels.len() > 2 {
            2
        } else {
            levels.len().min(2) - 1
        };
        let mid = Knobs::at(levels[mid_index]);
        match p {
            Problem::PWave | Problem::Modulus | Problem::Plate => {
                let ratios: &[f64] = if quick { &[1.5] } else { &[1.0, 1.5, 2.0] };
                for &r in ratios {
                    push(
                        p,
                        "h/dx",
                        Knobs {
                            h_over_dx: r,
                            ..mid
                        },
                    )?;
                }
                push(
                    p,
                    "kernel",
                    Knobs {
                        kernel: KernelChoice::WendlandC2,
                        h_over_dx: 2.0,
                        ..mid
                    },
                )?;
                push(
                    p,
                    "correction",
                    Knobs {
                        correction: !mid.correction,
                        ..mid
                    },
                )?;
                let courants: &[f64] = if quick { &[0.5] } else { &[0.1, 0.5] };
                for &c in courants {
                    push(p, "courant", Knobs { courant: c, ..mid })?;
                }
            }
            Problem::Ucs | Problem::Brazilian => {
                let rates: &[f64] = if quick { &[2.0] } else { &[0.5, 2.0, 4.0] };
                for &r in rates {
                    push(p, "platen speed", Knobs { rate: r, ..mid })?;
                }
                let couplings: &[CouplingKind] = if quick {
                    &[CouplingKind::PairMask]
                } else {
                    &[CouplingKind::PairMask, CouplingKind::RowMask]
                };
                for &c in couplings {
                    push(p, "coupling", Knobs { coupling: c, ..mid })?;
                }
            }
        }
    }
    Ok(rows)
}

/// Indices of the rows on the Pareto front of (seconds, error): no other row is both faster
/// and more accurate.
pub fn pareto(rows: &[Row]) -> Vec<usize> {
    (0..rows.len())
        .filter(|&i| {
            let a = &rows[i].outcome;
            !rows.iter().any(|r| {
                let b = &r.outcome;
                b.seconds <= a.seconds
                    && b.error <= a.error
                    && (b.seconds < a.seconds || b.error < a.error)
            })
        })
        .collect()
}

/// Observed convergence order between successive resolution levels: log(e₁/e₂)/log(Δx₁/Δx₂).
pub fn orders(rows: &[Row]) -> Vec<f64> {
    rows.windows(2)
        .map(|w| {
            (w[0].outcome.error / w[1].outcome.error).ln() / (w[0].knobs.dx / w[1].knobs.dx).ln()
        })
        .collect()
}
