//! From a parsed [`Scene`] to the parts of a simulation ([`Built`]): every value checked once,
//! by building the library object it configures (its error is prefixed with the scene field),
//! plus the checks only a scene can make (fields required or excluded by others, platens that
//! must touch the specimen, a run that must end). The specimen is built (and PDSM applied) once.

use super::Scene;
use super::checks::{Check, bad, finite, lib, non_negative, point, positive, required, unused};
use super::spec::{CriterionKind, EosKind, MaterialSpec, Shape, Side, SpecimenSpec};
use crate::boundary::Wall;
use crate::coupling::CouplingKind;
use crate::damage::CrackBand;
use crate::effects::{ArtificialStress, ArtificialViscosity, CrackContact, Gravity, Xsph};
use crate::eos::{EosPoint, EquationOfState, Linear, MieGruneisen};
use crate::failure::MohrCoulomb;
use crate::fissure::Fissure;
use crate::loading::{Curve, LoadingOptions};
use crate::material::Elastic;
use crate::math::Vector;
use crate::simulation::{MAX_COURANT, TimeStep};
use crate::specimen::Specimen;
use serde::{Deserialize, Serialize};

/// The equation of state a scene chooses, evaluated by a `match` per particle (an EOS is a
/// per-particle call, so a runtime choice costs one predictable branch; PHYSICS.md A.9).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SceneEos {
    /// Mie–Grüneisen.
    MieGruneisen(MieGruneisen),
    /// Linear.
    Linear(Linear),
}

impl EquationOfState for SceneEos {
    #[inline]
    fn evaluate(&self, rho: f64, e: f64) -> EosPoint {
        match self {
            SceneEos::MieGruneisen(m) => m.evaluate(rho, e),
            SceneEos::Linear(l) => l.evaluate(rho, e),
        }
    }
    fn reference_density(&self) -> f64 {
        match self {
            SceneEos::MieGruneisen(m) => m.reference_density(),
            SceneEos::Linear(l) => l.reference_density(),
        }
    }
}

/// The effects a scene asks for, built and checked (absent: off).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneEffects {
    /// Monaghan artificial viscosity.
    pub viscosity: Option<ArtificialViscosity>,
    /// Artificial stress.
    pub artificial_stress: Option<ArtificialStress>,
    /// XSPH.
    pub xsph: Option<Xsph>,
    /// Compression-only crack contact.
    pub crack_contact: Option<CrackContact>,
    /// Gravity.
    pub gravity: Option<Gravity>,
    /// Velocity damping (dynamic relaxation).
    pub damping: Option<crate::effects::Damping>,
    /// Bonet–Lok kernel gradient correction.
    pub gradient_correction: bool,
    /// The corrected gradient in the momentum equation too.
    pub corrected_momentum: bool,
}

impl SceneEffects {
    /// The signal speed of the initial state's time step: c_P plus the viscosity's share,
    /// `c_P (1 + 1.2 α)` \[m/s\] (PHYSICS.md A.12).
    pub fn signal_speed(&self, rock: &Elastic) -> f64 {
        use crate::effects::Effect;
        let c = rock.p_wave_speed();
        c + self.viscosity.signal_speed(c, 0.0)
    }
}

/// Everything a run needs, checked and built from a scene.
#[derive(Clone, Debug)]
pub struct Built {
    /// The particles after PDSM, in Morton order.
    pub specimen: Specimen,
    /// Particles PDSM removed or flagged.
    pub pdsm_marked: usize,
    /// Every fissure (explicit, then generated).
    pub fissures: Vec<Fissure>,
    /// The crack analytics' settings: a flaw tip's zone reaches h past the flaw's surface
    /// ([`CrackOptions::for_pdsm`](crate::cracks::CrackOptions::for_pdsm): `tip_over_h` =
    /// r_d/h + 1 for a deleted or flagged flaw, 2 for a cut one).
    pub crack_options: crate::cracks::CrackOptions,
    /// Elastic constants.
    pub rock: Elastic,
    /// Equation of state.
    pub eos: SceneEos,
    /// Strength, when failure is on.
    pub strength: Option<MohrCoulomb>,
    /// The materials after the scene's (ids 1, 2, …): each `[[regions]]` entry's, then each
    /// `[[bodies]]` entry's; elastic constants, EOS, strength (their crack bands are in
    /// `crack_bands`).
    pub materials: Vec<(Elastic, SceneEos, Option<MohrCoulomb>)>,
    /// The fracture coupling (used when failure is on).
    pub coupling: CouplingKind,
    /// The criterion sees the kernel-averaged stress.
    pub nonlocal_failure: bool,
    /// Which stress a band's onset σ_0 records under the nonlocal check.
    pub band_onset: crate::damage::BandOnset,
    /// The nonlocal check's fixed averaging radius ℓ \[m\] (`None`: 2h).
    pub nonlocal_radius: Option<f64>,
    /// Three-point crack shielding.
    pub crack_shielding: bool,
    /// Tensile failure softens over these crack bands, one per material (the scene's, then
    /// each region's and each body's; `None`: that material fails at once); empty without any
    /// band.
    pub crack_bands: Vec<Option<CrackBand>>,
    /// Seeded Weibull strengths per particle.
    pub weibull: Option<crate::heterogeneity::Weibull>,
    /// Coulomb friction of failed particles.
    pub friction: Option<crate::damage::ResidualFriction>,
    /// The confining pressure, if any.
    pub confinement: Option<crate::confinement::Confinement>,
    /// The openings excavated during the run (their particles are still in `specimen`).
    pub excavations: Vec<crate::opening::Excavation>,
    /// How many particles of `specimen` those excavations remove.
    pub excavated: usize,
    /// Platens first (bottom, top), then rollers.
    pub walls: Vec<Wall>,
    /// The effects.
    pub effects: SceneEffects,
    /// Smoothing length over spacing.
    pub h_over_dx: f64,
    /// The time-step rule.
    pub time_step: TimeStep,
    /// What the curve measures.
    pub curve: Curve,
    /// Width and height (rectangle; for the axial stress) or diameter (disc) \[m\]; with
    /// several bodies, the extent of their joint bounding box.
    pub size: Vector,
    /// Overload rate λ of the gravity ramp \[1/s\] (0 without).
    pub overload_rate: f64,
    /// The run's stop options.
    pub options: LoadingOptions,
}

