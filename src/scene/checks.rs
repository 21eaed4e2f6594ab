//! The checks every scene module shares: `Err((field, message))` results, the value checks,
//! and the map from a library parameter to its scene field.

use crate::math::Vector;

/// `Err((field, message))`.
pub(super) type Check<T> = std::result::Result<T, (String, String)>;

pub(super) fn bad<T>(field: impl Into<String>, message: impl Into<String>) -> Check<T> {
    Err((field.into(), message.into()))
}

pub(super) fn positive(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bad(
            field,
            format!("must be a positive finite number, got {}", fmt(v)),
        )
    }
}

pub(super) fn non_negative(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        bad(
            field,
            format!("must be zero or positive and finite, got {}", fmt(v)),
        )
    }
}

pub(super) fn finite(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bad(field, format!("must be finite, got {}", fmt(v)))
    }
}

pub(super) fn point(field: &str, p: [f64; 2]) -> Check<Vector> {
    finite(field, p[0])?;
    finite(field, p[1])?;
    Ok(Vector::new(p[0], p[1]))
}

pub(super) fn required<T: Copy>(field: &str, v: Option<T>, why: &str) -> Check<T> {
    v.map_or_else(|| bad(field, format!("is required {why}")), Ok)
}

pub(super) fn unused<T>(field: &str, v: &Option<T>, why: &str) -> Check<()> {
    if v.is_some() {
        bad(field, format!("is not used {why}; remove it"))
    } else {
        Ok(())
    }
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else {
        v.to_string()
    }
}

/// The scene field a library parameter comes from, by the name its
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) carries.
fn field_of(name: &str) -> Option<&'static str> {
    Some(match name {
        "density" => "material.density_kg_m3",
        "youngs_modulus" => "material.youngs_modulus_pa",
        "poisson_ratio" => "material.poisson_ratio",
        "gruneisen" => "material.gruneisen_gamma",
        "hugoniot_slope" => "material.hugoniot_slope",
        "cohesion" => "failure.cohesion_pa",
        "friction_angle" => "failure.friction_angle_deg",
        "tensile_strength" => "failure.tensile_strength_pa",
        "fracture_energy" => "failure.fracture_energy_j_m2",
        "band_width_over_dx" => "failure.band_width_dx",
        "shear_fracture_energy" => "failure.shear_fracture_energy_j_m2",
        "weibull_modulus" => "failure.weibull_modulus",
        "weibull_reference_area" => "failure.weibull_reference_area_m2",
        "residual_friction" => "failure.residual_friction",
        "viscosity_alpha" => "effects.viscosity.alpha",
        "viscosity_beta" => "effects.viscosity.beta",
        "artificial_stress_epsilon" => "effects.artificial_stress.epsilon",
        "artificial_stress_exponent" => "effects.artificial_stress.exponent",
        "xsph_epsilon" => "effects.xsph.epsilon",
        "contact_stiffness" => "effects.crack_contact.stiffness",
        "overload_rate" => "gravity.overload_rate_per_s",
        "gravity" => "gravity.g_m_s2",
        "platen_speed" => "platens.speed_m_s",
        "ramp_time" => "platens.ramp_s",
        "platen_gap" => "platens.top_y_m",
        "pressure_pa" => "confinement.pressure_pa",
        "time_step" => "time.step_s",
        "courant" => "time.courant",
        _ => return None,
    })
}

/// A library error as a scene error: the field of its parameter ([`field_of`]), else
/// `default`.
pub(super) fn lib(default: &str) -> impl Fn(crate::Error) -> (String, String) + '_ {
    move |e| {
        let field = match &e {
            crate::Error::InvalidParameter { name, .. } => field_of(name).unwrap_or(default),
            crate::Error::NonFiniteInput { name, .. } => field_of(name).unwrap_or(default),
            crate::Error::TimeStepTooLarge { .. } => "time.step_s",
            crate::Error::CrackBandSnapBack { .. } => "failure.fracture_energy_j_m2",
            crate::Error::DegeneratePolygon { .. }
            | crate::Error::SelfIntersectingPolygon { .. } => "specimen.vertices_m",
            _ => default,
        };
        (field.to_string(), e.to_string())
    }
}
