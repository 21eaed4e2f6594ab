//! The starter scene of every example (`iksph new NAME`, [`Scene::example`]): the library's
//! set-up of each paper specimen, field for field.

use super::Scene;
use super::spec::{
    ConfinementSpec, ContactSpec, CriterionKind, EffectsSpec, EosKind, FailureSpec, FissureSpec,
    GravitySpec, InSituSpec, MaterialSpec, OutputSpec, PackingKind, PdsmSpec, PlatenSpec, Shape,
    Side, SpecimenSpec, StopSpec, TimeSpec, ViscositySpec,
};
use crate::coupling::CouplingKind;
use crate::damage::CrackBand;
use crate::failure::MohrCoulomb;
use crate::fissure::Fissure;
use crate::material::Elastic;
use crate::paper::{Brazilian, Compression, H_OVER_DX, Slope};

/// Round a derived value in degrees to 9 decimals, so that `40°` written by [`example`] reads
/// back as exactly 40.
fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

fn material_of(rock: &Elastic) -> MaterialSpec {
    MaterialSpec {
        density_kg_m3: rock.density(),
        youngs_modulus_pa: rock.youngs_modulus(),
        poisson_ratio: rock.poisson_ratio(),
        eos: EosKind::MieGruneisen,
        gruneisen_gamma: 1.5,
        hugoniot_slope: 1.5,
    }
}

fn failure_of(s: &MohrCoulomb, band: Option<&CrackBand>) -> FailureSpec {
    FailureSpec {
        criterion: CriterionKind::MohrCoulomb,
        cohesion_pa: Some(s.cohesion()),
        friction_angle_deg: Some(deg(s.friction_angle())),
        tensile_strength_pa: Some(s.tensile_strength()),
        coupling: CouplingKind::StressDegradation,
        nonlocal: false,
        band_onset: None,
        nonlocal_radius_m: None,
        shielding: false,
        fracture_energy_j_m2: band.map(CrackBand::fracture_energy),
        band_width_dx: band.map(CrackBand::band_width_over_dx),
        shear_fracture_energy_j_m2: band.and_then(CrackBand::shear_fracture_energy),
        residual_friction: None,
        weibull_modulus: None,
        weibull_reference_area_m2: None,
        weibull_seed: None,
    }
}

fn segment(f: &Fissure) -> FissureSpec {
    FissureSpec {
        from_m: Some([f.a.x, f.a.y]),
        to_m: Some([f.b.x, f.b.y]),
        ..FissureSpec::default()
    }
}

fn base_scene(name: &str, description: &str, specimen: SpecimenSpec) -> Scene {
    Scene {
        name: name.into(),
        description: description.into(),
        rollers: Vec::new(),
        specimen,
        material: material_of(&crate::paper::paper_rock()),
        failure: FailureSpec::default(),
        // The bundled scenes state the paper's r_d = h (scaling with Δx) explicitly.
        pdsm: PdsmSpec {
            radius_over_h: Some(1.0),
            ..PdsmSpec::default()
        },
        fissures: Vec::new(),
        fissure_sets: Vec::new(),
        openings: Vec::new(),
        regions: Vec::new(),
        bodies: Vec::new(),
        platens: None,
        gravity: None,
        confinement: None,
        in_situ: None,
        effects: EffectsSpec::default(),
        time: TimeSpec::default(),
        stop: StopSpec::default(),
        output: OutputSpec::default(),
    }
}

fn rectangle(w: f64, h: f64, dx: f64) -> SpecimenSpec {
    SpecimenSpec {
        shape: Shape::Rectangle,
        width_m: Some(w),
        height_m: Some(h),
        diameter_m: None,
        flat_angle_deg: None,
        vertices_m: None,
        inner_diameter_m: None,
        offset_m: None,
        velocity_m_s: None,
        dx_m: dx,
        h_over_dx: H_OVER_DX,
        packing: PackingKind::Square,
        jitter_fraction: None,
        jitter_seed: None,
    }
}

fn viscosity(v: (f64, f64)) -> Option<ViscositySpec> {
    Some(ViscositySpec {
        alpha: v.0,
        beta: v.1,
    })
}

