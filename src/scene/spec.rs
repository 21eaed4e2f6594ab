//! The scene file's tables as serde types (TOML). Every field carries its unit in its name;
//! unknown fields are rejected. `docs/scenes.md` documents each field.

use crate::coupling::CouplingKind;
use crate::loading::Curve;
use crate::specimen::Packing;
use serde::{Deserialize, Serialize};

/// A scene as read from TOML. See the module docs and `docs/scenes.md`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name used in titles and file names.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Faces of the specimen's bounding box held by frictionless rollers (fixed mirror walls).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rollers: Vec<Side>,
    /// Geometry and discretisation.
    pub specimen: SpecimenSpec,
    /// Elastic constants and equation of state.
    pub material: MaterialSpec,
    /// Failure criterion and fracture coupling (default: none, elastic).
    #[serde(default)]
    pub failure: FailureSpec,
    /// PDSM settings for the fissures.
    #[serde(default)]
    pub pdsm: PdsmSpec,
    /// Explicit fissures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fissures: Vec<FissureSpec>,
    /// Generated sets of parallel fissures.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fissure_sets: Vec<FissureSetSpec>,
    /// Openings cut out before the run (issue 17; [`crate::opening`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub openings: Vec<OpeningSpec>,
    /// Regions of other materials or strengths (issue 17): region k is material k + 1; a
    /// particle in several takes the last.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionSpec>,
    /// Further bodies beside `[specimen]` (issue 17), on its spacing and packing: body k is
    /// material `regions.len() + k + 1`, the scene's material with the body's values replaced.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
    /// Two frictionless rigid platens on the bottom and top faces, closing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platens: Option<PlatenSpec>,
    /// Gravity, optionally ramped from zero as an overload factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravitySpec>,
    /// A confining pressure on named faces (issue 17; [`crate::confinement`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub confinement: Option<ConfinementSpec>,
    /// The initial (in-situ) stress (issue 17; [`crate::in_situ`]); absent: stress-free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_situ: Option<InSituSpec>,
    /// Optional numerics; absent means off.
    #[serde(default)]
    pub effects: EffectsSpec,
    /// Time step and time limits.
    #[serde(default)]
    pub time: TimeSpec,
    /// Stop conditions.
    #[serde(default)]
    pub stop: StopSpec,
    /// Output schedule.
    #[serde(default)]
    pub output: OutputSpec,
}

/// A face of the specimen's bounding box (`"bottom"`, `"top"`, `"left"`, `"right"`).
pub use crate::confinement::Face as Side;

/// Specimen shapes.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `width_m` × `height_m`, lower-left corner at the origin (or at `offset_m`).
    #[default]
    Rectangle,
    /// Disc of `diameter_m` centred at the origin (or at `offset_m`), optionally with two flats
    /// (`flat_angle_deg`, the loading arc 2α of a Brazilian test) or a concentric hole
    /// (`inner_diameter_m`: a ring).
    Disc,
    /// Polygon `vertices_m` (counter-clockwise or clockwise).
    Polygon,
}

/// `[specimen]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenSpec {
    /// `rectangle`, `disc` or `polygon`.
    pub shape: Shape,
    /// Rectangle width \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Rectangle height \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Disc diameter \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Disc: the diameter of a concentric hole \[m\] (a ring); absent: a full disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Disc loading arc 2α \[°\] (flats at y = ±R cos α); 0 = no flats.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flat_angle_deg: Option<f64>,
    /// Polygon vertices \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices_m: Option<Vec<[f64; 2]>>,
    /// Where the shape is placed \[m\]: the rectangle's lower-left corner, the disc's centre,
    /// a shift of the polygon's vertices (default \[0, 0\]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<[f64; 2]>,
    /// Initial velocity of every particle \[m/s\] (default at rest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<[f64; 2]>,
    /// Particle spacing Δx \[m\].
    pub dx_m: f64,
    /// Smoothing length over spacing, h/Δx ∈ \[1, 2\] (default 1.2).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
    /// `square` (default), `hexagonal`, `jittered` or `relaxed` (`specimen::Packing`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub packing: PackingKind,
    /// Largest jitter offset over Δx, in \[0, 0.5\] (`packing = "jittered"` or `"relaxed"` only;
    /// default 0.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter_fraction: Option<f64>,
    /// Seed of the jitter (`packing = "jittered"` or `"relaxed"` only; default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter_seed: Option<u64>,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// `[specimen] packing`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PackingKind {
    /// The square lattice.
    #[default]
    Square,
    /// The hexagonal lattice of the same area per particle.
    Hexagonal,
    /// The square lattice with seeded random offsets.
    Jittered,
    /// The jittered lattice relaxed to a vanishing kernel-gradient sum inside
    /// (`specimen::Packing::Relaxed`, with the scene's h/Δx).
    Relaxed,
}