/// Check every field and build the specimen, walls and settings, refusing a lattice whose run
/// would need more than 80 % of `memory` bytes.
pub(super) fn build(scene: &Scene, memory: f64) -> Check<Built> {
    check_name(&scene.name)?;
    let (dx, h_over_dx) = discretisation(&scene.specimen)?;
    let (rock, eos) = material(&scene.material)?;
    let strength = strength(scene)?;
    let crack_band = crack_band(scene, &rock, strength.as_ref(), dx)?;
    let weibull = weibull(scene, strength.is_some(), dx)?;
    let friction = friction(scene, strength.is_some())?;
    let (mut specimen, size) = super::shape::shape(scene, dx, memory)?;
    let super::fissures::Seeded {
        fissures,
        marked: pdsm_marked,
        crack_options,
    } = super::fissures::seed(scene, &mut specimen, strength.is_some(), h_over_dx * dx)?;
    if specimen.is_empty() {
        return bad("specimen", "holds no particles after PDSM");
    }
    let mut excavations = Vec::new();
    for (k, o) in scene.openings.iter().enumerate() {
        let field = format!("openings[{k}]");
        let opening = opening(o, &field)?;
        if o.excavate_at_s.is_some() || o.relaxation_s.is_some() {
            let f = |name: &str| format!("{field}.{name}");
            let at = non_negative(&f("excavate_at_s"), o.excavate_at_s.unwrap_or(0.0))?;
            let relax = non_negative(&f("relaxation_s"), o.relaxation_s.unwrap_or(0.0))?;
            let e = crate::opening::Excavation::new(opening, at)
                .and_then(|e| e.with_relaxation(relax))
                .map_err(|e| (field.clone(), e.to_string()))?;
            excavations.push((field, e));
        } else {
            specimen
                .excavate(&opening)
                .map_err(|e| (field.clone(), e.to_string()))?;
        }
    }
    let mut materials = regions(scene, &mut specimen, dx)?;
    for (k, b) in scene.bodies.iter().enumerate() {
        materials.push(overridden(scene, &format!("bodies[{k}]"), &b.into(), dx)?);
    }
    let (materials, own_bands): (Vec<_>, Vec<_>) = materials.into_iter().unzip();
    let crack_bands: Vec<Option<CrackBand>> =
        std::iter::once(crack_band).chain(own_bands).collect();
    let crack_bands = if crack_bands.iter().all(Option::is_none) {
        Vec::new()
    } else {
        crack_bands
    };
    if !scene.failure.nonlocal || crack_bands.is_empty() {
        unused(
            "failure.band_onset",
            &scene.failure.band_onset,
            "without nonlocal = true and a crack band (fracture_energy_j_m2)",
        )?;
    }
    if !scene.failure.nonlocal {
        unused(
            "failure.nonlocal_radius_m",
            &scene.failure.nonlocal_radius_m,
            "without nonlocal = true",
        )?;
    }
    if let Some(l) = scene.failure.nonlocal_radius_m
        && !(l.is_finite() && l > dx)
    {
        return bad(
            "failure.nonlocal_radius_m",
            format!("{l} m: the averaging radius must be finite and larger than dx ({dx} m)"),
        );
    }
    if let Some(l) = scene.failure.nonlocal_radius_m {
        // The weights are allocated when the simulation is built: refuse now a radius whose
        // table would not fit, as the lattice itself is refused (`shape::small_enough`).
        let n = specimen.len() as f64;
        let need =
            super::memory::memory_estimate(n) + crate::simulation::wide_average_bytes(n, l, dx);
        if need > 0.8 * memory {
            return bad(
                "failure.nonlocal_radius_m",
                format!(
                    "{l} m: the averaging weights of {n} particles would need ≈ {:.2} GB with the run, more than 80 % of the {:.2} GB available; use a smaller radius",
                    need / 1e9,
                    memory / 1e9
                ),
            );
        }
    }
    specimen.sort_spatially();
    let (excavations, excavated) = timed_openings(excavations, &specimen)?;
    let walls = walls(scene, &specimen, &rock, dx)?;
    let confinement = confinement(scene)?;
    if let Some(field) = in_situ(scene, &rock, specimen.bounds().1.y)? {
        specimen = specimen.with_in_situ(&field, rock.poisson_ratio());
    }
    let effects = effects(scene, strength.is_some())?;
    let fastest = fastest(&rock, &materials);
    let time_step = time_step(scene, h_over_dx * dx, effects.signal_speed(fastest))?;
    let curve = curve(scene)?;
    let options = options(scene)?;
    Ok(Built {
        specimen,
        pdsm_marked,
        fissures,
        crack_options,
        rock,
        eos,
        strength,
        materials,
        coupling: scene.failure.coupling,
        nonlocal_failure: scene.failure.nonlocal,
        band_onset: scene.failure.band_onset.unwrap_or_default(),
        nonlocal_radius: scene.failure.nonlocal_radius_m,
        crack_shielding: scene.failure.shielding,
        crack_bands,
        weibull,
        friction,
        confinement,
        excavations,
        excavated,
        walls,
        effects,
        h_over_dx,
        time_step,
        curve,
        size,
        overload_rate: scene
            .gravity
            .as_ref()
            .and_then(|g| g.overload_rate_per_s)
            .unwrap_or(0.0),
        options,
    })
}