/// The scene of a compression specimen of the library (the example's set-up, field for field).
fn compression_scene(c: &Compression, description: &str) -> Scene {
    let mut s = base_scene(c.name, description, rectangle(c.width, c.height, c.dx));
    s.material = material_of(&c.rock);
    s.failure = failure_of(&c.strength, c.crack_band.as_ref());
    s.pdsm.radius_over_h = Some(c.pdsm_radius_over_h);
    s.fissures = c.fissures.iter().map(segment).collect();
    s.platens = Some(PlatenSpec {
        speed_m_s: c.platen_speed,
        ramp_s: Some(5.0 * c.transit_time()),
        bottom_y_m: None,
        top_y_m: None,
        wall: Default::default(),
    });
    s.effects.viscosity = viscosity(c.viscosity);
    s.effects.crack_contact = Some(ContactSpec { stiffness: 1.0 });
    s.stop.max_strain = Some(2e-3);
    s.stop.post_peak_fraction = Some(0.6);
    let s3 = c.confining_pressure;
    if s3 > 0.0 {
        s.in_situ = Some(InSituSpec {
            stress_xx_pa: Some(-s3),
            stress_yy_pa: Some(-s3),
            ..InSituSpec::default()
        });
        s.confinement = Some(ConfinementSpec {
            pressure_pa: Some(s3),
            hold_in_situ: false,
            faces: vec![Side::Left, Side::Right],
            ramp_s: None,
        });
        // The peak strain grows with σ1: keep the UCS's margin (2e-3 against 1.47e-3).
        let ratio = c.strength.confined_strength(s3) / c.strength.uniaxial_compressive_strength();
        s.stop.max_strain = Some(2e-3 * ratio);
    }
    s
}

/// The biaxial test of the intact specimen at Δx `dx` and confinement `sigma3` \[Pa\]
/// (`Compression::biaxial`; σ3 = 0: the uniaxial test under the name `biaxial`).
pub(super) fn biaxial(dx: f64, sigma3: f64) -> Scene {
    let c = Compression::biaxial(dx, sigma3);
    let peak = c.strength.confined_strength(sigma3) / 1e6;
    compression_scene(
        &c,
        &format!(
            "Intact 50 x 100 mm specimen in a biaxial test: {} MPa confinement on the sides, starting in its in-situ stress; Mohr-Coulomb peak {peak:.2} MPa.",
            sigma3 / 1e6
        ),
    )
}

/// The starter scene of example `name` at spacing `dx`, its Δx-set geometry rebuilt
/// ([`Scene::example_at`]).
pub(super) fn example_at(name: &str, dx: f64) -> Option<Scene> {
    let mut s = match name {
        "layered_slope" => layered_slope_scene(dx),
        "tunnel_breakout" => tunnel_scene(0.8, 1.0 / dx),
        _ => example(name)?,
    };
    s.specimen.dx_m = dx;
    Some(s)
}

/// The starter scene of example `name`, at the example's default resolution (80 × 160 lattices
/// for the three flawed rectangles: Δx = 0.625, 0.9525 and 1.875 mm).
pub(super) fn example(name: &str) -> Option<Scene> {
    let dx = 0.625e-3;
    Some(match name {
        "single_flaw" => compression_scene(
            &Compression::single_flaw(dx),
            "Paper specimen (1), Fig. 4-5: 50 x 100 mm, one 15 mm flaw at 45 deg, uniaxial compression between frictionless platens.",
        ),
        "two_flaws" => compression_scene(
            &Compression::two_flaws(0.9525e-3),
            "Paper specimen (2), Fig. 6-7: 76.2 x 152.4 mm, two stepped 12.7 mm flaws at 45 deg (Bobet & Einstein geometry).",
        ),
        "flaw_array" => compression_scene(
            &Compression::flaw_array(1.875e-3),
            "Paper specimen (3), Fig. 8-9: 150 x 300 mm, 3 x 5 echelon array of 40 mm flaws at 45 deg.",
        ),
        "intact_ucs" => compression_scene(
            &Compression::intact(dx),
            "Intact 50 x 100 mm specimen: the UCS reference (Mohr-Coulomb 25.52 MPa).",
        ),
        "biaxial" => biaxial(1.25e-3, 5e6),
        "brazilian_disc" => brazilian_scene(),
        "jointed_slope" => slope_scene(),
        "elastic_compression" => elastic_scene(),
        "tunnel_breakout" => tunnel_scene(0.8, 20.0),
        "layered_slope" => layered_slope_scene(0.35),
        "rubber_rings" => rings_scene(),
        _ => return None,
    })
}