impl PackingKind {
    /// Every packing, in the order of the docs.
    pub const ALL: [PackingKind; 4] = [
        PackingKind::Square,
        PackingKind::Hexagonal,
        PackingKind::Jittered,
        PackingKind::Relaxed,
    ];

    /// The scene-file name (`square`, `hexagonal`, `jittered`, `relaxed`).
    pub fn name(self) -> &'static str {
        match self {
            PackingKind::Square => "square",
            PackingKind::Hexagonal => "hexagonal",
            PackingKind::Jittered => "jittered",
            PackingKind::Relaxed => "relaxed",
        }
    }

    /// The library's packing of this kind. `fraction` (the largest offset over Δx) and `seed`
    /// are the jitter's and `h_over_dx` the relaxation's smoothing length over Δx; each is
    /// used only by the kinds that have it (they are checked where the packing fills a
    /// region, `Specimen::filled`).
    pub fn packing(self, fraction: f64, seed: u64, h_over_dx: f64) -> Packing {
        match self {
            PackingKind::Square => Packing::Square,
            PackingKind::Hexagonal => Packing::Hexagonal,
            PackingKind::Jittered => Packing::Jittered { fraction, seed },
            PackingKind::Relaxed => Packing::Relaxed {
                fraction,
                seed,
                h_over_dx,
            },
        }
    }

    /// Whether the kind takes the jitter's fraction and seed.
    pub fn is_jittered(self) -> bool {
        matches!(self, PackingKind::Jittered | PackingKind::Relaxed)
    }
}

impl std::str::FromStr for PackingKind {
    type Err = String;
    /// The scene-file names.
    fn from_str(s: &str) -> Result<Self, String> {
        PackingKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!("{s:?} is not a packing: square, hexagonal, jittered or relaxed")
            })
    }
}

fn default_h_over_dx() -> f64 {
    1.2
}

/// Equation of state.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EosKind {
    /// Mie–Grüneisen with C0 = √(K/ρ0) (PHYSICS.md A.9).
    #[default]
    MieGruneisen,
    /// Linear p = K (ρ/ρ0 − 1).
    Linear,
}

/// `[material]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Density ρ0 \[kg/m³\].
    pub density_kg_m3: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν ∈ (−1, 0.5).
    pub poisson_ratio: f64,
    /// `mie_gruneisen` (default) or `linear`.
    #[serde(default)]
    pub eos: EosKind,
    /// Grüneisen Γ of the Mie–Grüneisen EOS (default 1.5).
    #[serde(default = "default_mg")]
    pub gruneisen_gamma: f64,
    /// Hugoniot slope s of the Mie–Grüneisen EOS (default 1.5).
    #[serde(default = "default_mg")]
    pub hugoniot_slope: f64,
}

fn default_mg() -> f64 {
    1.5
}

/// Failure criterion.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CriterionKind {
    /// Elastic: nothing fails (no failure arrays, no mask).
    #[default]
    None,
    /// Mohr–Coulomb with tension cut-off.
    MohrCoulomb,
}