/// Of the scene's material and the regions' and bodies' `materials`, the one with the largest
/// P-wave speed (the one that sets the time step).
pub(super) fn fastest<'a>(rock: &'a Elastic, materials: &'a [RegionMaterial]) -> &'a Elastic {
    materials.iter().map(|m| &m.0).fold(rock, |a, b| {
        if b.p_wave_speed() > a.p_wave_speed() {
            b
        } else {
            a
        }
    })
}

fn check_name(name: &str) -> Check<()> {
    if name.trim().is_empty()
        || name
            .chars()
            .any(|c| !(c.is_alphanumeric() || "_-.".contains(c)))
    {
        return bad(
            "name",
            format!(
                "must be a non-empty file-name-safe word (letters, digits, _ - .), got {name:?}"
            ),
        );
    }
    Ok(())
}

fn discretisation(sp: &SpecimenSpec) -> Check<(f64, f64)> {
    let dx = positive("specimen.dx_m", sp.dx_m)?;
    let h_over_dx = positive("specimen.h_over_dx", sp.h_over_dx)?;
    if !(1.0..=2.0).contains(&h_over_dx) {
        return bad(
            "specimen.h_over_dx",
            format!("must lie in [1, 2], got {h_over_dx}"),
        );
    }
    Ok((dx, h_over_dx))
}

fn material(m: &MaterialSpec) -> Check<(Elastic, SceneEos)> {
    let rock = Elastic::new(m.density_kg_m3, m.youngs_modulus_pa, m.poisson_ratio)
        .map_err(lib("material"))?;
    let eos = match m.eos {
        EosKind::MieGruneisen => SceneEos::MieGruneisen(
            MieGruneisen::from_elastic(&rock, m.gruneisen_gamma, m.hugoniot_slope)
                .map_err(lib("material"))?,
        ),
        EosKind::Linear => SceneEos::Linear(Linear::from_elastic(&rock)),
    };
    Ok((rock, eos))
}

fn strength(scene: &Scene) -> Check<Option<MohrCoulomb>> {
    strength_of(&scene.failure)
}

fn strength_of(f: &super::spec::FailureSpec) -> Check<Option<MohrCoulomb>> {
    match f.criterion {
        CriterionKind::None => {
            for (field, v) in [
                ("failure.cohesion_pa", f.cohesion_pa),
                ("failure.friction_angle_deg", f.friction_angle_deg),
                ("failure.tensile_strength_pa", f.tensile_strength_pa),
            ] {
                unused(
                    field,
                    &v,
                    "without a failure criterion (criterion = \"none\")",
                )?;
            }
            if f.shielding {
                return bad(
                    "failure.shielding",
                    "needs a failure criterion (criterion = \"none\" has nothing to shield)"
                        .to_string(),
                );
            }
            Ok(None)
        }
        CriterionKind::MohrCoulomb => {
            let why = "for criterion = \"mohr_coulomb\"";
            let c = required("failure.cohesion_pa", f.cohesion_pa, why)?;
            let phi = required("failure.friction_angle_deg", f.friction_angle_deg, why)?;
            let phi = finite("failure.friction_angle_deg", phi)?;
            if !(0.0..90.0).contains(&phi) {
                return bad(
                    "failure.friction_angle_deg",
                    format!("must lie in [0, 90), got {phi}"),
                );
            }
            let t = required("failure.tensile_strength_pa", f.tensile_strength_pa, why)?;
            Ok(Some(
                MohrCoulomb::new(c, phi.to_radians(), t).map_err(lib("failure"))?,
            ))
        }
    }
}

/// The strength heterogeneity of `[failure] weibull_modulus` (`weibull_reference_area_m2`,
/// default Δx²; `weibull_seed`, default 1).
fn weibull(scene: &Scene, failure: bool, dx: f64) -> Check<Option<crate::heterogeneity::Weibull>> {
    let f = &scene.failure;
    let Some(m) = f.weibull_modulus else {
        unused(
            "failure.weibull_reference_area_m2",
            &f.weibull_reference_area_m2,
            "without failure.weibull_modulus",
        )?;
        unused(
            "failure.weibull_seed",
            &f.weibull_seed,
            "without failure.weibull_modulus",
        )?;
        return Ok(None);
    };
    let field = "failure.weibull_modulus";
    if !failure {
        return bad(
            field,
            "needs a failure criterion (criterion = \"mohr_coulomb\")",
        );
    }
    // Weibull::new checks both values; `lib` names their fields (checks::field_of).
    let w = crate::heterogeneity::Weibull::new(
        m,
        f.weibull_reference_area_m2.unwrap_or(dx * dx),
        f.weibull_seed.unwrap_or(1),
    )
    .map_err(lib(field))?;
    Ok(Some(w))
}