fn brazilian_scene() -> Scene {
    let b = Brazilian::new(0.5e-3);
    let mut s = base_scene(
        "brazilian_disc",
        "Brazilian disc (indirect tension): D = 50 mm, flats over a 20 deg loading arc, frictionless platens.",
        SpecimenSpec {
            shape: Shape::Disc,
            width_m: None,
            height_m: None,
            diameter_m: Some(b.diameter),
            flat_angle_deg: Some(deg(b.arc)),
            vertices_m: None,
            inner_diameter_m: None,
            offset_m: None,
            velocity_m_s: None,
            dx_m: b.dx,
            h_over_dx: H_OVER_DX,
            packing: PackingKind::Square,
            jitter_fraction: None,
            jitter_seed: None,
        },
    );
    s.material = material_of(&b.rock);
    s.failure = failure_of(&b.strength, b.crack_band.as_ref());
    s.platens = Some(PlatenSpec {
        speed_m_s: b.platen_speed,
        ramp_s: Some(5.0 * b.transit_time()),
        bottom_y_m: None,
        top_y_m: None,
        wall: Default::default(),
    });
    s.effects.viscosity = viscosity(b.viscosity);
    s.effects.crack_contact = Some(ContactSpec { stiffness: 1.0 });
    s.stop.max_strain = Some(3e-3);
    s.stop.post_peak_fraction = Some(0.6);
    s
}

fn slope_scene() -> Scene {
    slope_scene_at(0.35)
}

/// The jointed slope's scene at spacing `dx` \[m\].
fn slope_scene_at(dx: f64) -> Scene {
    let sl = Slope::new(dx);
    let mut s = base_scene(
        "jointed_slope",
        "Jointed rock slope under gravity overloading (paper Sec. 5.4, our reconstruction): 30 m at 60 deg, joint set J1 dipping 35 deg out of the face.",
        SpecimenSpec {
            shape: Shape::Polygon,
            width_m: None,
            height_m: None,
            diameter_m: None,
            flat_angle_deg: None,
            vertices_m: Some(Slope::outline().iter().map(|p| [p.x, p.y]).collect()),
            inner_diameter_m: None,
            offset_m: None,
            velocity_m_s: None,
            dx_m: sl.dx,
            h_over_dx: H_OVER_DX,
            packing: PackingKind::Square,
            jitter_fraction: None,
            jitter_seed: None,
        },
    );
    s.material = material_of(&sl.rock);
    s.failure = failure_of(&sl.strength, None);
    s.fissures = sl.joints.iter().map(segment).collect();
    s.rollers = vec![Side::Bottom, Side::Left, Side::Right];
    s.gravity = Some(GravitySpec {
        g_m_s2: [0.0, -9.81],
        overload_rate_per_s: Some(sl.overload_rate),
    });
    s.effects.viscosity = viscosity(sl.viscosity);
    s.effects.crack_contact = Some(ContactSpec { stiffness: 1.0 });
    s.stop.max_strain = Some(4.0);
    s.stop.max_measure = Some(3.0 * sl.dx);
    s.output.sample_every_steps = 100;
    s
}

fn elastic_scene() -> Scene {
    let dx = 0.625e-3;
    let rock = crate::paper::paper_rock();
    let (w, h) = (0.025, 0.05);
    let t_load = 100.0 * h / rock.p_wave_speed();
    let mut s = base_scene(
        "elastic_compression",
        "Elastic block between frictionless platens to 0.04 % strain in 100 P-wave transits: the plane-strain modulus (17.34 GPa).",
        rectangle(w, h, dx),
    );
    s.specimen.h_over_dx = 1.2;
    s.platens = Some(PlatenSpec {
        speed_m_s: 4e-4 * h / t_load,
        ramp_s: Some(0.1 * t_load),
        bottom_y_m: None,
        top_y_m: None,
        wall: Default::default(),
    });
    s.effects.viscosity = viscosity((0.2, 0.0));
    s.effects.gradient_correction = true;
    s.time.end_time_s = Some(t_load);
    s.output.sample_every_steps = 25;
    s.output.frame_every_steps = 1000;
    s
}