/// `[failure]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureSpec {
    /// `none` (default) or `mohr_coulomb`.
    #[serde(default)]
    pub criterion: CriterionKind,
    /// Cohesion c \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion_pa: Option<f64>,
    /// Friction angle φ \[°\], in \[0, 90).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<f64>,
    /// Tensile strength σ_t \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength_pa: Option<f64>,
    /// `stress_degradation` (default), `pair_mask` or `row_mask` ([`crate::coupling`]).
    #[serde(default)]
    pub coupling: CouplingKind,
    /// Check the criterion on the kernel-averaged stress (`Builder::nonlocal_failure`; default
    /// off).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub nonlocal: bool,
    /// Which stress a softening particle records as its band onset σ_0 under the nonlocal
    /// check: `own` (default) or `checked` (`Builder::band_onset`,
    /// [`crate::damage::BandOnset`]; only with `nonlocal = true` and a crack band).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_onset: Option<crate::damage::BandOnset>,
    /// The nonlocal check's averaging radius ℓ in metres, fixed whatever Δx
    /// (`Builder::nonlocal_radius`; default: the kernel's support 2h; only with
    /// `nonlocal = true`; > Δx).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlocal_radius_m: Option<f64>,
    /// Three-point crack shielding: a failed particle between two particles cuts the tension
    /// and shear of their pair (`Builder::crack_shielding`, [`crate::shielding`]; default off;
    /// needs a criterion).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shielding: bool,
    /// Coulomb friction coefficient μ_r of failed particles: in compression they keep a
    /// deviatoric stress up to √J2 = μ_r p (`Builder::residual_friction`,
    /// [`crate::damage::ResidualFriction`]; needs a criterion and `coupling =
    /// "stress_degradation"`); absent: failed particles carry no shear.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_friction: Option<f64>,
    /// Fracture energy G_f \[J/m²\]: tensile failure softens over a crack band
    /// (`Builder::crack_band`, [`crate::damage`]); absent: tensile failure is instantaneous.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fracture_energy_j_m2: Option<f64>,
    /// Crack-band width h_b / Δx (default 2, `CrackBand::DEFAULT_BAND_WIDTH_OVER_DX`; only with
    /// `fracture_energy_j_m2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_width_dx: Option<f64>,
    /// Mode-II fracture energy G_II \[J/m²\]: shear failure softens over the band too
    /// (`CrackBand::with_shear`; only with `fracture_energy_j_m2`); absent: shear failure is
    /// instantaneous.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_fracture_energy_j_m2: Option<f64>,
    /// Weibull modulus m of a seeded strength per particle (`Builder::strength_heterogeneity`,
    /// [`crate::heterogeneity`]); absent: every particle has the material's strengths.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weibull_modulus: Option<f64>,
    /// Reference area A_0 \[m²\] whose median strengths the material's are (default: Δx², the
    /// scene's own particle area; fix it across a resolution study; only with
    /// `weibull_modulus`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weibull_reference_area_m2: Option<f64>,
    /// Seed of the strengths (default 1; only with `weibull_modulus`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weibull_seed: Option<u64>,
}

/// What PDSM does to the particles near a fissure.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PdsmActionKind {
    /// Delete them (an open flaw).
    #[default]
    Delete,
    /// Flag them as pre-existing failures (needs a failure criterion).
    Flag,
    /// Cut the bonds across the fissure (needs a failure criterion).
    Cut,
}

/// `[pdsm]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdsmSpec {
    /// Search radius r_d over h (the paper: 1, the default when neither this nor `radius_m` is
    /// given). It scales with Δx, and so does the aperture 2 r_d of a deleted flaw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_over_h: Option<f64>,
    /// Search radius r_d in metres, fixed whatever Δx (instead of `radius_over_h`): a deleted
    /// flaw then keeps its aperture 2 r_d under refinement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// `delete` (default), `flag` or `cut`.
    #[serde(default)]
    pub action: PdsmActionKind,
}