/// The residual friction of `[failure] residual_friction` (needs a criterion and the
/// `stress_degradation` coupling).
fn friction(scene: &Scene, failure: bool) -> Check<Option<crate::damage::ResidualFriction>> {
    let f = &scene.failure;
    let Some(mu) = f.residual_friction else {
        return Ok(None);
    };
    let field = "failure.residual_friction";
    if !failure {
        return bad(
            field,
            "needs a failure criterion (criterion = \"mohr_coulomb\")",
        );
    }
    if f.coupling != CouplingKind::StressDegradation {
        return bad(
            field,
            format!(
                "needs coupling = \"stress_degradation\" (a masked pair carries nothing to \
                 rub), got {:?}",
                f.coupling.name()
            ),
        );
    }
    // ResidualFriction::new checks the value; `lib` names its field (checks::field_of).
    Ok(Some(
        crate::damage::ResidualFriction::new(mu).map_err(lib(field))?,
    ))
}

/// The scene material's crack band (`[failure] fracture_energy_j_m2`), if any. The band width
/// and the mode-II energy without a fracture energy anywhere (here, in a region or in a body)
/// are refused.
fn crack_band(
    scene: &Scene,
    rock: &Elastic,
    strength: Option<&MohrCoulomb>,
    dx: f64,
) -> Check<Option<CrackBand>> {
    let f = &scene.failure;
    let Some(g) = f.fracture_energy_j_m2 else {
        if scene
            .regions
            .iter()
            .all(|r| r.fracture_energy_j_m2.is_none())
            && scene
                .bodies
                .iter()
                .all(|b| b.fracture_energy_j_m2.is_none())
        {
            for (field, v) in [
                ("failure.band_width_dx", f.band_width_dx),
                (
                    "failure.shear_fracture_energy_j_m2",
                    f.shear_fracture_energy_j_m2,
                ),
            ] {
                unused(field, &v, "without failure.fracture_energy_j_m2")?;
            }
        }
        return Ok(None);
    };
    let field = "failure.fracture_energy_j_m2";
    band_of(scene, g, field, rock, strength, dx).map(Some)
}

/// The crack band of fracture energy `g` (given at `field`) of a material of constants `rock`
/// and strength `strength`, with the scene's band width and mode-II energy; a band that would
/// snap back is refused at `field` (the value to raise).
fn band_of(
    scene: &Scene,
    g: f64,
    field: &str,
    rock: &Elastic,
    strength: Option<&MohrCoulomb>,
    dx: f64,
) -> Check<CrackBand> {
    let f = &scene.failure;
    let Some(strength) = strength else {
        return bad(
            field,
            "needs a failure criterion (criterion = \"mohr_coulomb\")",
        );
    };
    let band = CrackBand::new(
        positive(field, g)?,
        rock.youngs_modulus(),
        positive(
            "failure.band_width_dx",
            f.band_width_dx
                .unwrap_or(CrackBand::DEFAULT_BAND_WIDTH_OVER_DX),
        )?,
    )
    .map_err(lib(field))?;
    band.check_no_snap_back(strength.tensile_strength(), dx)
        .map_err(|e| (field.to_string(), e.to_string()))?;
    Ok(match f.shear_fracture_energy_j_m2 {
        Some(g2) => band
            .with_shear(
                positive("failure.shear_fracture_energy_j_m2", g2)?,
                rock.shear_modulus(),
            )
            .map_err(lib("failure.shear_fracture_energy_j_m2"))?,
        None => band,
    })
}

/// Platens first (bottom, top), then rollers.
fn walls(scene: &Scene, specimen: &Specimen, rock: &Elastic, dx: f64) -> Check<Vec<Wall>> {
    let (lo, hi) = specimen.bounds();
    let mut walls = Vec::new();
    if let Some(pl) = &scene.platens {
        let speed = pl.speed_m_s;
        let ramp = match pl.ramp_s {
            Some(r) => r,
            None => 5.0 * (hi.y - lo.y) / rock.p_wave_speed(),
        };
        let touch = 0.5 * dx;
        for (field, y, face) in [
            ("platens.bottom_y_m", pl.bottom_y_m, lo.y),
            ("platens.top_y_m", pl.top_y_m, hi.y),
        ] {
            if let Some(y) = y {
                let y = finite(field, y)?;
                if (y - face).abs() > touch {
                    return bad(
                        field,
                        format!(
                            "the platen at y = {y} m does not touch the specimen: its face is at y = {face:.6} m (tolerance Δx/2 = {touch:.3e} m)"
                        ),
                    );
                }
            }
        }
        let [b, t] = crate::loading::platens_between(
            pl.bottom_y_m.unwrap_or(lo.y),
            pl.top_y_m.unwrap_or(hi.y),
            speed,
            ramp,
        )
        .map_err(lib("platens"))?;
        let (b, t) = (b.with_model(pl.wall), t.with_model(pl.wall));
        walls.push(b);
        walls.push(t);
    }
    for (k, side) in scene.rollers.iter().enumerate() {
        let field = format!("rollers[{k}]");
        if scene.rollers[..k].contains(side) {
            return bad(field, format!("{side:?} is listed twice"));
        }
        if scene.platens.is_some() && matches!(side, Side::Bottom | Side::Top) {
            return bad(
                field,
                "the bottom and top faces are held by the platens already",
            );
        }
        walls.push(Wall::roller(*side, lo, hi));
    }
    Ok(walls)
}