/// PySPH's colliding rubber rings (Gray, Monaghan & Swift 2001; [`crate::peers::colliding_rings`],
/// field for field): two bodies, the left ring `[specimen]`, the right one `[[bodies]]` (material
/// 1), Δx 0.5 mm, h = 1.5 Δx, the linear EOS, viscosity α = β = 1, artificial stress ε = 0.3,
/// n = 4, XSPH 0.5, to 120 µs. Without the energy equation of the library case (the linear EOS
/// does not read the internal energy).
fn rings_scene() -> Scene {
    use super::spec::{ArtificialStressSpec, BodySpec, XsphSpec};
    let rubber = crate::peers::ring_rubber();
    let (d, d_in, x, v) = (0.08, 0.06, 0.041, 237.9);
    let mut s = base_scene(
        "rubber_rings",
        "Two rubber rings colliding at 0.059 c0 (Gray, Monaghan & Swift 2001; PySPH's solid_mech/rings.py): the tensile-instability stability case, two bodies.",
        SpecimenSpec {
            shape: Shape::Disc,
            width_m: None,
            height_m: None,
            diameter_m: Some(d),
            flat_angle_deg: None,
            vertices_m: None,
            inner_diameter_m: Some(d_in),
            offset_m: Some([-x, 0.0]),
            velocity_m_s: Some([v, 0.0]),
            dx_m: 0.5e-3,
            h_over_dx: 1.5,
            packing: PackingKind::Square,
            jitter_fraction: None,
            jitter_seed: None,
        },
    );
    s.bodies = vec![BodySpec {
        shape: Shape::Disc,
        diameter_m: Some(d),
        inner_diameter_m: Some(d_in),
        offset_m: Some([x, 0.0]),
        velocity_m_s: Some([-v, 0.0]),
        ..BodySpec::default()
    }];
    s.material = material_of(&rubber);
    s.material.eos = EosKind::Linear;
    s.effects.viscosity = viscosity((1.0, 1.0));
    s.effects.artificial_stress = Some(ArtificialStressSpec {
        epsilon: 0.3,
        exponent: 4,
    });
    s.effects.xsph = Some(XsphSpec { epsilon: 0.5 });
    s.time.end_time_s = Some(1.2e-4);
    s.output.frame_every_steps = 500;
    s
}

/// The tunnel breakout at σ_max/σ_c `ratio` and a/Δx `radius_over_dx`
/// ([`crate::tunnel::Breakout::granite`], field for field; the block's lower-left corner at the
/// origin, so the tunnel's centre is at (L, L)).
pub(super) fn tunnel_scene(ratio: f64, radius_over_dx: f64) -> Scene {
    use super::spec::{OpeningShape, OpeningSpec};
    let b = crate::tunnel::Breakout::granite(ratio, radius_over_dx)
        .expect("a positive ratio and resolution");
    let (a, dx) = (b.radius, b.radius / radius_over_dx);
    let l = (b.half_width_over_a * a / dx).ceil() * dx;
    let (sxx, syy) = b.far_field();
    let (t_e, t_r, t_end) = b.schedule();
    let mut s = base_scene(
        "tunnel_breakout",
        &format!(
            "Circular tunnel (a = 1 m) in brittle granite, sigma_max/sigma_c = {ratio}, K0 = {}: the support relaxed over {:.1} ms; Martin et al. (1999) R_f/a = {:.2}.",
            b.k0,
            t_r * 1e3,
            crate::tunnel::martin_depth(ratio)
        ),
        rectangle(2.0 * l, 2.0 * l, dx),
    );
    s.material = material_of(&b.rock);
    s.failure = failure_of(&b.strength, b.crack_band.as_ref());
    s.rollers = vec![Side::Bottom, Side::Left, Side::Right, Side::Top];
    s.in_situ = Some(InSituSpec {
        stress_xx_pa: Some(sxx),
        stress_yy_pa: Some(syy),
        ..InSituSpec::default()
    });
    s.openings = vec![OpeningSpec {
        shape: OpeningShape::Circle,
        centre_m: Some([l, l]),
        radius_m: Some(a),
        semi_axes_m: None,
        angle_deg: None,
        vertices_m: None,
        wall_height_m: None,
        excavate_at_s: Some(t_e),
        relaxation_s: Some(t_r),
    }];
    s.effects.damping_per_s = Some(b.damping());
    s.time.end_time_s = Some(t_end);
    s.output.sample_every_steps = 50;
    s.output.frame_every_steps = 500;
    s
}

/// The jointed slope's geometry, rock and loading with one weak seam instead of the joints
/// ([`crate::paper::WeakSeam::default_for`]), at spacing `dx` \[m\].
pub(super) fn layered_slope_scene(dx: f64) -> Scene {
    use super::spec::RegionSpec;
    let seam = crate::paper::WeakSeam::default_for(dx);
    let rock = crate::paper::paper_rock();
    let mut s = slope_scene_at(dx);
    s.name = "layered_slope".into();
    s.description = format!(
        "The paper slope (30 m at 60 deg) with a weak seam instead of the joints: {:.2} m thick, dipping 45 deg out of the face 5 m above the toe, c 30 kPa, phi 30 deg; limit equilibrium slides the wedge above it at overload {:.2}.",
        seam.thickness,
        seam.critical_overload(rock.density(), 9.81)
    );
    s.fissures.clear();
    s.regions = vec![RegionSpec {
        vertices_m: Some(seam.band().iter().map(|p| [p.x, p.y]).collect()),
        cohesion_pa: Some(seam.strength.cohesion()),
        friction_angle_deg: Some(deg(seam.strength.friction_angle())),
        tensile_strength_pa: Some(seam.strength.tensile_strength()),
        ..RegionSpec::default()
    }];
    s
}