impl Default for PdsmSpec {
    fn default() -> Self {
        Self {
            radius_over_h: None,
            radius_m: None,
            action: PdsmActionKind::Delete,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// `[[fissures]]`: either `centre_m` + `length_m` + `angle_deg`, or `from_m` + `to_m`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FissureSpec {
    /// Centre \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_m: Option<[f64; 2]>,
    /// Length \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Angle from the x axis, counter-clockwise \[°\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// One end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_m: Option<[f64; 2]>,
    /// The other end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_m: Option<[f64; 2]>,
}

/// `[[fissure_sets]]`: parallel trace lines `spacing_m` apart (normal distance) at `angle_deg`;
/// along each line, fissures of `trace_length_m` cover the fraction `persistence` of the line
/// (gaps of `trace_length_m (1 − p)/p`), each line shifted by a random offset from `seed`. Only
/// fissures that lie wholly inside the region (default: the specimen's bounding box shrunk by
/// Δx) are kept.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FissureSetSpec {
    /// Orientation from the x axis \[°\].
    pub angle_deg: f64,
    /// Length of each fissure \[m\].
    pub trace_length_m: f64,
    /// Normal spacing between trace lines \[m\].
    pub spacing_m: f64,
    /// Fraction of each trace line that is fissure, in (0, 1\].
    pub persistence: f64,
    /// Random seed of the offsets.
    #[serde(default)]
    pub seed: u64,
    /// Lower-left corner of the region \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region_min_m: Option<[f64; 2]>,
    /// Upper-right corner of the region \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region_max_m: Option<[f64; 2]>,
}

/// `[[regions]]`: a polygon (`vertices_m`) or a horizontal layer (`layer_y_m`) whose particles
/// take the `[material]` and `[failure]` values with the ones given here replaced.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// The region as a polygon \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices_m: Option<Vec<[f64; 2]>>,
    /// The region as the layer y0 ≤ y < y1 \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer_y_m: Option<[f64; 2]>,
    /// ρ0 \[kg/m³\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// E \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    /// ν.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// c \[Pa\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion_pa: Option<f64>,
    /// φ \[°\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<f64>,
    /// σ_t \[Pa\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength_pa: Option<f64>,
    /// G_f of the region's crack band \[J/m²\] (with a failure criterion; the scene's
    /// `[failure] band_width_dx` and mode-II energy). Absent: the scene's
    /// `fracture_energy_j_m2`, if any, with the region's own E and σ_t.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fracture_energy_j_m2: Option<f64>,
}

/// `[[bodies]]`: a further body of the scene, a shape with the fields of `[specimen]`'s
/// (placed by `offset_m`, moving at `velocity_m_s`), filled on `[specimen]`'s spacing and
/// packing, whose particles take the `[material]` and `[failure]` values with the ones given
/// here replaced. Bodies must not overlap.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// `rectangle`, `disc` or `polygon`.
    pub shape: Shape,
    /// Rectangle width \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Rectangle height \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Disc diameter \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Disc: the diameter of a concentric hole \[m\] (a ring).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Disc loading arc 2α \[°\]; 0 = no flats.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flat_angle_deg: Option<f64>,
    /// Polygon vertices \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices_m: Option<Vec<[f64; 2]>>,
    /// Where the shape is placed \[m\] (as `[specimen] offset_m`; default \[0, 0\]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<[f64; 2]>,
    /// Initial velocity \[m/s\] (default at rest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<[f64; 2]>,
    /// ρ0 \[kg/m³\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// E \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    /// ν.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// c \[Pa\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion_pa: Option<f64>,
    /// φ \[°\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<f64>,
    /// σ_t \[Pa\] (with a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength_pa: Option<f64>,
    /// G_f of the body's crack band \[J/m²\] (as a region's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fracture_energy_j_m2: Option<f64>,
}

/// `[[openings]] shape`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OpeningShape {
    /// `centre_m`, `radius_m`.
    Circle,
    /// `centre_m`, `semi_axes_m` = \[a, b\], `angle_deg` of the a axis (default 0).
    Ellipse,
    /// `vertices_m`.
    Polygon,
    /// The arched tunnel profile: `centre_m` (of the crown's arch, on the springline),
    /// `radius_m`, `wall_height_m` (side walls below the springline).
    Horseshoe,
}

impl OpeningShape {
    /// The shape's name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            OpeningShape::Circle => "circle",
            OpeningShape::Ellipse => "ellipse",
            OpeningShape::Polygon => "polygon",
            OpeningShape::Horseshoe => "horseshoe",
        }
    }
}