/// A region's or body's material: elastic constants, EOS, strength.
type RegionMaterial = (Elastic, SceneEos, Option<MohrCoulomb>);

/// The values of a `[[regions]]` or `[[bodies]]` entry that replace the scene's `[material]`
/// and `[failure]` ones.
struct Overrides {
    density_kg_m3: Option<f64>,
    youngs_modulus_pa: Option<f64>,
    poisson_ratio: Option<f64>,
    cohesion_pa: Option<f64>,
    friction_angle_deg: Option<f64>,
    tensile_strength_pa: Option<f64>,
    fracture_energy_j_m2: Option<f64>,
}

impl From<&super::spec::RegionSpec> for Overrides {
    fn from(r: &super::spec::RegionSpec) -> Self {
        Overrides {
            density_kg_m3: r.density_kg_m3,
            youngs_modulus_pa: r.youngs_modulus_pa,
            poisson_ratio: r.poisson_ratio,
            cohesion_pa: r.cohesion_pa,
            friction_angle_deg: r.friction_angle_deg,
            tensile_strength_pa: r.tensile_strength_pa,
            fracture_energy_j_m2: r.fracture_energy_j_m2,
        }
    }
}

impl From<&super::spec::BodySpec> for Overrides {
    fn from(b: &super::spec::BodySpec) -> Self {
        Overrides {
            density_kg_m3: b.density_kg_m3,
            youngs_modulus_pa: b.youngs_modulus_pa,
            poisson_ratio: b.poisson_ratio,
            cohesion_pa: b.cohesion_pa,
            friction_angle_deg: b.friction_angle_deg,
            tensile_strength_pa: b.tensile_strength_pa,
            fracture_energy_j_m2: b.fracture_energy_j_m2,
        }
    }
}

/// The material and strength of a region or body (`field`, e.g. `regions[0]`): the scene's
/// with `r`'s values, and its crack band (its G_f, or the scene's, with its own E and σ_t).
fn overridden(
    scene: &Scene,
    field: &str,
    r: &Overrides,
    dx: f64,
) -> Check<(RegionMaterial, Option<CrackBand>)> {
    let rename = |(f, m): (String, String)| {
        let f = f
            .replace("material.", &format!("{field}."))
            .replace("failure.", &format!("{field}."));
        (f, m)
    };
    let mut m = scene.material.clone();
    m.density_kg_m3 = r.density_kg_m3.unwrap_or(m.density_kg_m3);
    m.youngs_modulus_pa = r.youngs_modulus_pa.unwrap_or(m.youngs_modulus_pa);
    m.poisson_ratio = r.poisson_ratio.unwrap_or(m.poisson_ratio);
    let (rk, eos) = material(&m).map_err(rename)?;
    let strength = if scene.failure.criterion == CriterionKind::None {
        for (name, v) in [
            ("cohesion_pa", r.cohesion_pa),
            ("friction_angle_deg", r.friction_angle_deg),
            ("tensile_strength_pa", r.tensile_strength_pa),
        ] {
            unused(
                &format!("{field}.{name}"),
                &v,
                "without a failure criterion",
            )?;
        }
        None
    } else {
        let mut f = scene.failure.clone();
        f.cohesion_pa = r.cohesion_pa.or(f.cohesion_pa);
        f.friction_angle_deg = r.friction_angle_deg.or(f.friction_angle_deg);
        f.tensile_strength_pa = r.tensile_strength_pa.or(f.tensile_strength_pa);
        strength_of(&f).map_err(rename)?
    };
    // Its own band (its G_f, or the scene's, with its own E and σ_t).
    let band = match r
        .fracture_energy_j_m2
        .or(scene.failure.fracture_energy_j_m2)
    {
        // A band that would snap back with the region's or body's own E and σ_t is refused at
        // its G_f, the value to give (the message says the smallest that would do).
        Some(g) => {
            let at = format!("{field}.fracture_energy_j_m2");
            Some(band_of(scene, g, &at, &rk, strength.as_ref(), dx)?)
        }
        None => None,
    };
    Ok(((rk, eos, strength), band))
}

