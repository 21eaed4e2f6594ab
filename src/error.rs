//! Typed errors. Every variant names the offending field or quantity and carries its value, so a
//! caller (or the CLI) can say exactly what was wrong without parsing a message.

/// Errors returned by set-up (builders, constructors) and by the per-step numerical-health check.
///
/// After [`Builder::build`](crate::Builder::build) has succeeded, the only errors `step()` can
/// return are the health-check variants [`Error::NonFinite`] and [`Error::ParticleEscaped`], and
/// [`Error::Clumping`] when the clumping monitor is on (the particle state at the start of the
/// failing step is lost, everything written before is unaffected).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A crack band ([`crate::damage::CrackBand`]) whose softening would snap back at the
    /// particle scale: G_f must exceed σ_t² h_b / (2E).
    #[error(
        "invalid parameter `fracture_energy` = {fracture_energy} J/m²: the crack band would snap back; G_f must exceed σ_t² h_b / (2E) = {minimum:.3e} J/m² at h_b = {band_width:.3e} m"
    )]
    CrackBandSnapBack {
        /// The rejected G_f \[J/m²\].
        fracture_energy: f64,
        /// The least G_f that softens \[J/m²\].
        minimum: f64,
        /// The band width h_b \[m\].
        band_width: f64,
    },
    /// A scalar parameter is outside its admissible range (or NaN).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter as it appears in the API (e.g. `poisson_ratio`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Which range it must lie in.
        reason: &'static str,
    },
    /// A vector-valued input (position, velocity, stress component …) is not finite.
    #[error("non-finite input `{name}` at index {index}")]
    NonFiniteInput {
        /// Name of the input field.
        name: &'static str,
        /// Particle or item index.
        index: usize,
    },
    /// The specimen holds no particles.
    #[error("the specimen holds no particles")]
    EmptySpecimen,
    /// No material was given, or a particle refers to a material that does not exist.
    #[error(
        "particle {particle} uses material {material}, but only {count} material(s) are defined"
    )]
    UnknownMaterial {
        /// Particle index.
        particle: usize,
        /// The material id it refers to.
        material: u16,
        /// Number of materials given to the builder.
        count: usize,
    },
    /// A fixed time step is above the stability (CFL) limit of the initial state.
    #[error(
        "time step {dt} s exceeds the stability limit {limit} s (Courant number {courant} > {max_courant})"
    )]
    TimeStepTooLarge {
        /// Requested time step \[s\].
        dt: f64,
        /// Largest stable time step for the initial state \[s\].
        limit: f64,
        /// Courant number of the requested step.
        courant: f64,
        /// Largest accepted Courant number.
        max_courant: f64,
    },
    /// A wall is given a zero or non-finite normal.
    #[error("wall {wall}: normal must be a finite non-zero vector")]
    InvalidWall {
        /// Index of the wall in the list given to the builder.
        wall: usize,
    },
    /// A fissure lies entirely outside the specimen.
    #[error("fissure {fissure} lies outside the specimen (no particle within the search radius)")]
    FissureOutsideSpecimen {
        /// Index of the fissure in the list given to PDSM.
        fissure: usize,
    },
    /// Particles were flagged as failed, but the fracture coupling neither masks nor degrades,
    /// so they would have no effect.
    #[error(
        "{count} pre-existing fissure particle(s) need a coupling that masks or degrades (e.g. StressDegradation)"
    )]
    FractureNeedsCoupling {
        /// Number of flagged particles.
        count: usize,
    },
    /// Numerical-health check: a quantity became non-finite during a step.
    #[error("non-finite {quantity} at particle {particle} in step {step}")]
    NonFinite {
        /// Which field (`position`, `velocity`, `density`, `deviatoric_stress`, `energy`).
        quantity: &'static str,
        /// First particle (lowest index) where it happened.
        particle: usize,
        /// Step number (0-based) in which it happened.
        step: u64,
    },
    /// Numerical-health check: a particle left the simulation domain (a runaway particle).
    #[error("particle {particle} left the domain at ({x}, {y}) m in step {step}")]
    ParticleEscaped {
        /// First particle (lowest index) outside the domain.
        particle: usize,
        /// Its x coordinate \[m\].
        x: f64,
        /// Its y coordinate \[m\].
        y: f64,
        /// Step number (0-based).
        step: u64,
    },
    /// Two particles sit at (nearly) the same position in the input: closer than 10⁻⁶ Δx, where
    /// the pair has no kernel gradient and can never separate.
    #[error("particles {i} and {j} coincide (distance {distance} m)")]
    CoincidentParticles {
        /// Lower index.
        i: usize,
        /// Higher index.
        j: usize,
        /// Their distance \[m\].
        distance: f64,
    },
    /// The clumping monitor ([`Builder::clumping_limit`](crate::Builder::clumping_limit)): two
    /// particles came closer than the limit, the signature of the tensile instability.
    #[error(
        "particles {i} and {j} clumped to {distance} m (below the limit {limit} m) in step {step}"
    )]
    Clumping {
        /// Lower index.
        i: usize,
        /// Higher index.
        j: usize,
        /// Their distance \[m\].
        distance: f64,
        /// The limit \[m\].
        limit: f64,
        /// Step number (0-based).
        step: u64,
    },
    /// A lattice fill would visit more lattice points than a simulation can index (the
    /// neighbour list stores `u32` indices): the extent is too large for the spacing.
    #[error(
        "`{name}`: a lattice of {points:.3e} points at this spacing exceeds the limit of {limit:.3e}; use a larger spacing or a smaller extent"
    )]
    LatticeTooLarge {
        /// The extent being filled (`rectangle`, `ring`, `polygon`).
        name: &'static str,
        /// Lattice points the fill would visit.
        points: f64,
        /// The most a fill may visit.
        limit: f64,
    },
    /// A polygon outline encloses no area (collinear or repeated vertices).
    #[error("the polygon encloses no area ({area:.3e} m²): its vertices are collinear or repeated")]
    DegeneratePolygon {
        /// Its area (shoelace formula) \[m²\].
        area: f64,
    },
    /// Two edges of a polygon outline cross or touch (a bow-tie, a loop): the outline is not a
    /// simple polygon.
    #[error(
        "the polygon is not simple: edge {}–{} meets edge {}–{} (vertex indices)",
        edges[0][0], edges[0][1], edges[1][0], edges[1][1]
    )]
    SelfIntersectingPolygon {
        /// The two edges, each as its two vertex indices.
        edges: [[usize; 2]; 2],
    },
    /// The allocator refused memory for set-up data (rather than aborting the process).
    #[error("out of memory: {what} needs {bytes:.3e} B")]
    OutOfMemory {
        /// What was being allocated.
        what: &'static str,
        /// Bytes requested.
        bytes: f64,
    },
}

impl Error {
    /// The same error with `step` filled in (the health check knows no step count).
    pub(crate) fn in_step(self, step: u64) -> Self {
        match self {
            Error::NonFinite {
                quantity, particle, ..
            } => Error::NonFinite {
                quantity,
                particle,
                step,
            },
            Error::ParticleEscaped { particle, x, y, .. } => Error::ParticleEscaped {
                particle,
                x,
                y,
                step,
            },
            e => e,
        }
    }
}

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Check that every one of `values` (the components of one tensor, say) is finite; the error
/// names `name` and the first value that is not.
pub(crate) fn finite_all(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Error::InvalidParameter {
            name,
            value,
            reason: "stress components must be finite",
        }),
        None => Ok(()),
    }
}

/// Check that `value` is finite and ≥ 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// Check that `value` is finite and lies in the closed range `[lo, hi]`.
pub(crate) fn in_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    reason: &'static str,
) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}