/// `[[openings]]`: a region whose particles are removed before the run, or excavated during it
/// (`excavate_at_s`, `relaxation_s`: [`crate::opening::Excavation`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpeningSpec {
    /// `circle`, `ellipse`, `polygon` or `horseshoe`.
    pub shape: OpeningShape,
    /// Centre \[m\] (circle, ellipse, horseshoe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_m: Option<[f64; 2]>,
    /// Radius \[m\] (circle; horseshoe: the crown's arch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Semi-axes a, b \[m\] (ellipse).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_axes_m: Option<[f64; 2]>,
    /// Direction of the a axis from +x \[°\] (ellipse; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Vertices \[m\] (polygon).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices_m: Option<Vec<[f64; 2]>>,
    /// Side walls below the springline \[m\] (horseshoe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_height_m: Option<f64>,
    /// Excavation time \[s\]: until then the opening's support holds the wall in its initial
    /// stress (absent, with no `relaxation_s`: cut before the run, no support).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub excavate_at_s: Option<f64>,
    /// Relaxation time \[s\]: the support falls linearly to zero over it from the excavation
    /// time (absent or 0: at once).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relaxation_s: Option<f64>,
}

/// `[platens]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatenSpec {
    /// Closing speed of the two platens together \[m/s\].
    pub speed_m_s: f64,
    /// Velocity ramp \[s\] (default: 5 P-wave transit times of the height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_s: Option<f64>,
    /// Initial y of the bottom platen \[m\] (default: the specimen's bottom face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bottom_y_m: Option<f64>,
    /// Initial y of the top platen \[m\] (default: the specimen's top face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_y_m: Option<f64>,
    /// How the platens appear in the pair sums: `"mirror"` (default; exact on faces that are
    /// lattice rows) or `"dummy"` (a fixed dummy lattice behind each platen; any face).
    #[serde(default, skip_serializing_if = "is_default")]
    pub wall: crate::boundary::WallModel,
}

/// `[gravity]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    /// Gravity vector \[m/s²\].
    pub g_m_s2: [f64; 2],
    /// Overload rate λ \[1/s\]: gravity ramps from zero, overload factor F_o = λ t. Absent:
    /// constant gravity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overload_rate_per_s: Option<f64>,
}

/// `[confinement]`: a pressure on named faces that follows the deforming surface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfinementSpec {
    /// Pressure σ3 ≥ 0 \[Pa\] (compression-positive); or `hold_in_situ`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_pa: Option<f64>,
    /// Instead of a pressure, the traction of the uniform `[in_situ]` stress on each face
    /// (what holds an anisotropic field, K0 ≠ 1).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub hold_in_situ: bool,
    /// Faces of the specimen's bounding box it acts on (not those held by platens or rollers).
    pub faces: Vec<Side>,
    /// Linear ramp from 0 \[s\] (default 0: the full pressure from the start, for a specimen
    /// that starts in its `[in_situ]` stress).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_s: Option<f64>,
}

/// `[in_situ]`: either a uniform field (`stress_xx_pa`, `stress_yy_pa`, `stress_xy_pa`; absent
/// components 0) or the lithostatic field of the material's weight under the scene's constant
/// `[gravity]` (`k0`, optional `surface_y_m`). Tension-positive; σ_zz = ν(σ_xx + σ_yy).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InSituSpec {
    /// Uniform σ_xx \[Pa\] (compression negative).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_xx_pa: Option<f64>,
    /// Uniform σ_yy \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_yy_pa: Option<f64>,
    /// Uniform σ_xy \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_xy_pa: Option<f64>,
    /// Lithostatic: σ_xx = K0 σ_yy, σ_yy = −ρ g (y_s − y).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k0: Option<f64>,
    /// Lithostatic: the ground surface y_s \[m\] (default: the specimen's top face).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_y_m: Option<f64>,
}