/// The `[[regions]]`: each region's material and strength (the scene's with the region's
/// values) and crack band, and the particles inside it given its material id (k + 1; the last
/// region wins).
fn regions(
    scene: &Scene,
    specimen: &mut Specimen,
    dx: f64,
) -> Check<Vec<(RegionMaterial, Option<CrackBand>)>> {
    let mut out = Vec::with_capacity(scene.regions.len());
    if scene.regions.len() >= u16::MAX as usize {
        return bad("regions", format!("at most {} regions", u16::MAX - 1));
    }
    for (k, r) in scene.regions.iter().enumerate() {
        let field = format!("regions[{k}]");
        let material = overridden(scene, &field, &r.into(), dx)?;
        let inside: Box<dyn Fn(Vector) -> bool> = match (&r.vertices_m, r.layer_y_m) {
            (Some(v), None) => {
                let v: Vec<Vector> = v
                    .iter()
                    .map(|p| point(&format!("{field}.vertices_m"), *p))
                    .collect::<Check<_>>()?;
                crate::specimen::check_polygon(&v)
                    .map_err(|e| (format!("{field}.vertices_m"), e.to_string()))?;
                Box::new(move |x| crate::specimen::point_in_polygon(x, &v))
            }
            (None, Some([y0, y1])) => {
                let (y0, y1) = (
                    finite(&format!("{field}.layer_y_m"), y0)?,
                    finite(&format!("{field}.layer_y_m"), y1)?,
                );
                if y1 <= y0 {
                    return bad(
                        format!("{field}.layer_y_m"),
                        format!("the layer [{y0}, {y1}] is empty: give [bottom, top]"),
                    );
                }
                Box::new(move |x: Vector| x.y >= y0 && x.y < y1)
            }
            _ => {
                return bad(
                    field,
                    "give exactly one of vertices_m (a polygon) and layer_y_m (a layer)",
                );
            }
        };
        if specimen.set_material_where((k + 1) as u16, inside) == 0 {
            return bad(field, "holds no particle of the specimen");
        }
        out.push(material);
    }
    Ok(out)
}

/// The openings excavated during the run, each holding at least one particle and all of them
/// leaving some, with the number of particles they remove.
fn timed_openings(
    timed: Vec<(String, crate::opening::Excavation)>,
    specimen: &Specimen,
) -> Check<(Vec<crate::opening::Excavation>, usize)> {
    let x = specimen.positions();
    for (field, e) in &timed {
        if !x.iter().any(|&p| e.opening().contains(p)) {
            return bad(field, "holds no particle of the specimen");
        }
    }
    let removed = x
        .iter()
        .filter(|&&p| timed.iter().any(|(_, e)| e.opening().contains(p)))
        .count();
    if removed == x.len() {
        return bad("openings", "would remove every particle of the specimen");
    }
    Ok((timed.into_iter().map(|(_, e)| e).collect(), removed))
}

/// One `[[openings]]` entry as the library's [`Opening`](crate::opening::Opening): the fields
/// its shape needs, and none of the others.
fn opening(o: &super::spec::OpeningSpec, field: &str) -> Check<crate::opening::Opening> {
    use super::spec::OpeningShape as S;
    use crate::opening::Opening;
    let f = |name: &str| format!("{field}.{name}");
    let why = format!("for shape = \"{}\"", o.shape.name());
    let needs = |name: &str, v: &Option<f64>| -> Check<f64> {
        required(&f(name), *v, &why).and_then(|x| finite(&f(name), x))
    };
    let used: [(&str, bool); 6] = [
        ("centre_m", o.centre_m.is_some()),
        ("radius_m", o.radius_m.is_some()),
        ("semi_axes_m", o.semi_axes_m.is_some()),
        ("angle_deg", o.angle_deg.is_some()),
        ("vertices_m", o.vertices_m.is_some()),
        ("wall_height_m", o.wall_height_m.is_some()),
    ];
    let wanted: &[&str] = match o.shape {
        S::Circle => &["centre_m", "radius_m"],
        S::Ellipse => &["centre_m", "semi_axes_m", "angle_deg"],
        S::Polygon => &["vertices_m"],
        S::Horseshoe => &["centre_m", "radius_m", "wall_height_m"],
    };
    for (name, given) in used {
        if given && !wanted.contains(&name) {
            return bad(f(name), format!("is not used {why}; remove it"));
        }
    }
    let centre =
        || -> Check<Vector> { point(&f("centre_m"), required(&f("centre_m"), o.centre_m, &why)?) };
    let shape = match o.shape {
        S::Circle => Opening::circle(centre()?, needs("radius_m", &o.radius_m)?),
        S::Ellipse => {
            let ab = required(&f("semi_axes_m"), o.semi_axes_m, &why)?;
            let angle = o
                .angle_deg
                .map_or(Ok(0.0), |a| finite(&f("angle_deg"), a))?;
            Opening::ellipse(centre()?, ab[0], ab[1], angle.to_radians())
        }
        S::Polygon => {
            let v: Vec<Vector> = o.vertices_m.as_ref().map_or_else(
                || bad(f("vertices_m"), format!("is required {why}")),
                |v| v.iter().map(|p| point(&f("vertices_m"), *p)).collect(),
            )?;
            Opening::polygon(&v)
        }
        S::Horseshoe => Opening::horseshoe(
            centre()?,
            needs("radius_m", &o.radius_m)?,
            needs("wall_height_m", &o.wall_height_m)?,
        ),
    };
    shape.map_err(|e| (field.to_string(), e.to_string()))
}

/// `[confinement]`: a pressure on faces that no platen or roller holds.
fn confinement(scene: &Scene) -> Check<Option<crate::confinement::Confinement>> {
    let Some(c) = &scene.confinement else {
        return Ok(None);
    };
    let ramp = non_negative("confinement.ramp_s", c.ramp_s.unwrap_or(0.0))?;
    if c.faces.is_empty() {
        return bad("confinement.faces", "name at least one face");
    }
    for (k, face) in c.faces.iter().enumerate() {
        let field = format!("confinement.faces[{k}]");
        if c.faces[..k].contains(face) {
            return bad(field, format!("{} is listed twice", face.name()));
        }
        if scene.rollers.contains(face) {
            return bad(
                field,
                format!("the {} face is held by a roller", face.name()),
            );
        }
        if scene.platens.is_some() && matches!(face, Side::Bottom | Side::Top) {
            return bad(
                field,
                format!("the {} face is held by a platen", face.name()),
            );
        }
    }
    let conf = match (c.pressure_pa, c.hold_in_situ) {
        (Some(p), false) => crate::confinement::Confinement::new(
            non_negative("confinement.pressure_pa", p)?,
            &c.faces,
        ),
        (None, true) => {
            let uniform = scene.in_situ.as_ref().filter(|f| f.k0.is_none());
            let Some(f) = uniform else {
                return bad(
                    "confinement.hold_in_situ",
                    "needs a uniform [in_situ] field (stress_xx_pa, stress_yy_pa, stress_xy_pa)",
                );
            };
            let c0 = |v: Option<f64>| v.unwrap_or(0.0);
            crate::confinement::Confinement::stress(
                c0(f.stress_xx_pa),
                c0(f.stress_yy_pa),
                c0(f.stress_xy_pa),
                &c.faces,
            )
        }
        (Some(_), true) => {
            return bad(
                "confinement.pressure_pa",
                "give either pressure_pa or hold_in_situ = true, not both",
            );
        }
        (None, false) => {
            return bad(
                "confinement.pressure_pa",
                "is required (or hold_in_situ = true)",
            );
        }
    }
    .and_then(|c| c.with_ramp(ramp))
    .map_err(lib("confinement"))?;
    Ok(Some(conf))
}

/// `[in_situ]`: a uniform field, or the lithostatic one of the material under constant gravity.
fn in_situ(scene: &Scene, rock: &Elastic, top: f64) -> Check<Option<crate::in_situ::InSitu>> {
    let Some(f) = &scene.in_situ else {
        return Ok(None);
    };
    let uniform = [f.stress_xx_pa, f.stress_yy_pa, f.stress_xy_pa];
    let Some(k0) = f.k0 else {
        unused(
            "in_situ.surface_y_m",
            &f.surface_y_m,
            "without in_situ.k0 (a uniform field has no surface)",
        )?;
        if uniform.iter().all(Option::is_none) {
            return bad(
                "in_situ",
                "give stress_xx_pa / stress_yy_pa / stress_xy_pa (uniform) or k0 (lithostatic)",
            );
        }
        let mut c = [0.0; 3];
        for (v, (name, x)) in c.iter_mut().zip(
            [
                "in_situ.stress_xx_pa",
                "in_situ.stress_yy_pa",
                "in_situ.stress_xy_pa",
            ]
            .into_iter()
            .zip(uniform),
        ) {
            *v = finite(name, x.unwrap_or(0.0))?;
        }
        return crate::in_situ::InSitu::uniform(c[0], c[1], c[2])
            .map(Some)
            .map_err(lib("in_situ"));
    };
    for (name, x) in [
        ("in_situ.stress_xx_pa", f.stress_xx_pa),
        ("in_situ.stress_yy_pa", f.stress_yy_pa),
        ("in_situ.stress_xy_pa", f.stress_xy_pa),
    ] {
        unused(name, &x, "with in_situ.k0 (a lithostatic field)")?;
    }
    let k0 = non_negative("in_situ.k0", k0)?;
    let g = match &scene.gravity {
        Some(g) if g.overload_rate_per_s.is_none() && g.g_m_s2[0] == 0.0 && g.g_m_s2[1] < 0.0 => {
            -g.g_m_s2[1]
        }
        _ => {
            return bad(
                "in_situ.k0",
                "a lithostatic field needs constant gravity in −y ([gravity] g_m_s2 = [0, −g], no overload_rate_per_s)",
            );
        }
    };
    let surface = match f.surface_y_m {
        Some(y) => finite("in_situ.surface_y_m", y)?,
        None => top,
    };
    crate::in_situ::InSitu::lithostatic(rock.density(), g, surface, k0)
        .map(Some)
        .map_err(lib("in_situ"))
}

fn effects(scene: &Scene, failure: bool) -> Check<SceneEffects> {
    let ef = &scene.effects;
    let viscosity = ef
        .viscosity
        .as_ref()
        .map(|v| ArtificialViscosity::new(v.alpha, v.beta))
        .transpose()
        .map_err(lib("effects.viscosity"))?;
    let artificial_stress = ef
        .artificial_stress
        .as_ref()
        .map(|a| ArtificialStress::new(a.epsilon, a.exponent))
        .transpose()
        .map_err(lib("effects.artificial_stress"))?;
    let xsph = ef
        .xsph
        .as_ref()
        .map(|x| Xsph::new(x.epsilon))
        .transpose()
        .map_err(lib("effects.xsph"))?;
    let crack_contact = ef
        .crack_contact
        .as_ref()
        .map(|c| CrackContact::new(c.stiffness))
        .transpose()
        .map_err(lib("effects.crack_contact"))?;
    if crack_contact.is_some() && !failure {
        return bad(
            "effects.crack_contact",
            "needs a failure criterion (failure.criterion = \"mohr_coulomb\"): without failed particles it never acts",
        );
    }
    let gravity = match &scene.gravity {
        None => None,
        Some(g) => {
            let v = point("gravity.g_m_s2", g.g_m_s2)?;
            Some(
                match g.overload_rate_per_s {
                    Some(rate) => Gravity::ramped(v, rate),
                    None => Gravity::new(v),
                }
                .map_err(lib("gravity"))?,
            )
        }
    };
    let damping = match ef.damping_per_s {
        None => None,
        Some(g) => Some(
            crate::effects::Damping::new(positive("effects.damping_per_s", g)?)
                .map_err(lib("effects.damping_per_s"))?,
        ),
    };
    Ok(SceneEffects {
        viscosity,
        artificial_stress,
        xsph,
        crack_contact,
        gravity,
        damping,
        gradient_correction: ef.gradient_correction,
        corrected_momentum: ef.corrected_momentum,
    })
}