/// `[effects]`; an absent table means the effect is off.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectsSpec {
    /// Monaghan artificial viscosity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<ViscositySpec>,
    /// Monaghan/Gray artificial stress against the tensile instability.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_stress: Option<ArtificialStressSpec>,
    /// XSPH velocity smoothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xsph: Option<XsphSpec>,
    /// Compression-only contact across failed or cut pairs (needs a failure criterion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack_contact: Option<ContactSpec>,
    /// Bonet–Lok kernel gradient correction of L and dρ/dt (default off).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub gradient_correction: bool,
    /// The corrected gradient in the momentum equation too (implies the gradient correction;
    /// default off; `Builder::corrected_momentum`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub corrected_momentum: bool,
    /// Velocity damping γ \[1/s\], `a −= γ v` (dynamic relaxation to a static state; default
    /// off; [`crate::effects::Damping`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_per_s: Option<f64>,
}

/// Viscosity coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// Linear coefficient α.
    pub alpha: f64,
    /// Quadratic coefficient β.
    pub beta: f64,
}

/// Artificial stress settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressSpec {
    /// ε (default 0.3).
    #[serde(default = "default_as_eps")]
    pub epsilon: f64,
    /// Exponent n (default 4).
    #[serde(default = "default_as_n")]
    pub exponent: i32,
}

fn default_as_eps() -> f64 {
    0.3
}
fn default_as_n() -> i32 {
    4
}

/// XSPH settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct XsphSpec {
    /// ε_X (default 0.5).
    #[serde(default = "default_xsph")]
    pub epsilon: f64,
}

fn default_xsph() -> f64 {
    0.5
}

/// Crack-contact settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Relative stiffness κ (default 1).
    #[serde(default = "one")]
    pub stiffness: f64,
}

/// `[time]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Courant number of the adaptive step, (0, 0.5\] (default 0.3; exclusive with `step_s`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub courant: Option<f64>,
    /// Fixed time step \[s\] (checked against the stability limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_s: Option<f64>,
    /// End time \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time_s: Option<f64>,
    /// Step limit (default 10 000 000).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

impl Default for TimeSpec {
    fn default() -> Self {
        Self {
            courant: None,
            step_s: None,
            end_time_s: None,
            max_steps: default_max_steps(),
        }
    }
}

pub(super) fn default_max_steps() -> u64 {
    10_000_000
}

/// `[stop]`: the run stops at the first condition met (or at the time and step limits).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Stop once the curve's x (strain, closure/D, overload factor, or time) reaches this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_strain: Option<f64>,
    /// Stop once, after the peak, the curve's y has fallen below this fraction of the peak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_peak_fraction: Option<f64>,
    /// Stop once the curve's y (stress, load, or displacement) reaches this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_measure: Option<f64>,
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Steps between samples of the curve and the history (default 50).
    #[serde(default = "default_sample")]
    pub sample_every_steps: u64,
    /// Steps between VTK/PNG frames, a multiple of `sample_every_steps` (default 1000; 0 = none).
    #[serde(default = "default_frames")]
    pub frame_every_steps: u64,
    /// Write the ParaView series (default true).
    #[serde(default = "yes")]
    pub vtk: bool,
    /// Write PNG pictures (default true).
    #[serde(default = "yes")]
    pub png: bool,
    /// What the curve measures (default: chosen from the loading).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<Curve>,
    /// Write `checkpoint.bin` at the first sample after this many steps since the last one
    /// (default 0: by wall time only). `iksph run --resume DIR` continues from it.
    #[serde(default)]
    pub checkpoint_every_steps: u64,
    /// Write `checkpoint.bin` at the first sample after this many minutes of wall time since
    /// the last one (default 10; 0: by steps only). Checkpoints never change the results.
    #[serde(default = "default_checkpoint_minutes")]
    pub checkpoint_every_minutes: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            sample_every_steps: default_sample(),
            frame_every_steps: default_frames(),
            vtk: true,
            png: true,
            curve: None,
            checkpoint_every_steps: 0,
            checkpoint_every_minutes: default_checkpoint_minutes(),
        }
    }
}

fn default_checkpoint_minutes() -> f64 {
    10.0
}
fn default_sample() -> u64 {
    50
}
fn default_frames() -> u64 {
    1000
}
fn yes() -> bool {
    true
}