/// The time-step rule; a fixed step is checked against the stability limit of the initial
/// state, `h / signal` (the builder's check).
fn time_step(scene: &Scene, h: f64, signal: f64) -> Check<TimeStep> {
    let tm = &scene.time;
    let stable = h / signal;
    if let Some(t) = tm.end_time_s {
        positive("time.end_time_s", t)?;
    }
    if tm.max_steps == 0 {
        return bad("time.max_steps", "must be at least 1");
    }
    Ok(match (tm.courant, tm.step_s) {
        (Some(_), Some(_)) => {
            return bad(
                "time.step_s",
                "give either time.courant or time.step_s, not both",
            );
        }
        (Some(c), None) => {
            let c = positive("time.courant", c)?;
            if c > MAX_COURANT {
                return bad(
                    "time.courant",
                    format!("must be at most {MAX_COURANT} (stability), got {c}"),
                );
            }
            TimeStep::Courant(c)
        }
        (None, Some(dt)) => {
            let dt = positive("time.step_s", dt)?;
            if dt > MAX_COURANT * stable {
                return bad(
                    "time.step_s",
                    format!(
                        "{dt:e} s is above the stability limit {:.4e} s (Courant {:.3} > {MAX_COURANT}; h = {h:.3e} m, signal speed c_P + viscosity {signal:.1} m/s)",
                        MAX_COURANT * stable,
                        dt / stable,
                    ),
                );
            }
            TimeStep::Fixed(dt)
        }
        (None, None) => TimeStep::Courant(0.3),
    })
}

/// The curve: as given, else chosen from the loading.
fn curve(scene: &Scene) -> Check<Curve> {
    let curve = match scene.output.curve {
        Some(c) => c,
        None => match (scene.specimen.shape, &scene.platens, &scene.gravity) {
            (Shape::Disc, Some(_), _) => Curve::LoadPerThickness,
            (_, Some(_), _) => Curve::AxialStress,
            (_, None, Some(g)) if g.overload_rate_per_s.is_some() => Curve::OverloadDisplacement,
            _ => Curve::TimeDisplacement,
        },
    };
    if matches!(curve, Curve::AxialStress | Curve::LoadPerThickness) && scene.platens.is_none() {
        return bad(
            "output.curve",
            format!("{curve:?} needs [platens] to measure the load"),
        );
    }
    if curve == Curve::OverloadDisplacement
        && scene
            .gravity
            .as_ref()
            .and_then(|g| g.overload_rate_per_s)
            .is_none()
    {
        return bad(
            "output.curve",
            "overload_displacement needs gravity.overload_rate_per_s",
        );
    }
    Ok(curve)
}

/// Sampling and stop options from `[output]`, `[stop]` and `[time]`.
fn options(scene: &Scene) -> Check<LoadingOptions> {
    let (st, out, tm) = (&scene.stop, &scene.output, &scene.time);
    if out.sample_every_steps == 0 {
        return bad("output.sample_every_steps", "must be at least 1");
    }
    if out.frame_every_steps % out.sample_every_steps != 0 {
        return bad(
            "output.frame_every_steps",
            format!(
                "must be a multiple of output.sample_every_steps = {}, got {}",
                out.sample_every_steps, out.frame_every_steps
            ),
        );
    }
    non_negative(
        "output.checkpoint_every_minutes",
        out.checkpoint_every_minutes,
    )?;
    let options = LoadingOptions {
        sample_every: out.sample_every_steps,
        max_strain: match st.max_strain {
            Some(v) => positive("stop.max_strain", v)?,
            None => f64::INFINITY,
        },
        stop_below: match st.post_peak_fraction {
            Some(v) => {
                let v = non_negative("stop.post_peak_fraction", v)?;
                if v >= 1.0 {
                    return bad(
                        "stop.post_peak_fraction",
                        format!("must lie in [0, 1), got {v}"),
                    );
                }
                v
            }
            None => 0.0,
        },
        max_stress: match st.max_measure {
            Some(v) => positive("stop.max_measure", v)?,
            None => f64::INFINITY,
        },
        snapshots: out.png,
        max_steps: tm.max_steps,
        max_time: tm.end_time_s.unwrap_or(f64::INFINITY),
    };
    if options.max_strain.is_infinite()
        && options.max_stress.is_infinite()
        && options.max_time.is_infinite()
        && st.post_peak_fraction.is_none()
        && tm.max_steps == super::spec::default_max_steps()
    {
        return bad(
            "stop",
            "the run has no end: give stop.max_strain, stop.post_peak_fraction, stop.max_measure, time.end_time_s or time.max_steps",
        );
    }
    Ok(options)
}
