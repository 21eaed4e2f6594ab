//! [`Builder`]: the type-changing builder of a [`Simulation`]; every check happens in
//! [`Builder::build`].

use super::{Derived, Fracture, MAX_COURANT, Rates, Simulation, State, TimeStep};
use crate::boundary::Wall;
use crate::coupling::{Coupling, DefaultCoupling};
use crate::damage::CrackBand;
use crate::effects::Effect;
use crate::eos::{EquationOfState, MieGruneisen};
use crate::error::{Error, Result, in_range};
use crate::failure::{FailureCriterion, NoFailure};
use crate::fissure::Fissure;
use crate::kernel::{CubicSpline, Kernel};
use crate::material::Material;
use crate::math::{Matrix, Stress, Vector};
use crate::neighbour::{CellList, NeighbourList, NeighbourSearch};
use crate::specimen::Specimen;

/// Builder of a [`Simulation`]. Each plug-in setter changes one type parameter; all validation
/// happens in [`Builder::build`].
#[must_use]
pub struct Builder<K, E, F, N, C, X> {
    specimen: Specimen,
    kernel: K,
    search: N,
    coupling: C,
    effects: X,
    materials: Vec<Material<E, F>>,
    options: Options,
}

/// The builder's plain settings (everything but the plug-ins).
#[derive(Clone, Debug)]
struct Options {
    h_over_dx: f64,
    time_step: TimeStep,
    walls: Vec<Wall>,
    correction: bool,
    corrected_momentum: bool,
    nonlocal_failure: bool,
    band_onset: crate::damage::BandOnset,
    nonlocal_radius: Option<f64>,
    crack_shielding: bool,
    crack_bands: Bands,
    friction: Option<crate::damage::ResidualFriction>,
    weibull: Option<crate::heterogeneity::Weibull>,
    domain: Option<(Vector, Vector)>,
    skin_over_h: f64,
    clump: Option<f64>,
    hourglass: f64,
    confinement: Option<crate::confinement::Confinement>,
    excavations: Vec<crate::opening::Excavation>,
}

/// The crack bands a builder was given ([`Builder::crack_band`], [`Builder::crack_bands`]).
#[derive(Clone, Debug)]
enum Bands {
    None,
    All(CrackBand),
    PerMaterial(Vec<Option<CrackBand>>),
}

impl Bands {
    /// One entry per material; empty when no material has a band.
    fn per_material(self, materials: usize) -> Result<Vec<Option<CrackBand>>> {
        let bands = match self {
            Bands::None => Vec::new(),
            Bands::All(b) => vec![Some(b); materials],
            Bands::PerMaterial(v) if v.len() != materials => {
                return Err(Error::InvalidParameter {
                    name: "crack_bands",
                    value: v.len() as f64,
                    reason: "needs one entry (a band or None) per material",
                });
            }
            Bands::PerMaterial(v) => v,
        };
        Ok(if bands.iter().all(Option::is_none) {
            Vec::new()
        } else {
            bands
        })
    }
}

impl Simulation {
    /// Start building a simulation of `specimen`. The builder starts from the type defaults of
    /// [`Simulation`]: the cubic spline, Mie–Grüneisen (type only: give a [`Material`]), no
    /// failure, the cell list, the default coupling ([`DefaultCoupling`]) and no effects.
    pub fn builder(
        specimen: Specimen,
    ) -> Builder<CubicSpline, MieGruneisen, NoFailure, CellList, DefaultCoupling, ()> {
        Builder {
            specimen,
            kernel: CubicSpline,
            search: CellList::default(),
            coupling: DefaultCoupling::default(),
            effects: (),
            materials: Vec::new(),
            options: Options {
                h_over_dx: 1.2,
                time_step: TimeStep::default(),
                walls: Vec::new(),
                correction: false,
                corrected_momentum: false,
                nonlocal_failure: false,
                band_onset: crate::damage::BandOnset::Own,
                nonlocal_radius: None,
                crack_shielding: false,
                crack_bands: Bands::None,
                friction: None,
                weibull: None,
                domain: None,
                skin_over_h: 0.1,
                clump: None,
                hourglass: 0.0,
                confinement: None,
                excavations: Vec::new(),
            },
        }
    }
}

/// The builder with one part replaced by a value of another type: `retype!(self, field,
/// [the other fields])` (a type-changing struct update, which stable Rust lacks).
macro_rules! retype {
    ($b:ident, $field:ident, [$($keep:ident),*]) => {{
        let Builder { $($keep,)* .. } = $b;
        Builder { $field, $($keep),* }
    }};
}

impl<K, E, F, N, C, X> Builder<K, E, F, N, C, X> {
    /// Use another smoothing kernel.
    pub fn kernel<K2: Kernel>(self, kernel: K2) -> Builder<K2, E, F, N, C, X> {
        retype!(
            self,
            kernel,
            [specimen, search, coupling, effects, materials, options]
        )
    }
    /// Use another neighbour search.
    pub fn search<N2: NeighbourSearch>(self, search: N2) -> Builder<K, E, F, N2, C, X> {
        retype!(
            self,
            search,
            [specimen, kernel, coupling, effects, materials, options]
        )
    }
    /// Use another fracture coupling (default [`DefaultCoupling`]; see [`crate::coupling`]).
    pub fn coupling<C2: Coupling>(self, coupling: C2) -> Builder<K, E, F, N, C2, X> {
        retype!(
            self,
            coupling,
            [specimen, kernel, search, effects, materials, options]
        )
    }
    /// Set the optional effects (a tuple, e.g. `(ArtificialViscosity::new(1.0, 1.0)?, Gravity::new(g)?)`).
    pub fn effects<X2: Effect>(self, effects: X2) -> Builder<K, E, F, N, C, X2> {
        retype!(
            self,
            effects,
            [specimen, kernel, search, coupling, materials, options]
        )
    }
    /// Use a single material (id 0) for every particle.
    pub fn material<E2: EquationOfState, F2: FailureCriterion>(
        self,
        material: Material<E2, F2>,
    ) -> Builder<K, E2, F2, N, C, X> {
        self.materials(vec![material])
    }
    /// Materials indexed by the specimen's material ids.
    pub fn materials<E2: EquationOfState, F2: FailureCriterion>(
        self,
        materials: Vec<Material<E2, F2>>,
    ) -> Builder<K, E2, F2, N, C, X> {
        retype!(
            self,
            materials,
            [specimen, kernel, search, coupling, effects, options]
        )
    }
    /// Smoothing length as a multiple of the particle spacing, `h = ratio · Δx`, in \[1, 2\]
    /// (default 1.2).
    pub fn smoothing_ratio(mut self, ratio: f64) -> Self {
        self.options.h_over_dx = ratio;
        self
    }
    /// Time-step rule (default `Courant(0.3)`).
    pub fn time_step(mut self, time_step: TimeStep) -> Self {
        self.options.time_step = time_step;
        self
    }
    /// Add a wall or platen (mirror ghosts or a dummy lattice: [`Wall::with_model`]).
    pub fn wall(mut self, wall: Wall) -> Self {
        self.options.walls.push(wall);
        self
    }
    /// A confining pressure on named faces of the specimen's bounding box (issue 17,
    /// [`crate::confinement`]): a follower load `p` on the outer particles of each face, normal
    /// to the current surface. A face with fewer than two particles is refused at build
    /// ([`Error::InvalidParameter`] naming `faces`). Off by default; off, it costs one branch
    /// per step.
    pub fn confinement(mut self, confinement: crate::confinement::Confinement) -> Self {
        self.options.confinement = Some(confinement);
        self
    }
    /// Excavate an opening during the run (issue 17, [`crate::opening`]): at build its particles
    /// are removed and replaced by the support they gave the wall, which is released at the
    /// excavation time, at once or over the relaxation time. Particle indices are those of the
    /// specimen with every such opening cut. Refused at build ([`Error::InvalidParameter`]
    /// naming `opening`) if the opening holds no particle, or its wall cannot be ordered around
    /// its centroid. May be called more than once; off, it costs one branch per step.
    pub fn excavation(mut self, excavation: crate::opening::Excavation) -> Self {
        self.options.excavations.push(excavation);
        self
    }
    /// Kernel-gradient correction (Bonet & Lok 1999; PHYSICS.md A.13): linear velocity fields
    /// get exact gradients, also at free surfaces. Off by default.
    pub fn gradient_correction(mut self, on: bool) -> Self {
        self.options.correction = on;
        self
    }
    /// The corrected kernel gradient in the momentum and energy equations too (issue 15;
    /// Bonet & Lok 1999; PHYSICS.md A.13): the pair acceleration becomes
    /// `a_ij = m_j (P_i B_i + P_j B_j)·∇_iW_ij` (P = σ/ρ², B the Bonet–Lok matrices; a mirror
    /// ghost's P and B mirrored), the variational partner of the corrected velocity gradient.
    /// It is antisymmetric, so linear momentum and energy stay conserved to round-off. At a
    /// free surface the plain form under-weights the truncated support (the plate's period is
    /// 20 % long at H/Δx = 10); this form gives 10 % (docs/validation.md, "Free surfaces").
    /// The averaged form `(P_i + P_j)·½(B_i + B_j)∇W` was tried and rejected: on the Kirsch
    /// hole its stresses grew to 7–17 × the exact ones. Implies
    /// [`Builder::gradient_correction`]. Costs one more pass over the pairs per step. Off by
    /// default.
    pub fn corrected_momentum(mut self, on: bool) -> Self {
        self.options.corrected_momentum = on;
        self
    }
    /// Hourglass control with coefficient α ≥ 0 (default 0: off; issue 15). SPH's collocation
    /// leaves displacement modes that no kernel gradient sees (at h = 1.2 Δx a displacement
    /// alternating from row to row); a ragged contact or an irregular packing excites them and
    /// they soften the body. Following Ganzenmüller (2015, Comput. Methods Appl. Mech. Eng. 286),
    /// each particle's deformation gradient is smoothed from its intact neighbours against the
    /// initial positions X,
    /// `F_i = (Σ_j V_j x_ij ⊗ ∇W(X_ij)) (Σ_j V_j X_ij ⊗ ∇W(X_ij))⁻¹` (`x_ij = x_j − x_i`), and
    /// every intact pair that was within the support at the start feels
    /// `f_i = −½ α E V_i V_j W(|X_ij|) / |X_ij|² (δ_ij + δ_ji) x̂_ij` \[N/m\], with
    /// `δ_ij = (F_i X_ij − x_ij)·x̂_ij` and δ_ji the same with F_j: zero for any affine motion,
    /// antisymmetric (momentum is conserved), a spring against the non-affine part of the pair's
    /// stretch. E is the material's Young's modulus (from G and the EOS's bulk modulus at ρ0:
    /// `E = 9KG/(3K + G)`). Its work is not in the energy equation. A 25 mm block on a lattice
    /// rotated by 15–45° reads the aligned modulus within 1.5 % at Δx 1.25 mm with α = 5 and
    /// dummy-wall platens (−8 to −14 % without; docs/validation.md). It also stiffens fields
    /// that are truly not affine: specimen (1) at Δx 2 mm first fails at its flaw tip at a 25 %
    /// higher load with α = 5, hence off by default. Values outside [0, ∞) are refused at build
    /// ([`Error::InvalidParameter`] naming `hourglass`).
    pub fn hourglass_control(mut self, alpha: f64) -> Self {
        self.options.hourglass = alpha;
        self
    }
    /// Nonlocal failure check (issue 16): the failure criterion sees the kernel average of the
    /// total stress over the intact neighbours instead of the particle's own,
    /// `σ̄_i = Σ_j V_j σ_j W_ij / Σ_j V_j W_ij` (j ∈ {i} ∪ N(i), neither failed nor softening,
    /// not across a cut; the averaging radius is the kernel's support 2h, or a radius fixed in
    /// metres with [`nonlocal_radius`](Builder::nonlocal_radius)), as nonlocal damage
    /// models average over an interaction radius (Pijaudier-Cabot & Bažant 1987). It filters
    /// the particle-scale stress noise an irregular packing adds (the relaxed packing's intact
    /// UCS: −14.4 % without it, −1.3 % with it at 0.625 mm, docs/fracture.md); it does not give
    /// a fracture energy. With a crack band the average decides when (and in which mode) a
    /// particle starts to soften — once its own major stress is tensile too; how far it softens
    /// follows its own stress, so the band's energy stays G_f per unit area. Costs one pass over
    /// the pairs per step when something can fail. Off by default.
    pub fn nonlocal_failure(mut self, on: bool) -> Self {
        self.options.nonlocal_failure = on;
        self
    }
    /// The nonlocal check's averaging radius ℓ \[m\], fixed in metres (issue 16): the average
    /// `σ̄_i = Σ_j w_ij σ_j / Σ_j w_ij` runs over the particles whose reference positions lie
    /// closer than ℓ, with `w_ij = W(|X_i − X_j|, ℓ/2) V⁰_j` (the kernel scaled to support ℓ)
    /// taken once in the reference configuration; the same admission rules as the default
    /// (i itself, neighbours neither failed nor softening, not across a fissure). Without it
    /// the radius is the kernel's support 2h, which shrinks with Δx; a fixed ℓ is the nonlocal
    /// models' internal length (Pijaudier-Cabot & Bažant 1987). Needs
    /// [`nonlocal_failure`](Builder::nonlocal_failure), ℓ > Δx, and weights that fit in 80 % of
    /// the memory available ([`Error::InvalidParameter`] naming `nonlocal_radius`). Costs 12 B and one weighted sum
    /// per entry, about `π ℓ²/Δx²` entries per particle, in each failure pass (measured in
    /// docs/fracture.md, "A fixed averaging radius").
    pub fn nonlocal_radius(mut self, radius: f64) -> Self {
        self.options.nonlocal_radius = Some(radius);
        self
    }
    /// Which stress a softening particle records as its band onset σ_0 under the nonlocal
    /// check ([`BandOnset`](crate::damage::BandOnset)): its own major stress (the default) or
    /// the major stress of the average the check read. No effect without both a crack band and
    /// [`nonlocal_failure`](Builder::nonlocal_failure); costs nothing either way.
    pub fn band_onset(mut self, onset: crate::damage::BandOnset) -> Self {
        self.options.band_onset = onset;
        self
    }
    /// Three-point crack shielding (issue 16, [`crate::shielding`]): a failed particle between
    /// the two particles of a pair cuts the tension and shear of that pair (its compression
    /// stays), and the pair's share of the velocity gradient and continuity, so tension no
    /// longer jumps over a crack one particle wide. Acts only where something can fail or has
    /// failed; costs a per-slot factor (4 B per neighbour), a pass per step and the masked pair
    /// loops in the rows near failed particles. Off by default (measured in docs/fracture.md).
    pub fn crack_shielding(mut self, on: bool) -> Self {
        self.options.crack_shielding = on;
        self
    }
    /// Crack band (issue 16, [`crate::damage`]): a particle the criterion reports in tension
    /// softens linearly over the fracture strain ε_f = 2 G_f / (σ_0 h_b) instead of failing at
    /// once, so a crack dissipates the fracture energy G_f per unit length whatever Δx. Needs a
    /// failure criterion (ignored by [`NoFailure`](crate::failure::NoFailure)); costs a damage
    /// and a softening record per particle and a branch in the particle pass. Off by default.
    ///
    /// The one band serves every material (its E is the material's Young's modulus: give
    /// materials of another E their own band with [`crack_bands`](Builder::crack_bands)).
    pub fn crack_band(mut self, band: CrackBand) -> Self {
        self.options.crack_bands = Bands::All(band);
        self
    }
    /// A crack band per material (issue 17: layers, seams and inclusions of their own fracture
    /// energy): `bands[k]` softens the particles of material k, with its own G_f and E; `None`
    /// lets that material fail at once. One entry per material, or
    /// [`build`](Builder::build) refuses it (`InvalidParameter` named `crack_bands`). Replaces
    /// a [`crack_band`](Builder::crack_band) given before, and is replaced by one given after.
    ///
    /// ```
    /// use iksph::prelude::*;
    /// let mut s = Specimen::rectangle(Vector::ZERO, Vector::new(0.01, 0.01), 1e-3).unwrap();
    /// s.set_material_where(1, |x| x.y < 0.005);
    /// let rock = Elastic::new(2600.0, 17e9, 0.14).unwrap();
    /// let mc = MohrCoulomb::new(5.95e6, 40f64.to_radians(), 2e6).unwrap();
    /// let m = Material::elastic(rock).with_failure(mc);
    /// let band = |g_f| Some(CrackBand::new(g_f, 17e9, 2.0).unwrap());
    /// let sim = Simulation::builder(s.clone())
    ///     .materials(vec![m.clone(), m.clone()])
    ///     .crack_bands(vec![band(5.0), band(20.0)]) // a tougher lower half
    ///     .build();
    /// assert!(sim.is_ok());
    /// let one = Simulation::builder(s)
    ///     .materials(vec![m.clone(), m])
    ///     .crack_bands(vec![band(5.0)]) // one band for two materials
    ///     .build();
    /// assert!(one.err().unwrap().to_string().contains("crack_bands"));
    /// ```
    pub fn crack_bands(mut self, bands: Vec<Option<CrackBand>>) -> Self {
        self.options.crack_bands = Bands::PerMaterial(bands);
        self
    }
    /// Residual friction of failed particles (issue 16, [`ResidualFriction`](crate::damage::ResidualFriction)):
    /// a failed particle in compression keeps a deviatoric stress up to √J2 = μ_r p instead of
    /// none, so a closed crack resists sliding. Needs a coupling that degrades
    /// ([`StressDegradation`](crate::coupling::StressDegradation), the default; refused at
    /// [`build`](Builder::build) otherwise) and a failure criterion (ignored by
    /// [`NoFailure`](crate::failure::NoFailure)); costs a square root per failed or softening
    /// particle where its stress is carried and checked. Off by default.
    pub fn residual_friction(mut self, friction: crate::damage::ResidualFriction) -> Self {
        self.options.friction = Some(friction);
        self
    }
    /// Strength heterogeneity (issue 16, [`crate::heterogeneity`]): each particle's failure
    /// check sees its stress divided by a seeded Weibull strength scale s_i (median 1 for a
    /// particle of the reference area), so its strengths are s_i times the material's. Needs a
    /// failure criterion (ignored by [`NoFailure`](crate::failure::NoFailure)); costs one f64
    /// per particle and a few multiplies in the failure pass. Off by default.
    pub fn strength_heterogeneity(mut self, weibull: crate::heterogeneity::Weibull) -> Self {
        self.options.weibull = Some(weibull);
        self
    }
    /// Clumping monitor: after every step, if two particles are closer than
    /// `min_distance_over_dx · Δx`, the step returns [`Error::Clumping`] naming them (the
    /// tensile instability pairs particles up long before values go non-finite; PHYSICS.md C4).
    /// Off by default; when on it costs one pass over the neighbour pairs per step. Must lie in
    /// (0, 1).
    pub fn clumping_limit(mut self, min_distance_over_dx: f64) -> Self {
        self.options.clump = Some(min_distance_over_dx);
        self
    }
    /// Verlet skin as a multiple of h (default 0.1): the neighbour list is built with radius
    /// `2h + skin` and reused until twice the largest displacement exceeds the skin; 0 rebuilds
    /// every step. Results do not depend on it beyond round-off (the order of the sums changes).
    pub fn verlet_skin(mut self, skin_over_h: f64) -> Self {
        self.options.skin_over_h = skin_over_h;
        self
    }
    /// Domain outside which a particle counts as a runaway (default: the specimen's bounding box
    /// enlarged by its own size on every side).
    pub fn domain(mut self, min: Vector, max: Vector) -> Self {
        self.options.domain = Some((min, max));
        self
    }
    /// Borrow the specimen (e.g. to place walls from its bounds).
    pub fn specimen(&self) -> &Specimen {
        &self.specimen
    }
}

impl<K, E, F, N, C, X> Builder<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// Validate everything and build the simulation. After this, `step()` can fail only through
    /// the numerical-health check.
    pub fn build(self) -> Result<Simulation<K, E, F, N, C, X>> {
        let Builder {
            specimen: mut sp,
            kernel,
            search,
            coupling,
            effects,
            materials,
            options: o,
        } = self;
        check_specimen(&sp, materials.len())?;
        let materials_len = materials.len();
        in_range(
            "smoothing_ratio",
            o.h_over_dx,
            1.0,
            2.0,
            "h/dx must be in [1, 2]",
        )?;
        let hourglass = crate::error::non_negative("hourglass", o.hourglass)?;
        let mut walls = o.walls;
        for (k, w) in walls.iter_mut().enumerate() {
            w.validate(k)?;
        }
        check_time_step(o.time_step)?;
        let dx = sp.dx;
        let h = o.h_over_dx * dx;
        let domain = domain(o.domain, &sp, h)?;
        let supports = if o.excavations.is_empty() {
            crate::opening::Supports::default()
        } else {
            let (density, _) = initial_state(&sp, &materials)?;
            crate::opening::Supports::new(o.excavations, &mut sp, &density, &kernel, h)?
        };
        let (density, stress) = initial_state(&sp, &materials)?;
        let flagged = sp.mode.iter().filter(|m| m.is_failed()).count();
        if flagged > 0 && !(C::MASKS || C::DEGRADES) {
            return Err(Error::FractureNeedsCoupling { count: flagged });
        }
        if let (Some(f), false) = (o.friction, C::DEGRADES) {
            return Err(Error::InvalidParameter {
                name: "residual_friction",
                value: f.coefficient(),
                reason: "needs a coupling that degrades failed particles (StressDegradation)",
            });
        }
        // Failure arrays only where something can fail or has failed.
        let fracture = F::ACTIVE || flagged > 0 || !sp.cuts.is_empty();
        let confinement = match o.confinement {
            Some(c) => crate::confinement::Chains::new(c, &sp.position, dx)?,
            None => crate::confinement::Chains::default(),
        };
        let cuts_near = NearFissures::new(&sp.position, &sp.cuts, 2.5 * h);
        let (st, fr, de, ra) = arrays::<F, X>(
            sp.position,
            sp.velocity,
            sp.mode,
            sp.material,
            (density, stress),
            fracture,
            walls.len(),
            (dx, &sp.area),
        );
        let clump = match o.clump {
            Some(f) => Some(
                in_range(
                    "clumping_limit",
                    f,
                    f64::MIN_POSITIVE,
                    1.0,
                    "the clumping limit is a fraction of dx in (0, 1)",
                )? * dx,
            ),
            None => None,
        };
        // α E per material, E = 9KG/(3K + G) with K = ρ0 c0² at the reference state.
        let hourglass_e = materials
            .iter()
            .map(|m| {
                let rho0 = m.eos.reference_density();
                let c0 = m.eos.evaluate(rho0, 0.0).sound_speed;
                let (k, g) = (rho0 * c0 * c0, m.shear_modulus);
                hourglass * 9.0 * k * g / (3.0 * k + g)
            })
            .collect();
        let mut sim = Simulation {
            support: K::SUPPORT * h,
            w_ref: kernel.w(dx, h),
            kernel,
            search,
            coupling,
            effects,
            materials,
            walls,
            h,
            dx,
            time_step: o.time_step,
            correction: o.correction || o.corrected_momentum,
            corrected_momentum: o.corrected_momentum,
            nonlocal_failure: o.nonlocal_failure,
            band_onset: o.band_onset,
            wide: None,
            hourglass,
            hourglass_e,
            crack_bands: if F::ACTIVE {
                o.crack_bands.per_material(materials_len)?
            } else {
                Vec::new()
            },
            friction: if F::ACTIVE { o.friction } else { None },
            domain,
            time: 0.0,
            step: 0,
            last_dt: 0.0,
            v_old: Vec::new(),
            pair_accel: Vec::new(),
            pair_stride: 0,
            st,
            fr,
            de,
            ra,
            nl: NeighbourList::default(),
            geometry: Vec::new(),
            dum: Default::default(),
            profile: None,
            skin: o.skin_over_h * h,
            x_build: Vec::new(),
            rebuilds: 0,
            cuts: sp.cuts,
            cuts_near,
            clump,
            n0: Vec::new(),
            confinement,
            supports,
            shield: Default::default(),
        };
        sim.shield.on = o.crack_shielding && sim.fracture_on();
        if let Some(l) = o.nonlocal_radius {
            sim.wide = sim.wide_average(l, o.nonlocal_failure)?;
        }
        if let (true, Some(w)) = (F::ACTIVE, o.weibull) {
            sim.fr.strength = if sp.area.is_empty() {
                w.scales(&vec![dx * dx; sim.st.position.len()])
            } else {
                w.scales(&sp.area)
            };
        }
        if !sim.crack_bands.is_empty() {
            let n = sim.fr.mode.len();
            sim.fr.softening = vec![crate::damage::Softening::default(); n];
            sim.fr.damage = sim
                .fr
                .mode
                .iter()
                .map(|m| if m.is_failed() { 1.0 } else { 0.0 })
                .collect();
        }
        if sim.corrected_momentum {
            sim.de.correction = vec![Matrix::IDENTITY; sim.st.position.len()];
        }
        if sim.hourglass > 0.0 {
            sim.de.deformation = vec![Matrix::IDENTITY; sim.st.position.len()];
        }
        sim.init_dummies();
        sim.start()
    }
}

impl<K, E, F, N, C, X> Simulation<K, E, F, N, C, X>
where
    K: Kernel,
    E: EquationOfState,
    F: FailureCriterion,
    N: NeighbourSearch,
    C: Coupling,
    X: Effect,
{
    /// The first neighbour list and the checks that need it: coincident particles, the fixed
    /// time step against the Courant limit, the initial state's health.
    fn start(mut self) -> Result<Self> {
        self.update_neighbours();
        self.n0 = self.neighbour_counts();
        let first = self.pair_statistics();
        if first.min_distance < 1e-6 * self.dx {
            return Err(Error::CoincidentParticles {
                i: first.closest.0,
                j: first.closest.1,
                distance: first.min_distance,
            });
        }
        self.update_signal_speed();
        if let TimeStep::Fixed(dt) = self.time_step {
            let limit = self.stable_time_step();
            let courant = dt / limit;
            if courant > MAX_COURANT {
                return Err(Error::TimeStepTooLarge {
                    dt,
                    limit: limit * MAX_COURANT,
                    courant,
                    max_courant: MAX_COURANT,
                });
            }
        }
        self.check_health()?;
        Ok(self)
    }
}

/// The state, failure, derived and rate arrays of a new simulation (optional ones empty).
#[allow(clippy::too_many_arguments)]
fn arrays<F: FailureCriterion, X: Effect>(
    position: Vec<Vector>,
    velocity: Vec<Vector>,
    mode: Vec<crate::failure::FailureMode>,
    material: Vec<u16>,
    (density, stress): (Vec<f64>, Vec<Stress>),
    fracture: bool,
    walls: usize,
    (dx, area): (f64, &[f64]),
) -> (State, Fracture<F::History>, Derived<X::Scratch>, Rates) {
    let n = position.len();
    let st = State {
        position: position.clone(),
        velocity,
        energy: if X::ENERGY { vec![0.0; n] } else { Vec::new() },
        stress,
        density,
    };
    let fr = Fracture {
        time: if fracture {
            mode.iter()
                .map(|m| if m.is_failed() { 0.0 } else { f64::NAN })
                .collect()
        } else {
            Vec::new()
        },
        mode: if fracture { mode } else { Vec::new() },
        history: if F::ACTIVE {
            vec![F::History::default(); n]
        } else {
            Vec::new()
        },
        softening: Vec::new(),
        damage: Vec::new(),
        strength: Vec::new(),
    };
    let de = Derived {
        // m = ρ0 × area (dx² unless the specimen carries areas, e.g. Voronoi cells).
        mass: if area.is_empty() {
            st.density.iter().map(|&r| r * dx * dx).collect()
        } else {
            st.density.iter().zip(area).map(|(&r, a)| r * a).collect()
        },
        material,
        initial_position: position,
        deformation: Vec::new(),
        pressure: vec![0.0; n],
        signal_speed: vec![0.0; n],
        velocity_gradient: vec![Matrix::ZERO; n],
        correction: Vec::new(),
        pmat: vec![Matrix::ZERO; n],
        volume: vec![0.0; n],
        scratch: if X::PREPARE {
            vec![X::Scratch::default(); n]
        } else {
            Vec::new()
        },
        mu_max: if X::SIGNAL { vec![0.0; n] } else { Vec::new() },
    };
    let ra = Rates {
        density: vec![0.0; n],
        acceleration: vec![Vector::ZERO; n],
        xsph: if X::XSPH {
            vec![Vector::ZERO; n]
        } else {
            Vec::new()
        },
        wall_force: vec![Vector::ZERO; n * walls],
    };
    (st, fr, de, ra)
}

/// The specimen is non-empty, its material ids exist, its count fits `u32` neighbour indices,
/// and its initial velocities and stresses are finite.
fn check_specimen(sp: &Specimen, materials: usize) -> Result<()> {
    let n = sp.len();
    if n == 0 {
        return Err(Error::EmptySpecimen);
    }
    if materials == 0 {
        return Err(Error::UnknownMaterial {
            particle: 0,
            material: sp.material[0],
            count: 0,
        });
    }
    if let Some(i) = sp.material.iter().position(|&m| m as usize >= materials) {
        return Err(Error::UnknownMaterial {
            particle: i,
            material: sp.material[i],
            count: materials,
        });
    }
    if n > u32::MAX as usize / 64 {
        return Err(Error::InvalidParameter {
            name: "particle_count",
            value: n as f64,
            reason: "too many particles for u32 neighbour indices",
        });
    }
    if let Some(i) = sp.velocity.iter().position(|p| !p.is_finite()) {
        return Err(Error::NonFiniteInput {
            name: "velocity",
            index: i,
        });
    }
    if let Some(i) = sp.stress.iter().position(|s| !s.is_finite()) {
        return Err(Error::NonFiniteInput {
            name: "initial_stress",
            index: i,
        });
    }
    Ok(())
}

fn check_time_step(time_step: TimeStep) -> Result<()> {
    match time_step {
        TimeStep::Fixed(dt) => {
            crate::error::positive("time_step", dt)?;
        }
        TimeStep::Courant(c) => {
            in_range(
                "courant",
                c,
                f64::MIN_POSITIVE,
                MAX_COURANT,
                "must be in (0, 0.5]",
            )?;
        }
    }
    Ok(())
}

/// The runaway domain: the one given (checked), else the specimen's bounding box enlarged by its
/// own size (at least 4h) on every side.
fn domain(given: Option<(Vector, Vector)>, sp: &Specimen, h: f64) -> Result<(Vector, Vector)> {
    match given {
        Some((lo, hi)) => {
            if !(lo.is_finite() && hi.is_finite() && lo.x < hi.x && lo.y < hi.y) {
                return Err(Error::InvalidParameter {
                    name: "domain",
                    value: (hi - lo).min_element(),
                    reason: "min must be finite and below max",
                });
            }
            Ok((lo, hi))
        }
        None => {
            let (lo, hi) = sp.bounds();
            let size = (hi - lo).max_element().max(4.0 * h);
            Ok((lo - Vector::splat(size), hi + Vector::splat(size)))
        }
    }
}

/// Initial density from the initial pressure p0 = −tr σ0 / 3 (Newton on the EOS), and the
/// initial deviatoric stress.
fn initial_state<E: EquationOfState, F>(
    sp: &Specimen,
    materials: &[Material<E, F>],
) -> Result<(Vec<f64>, Vec<Stress>)> {
    let n = sp.len();
    let mut density = Vec::with_capacity(n);
    let mut stress = Vec::with_capacity(n);
    for i in 0..n {
        let mat = &materials[sp.material[i] as usize];
        let s0 = sp.stress[i];
        let p0 = -s0.mean();
        let rho0 = mat.eos.reference_density();
        let mut rho = rho0;
        for _ in 0..50 {
            let pt = mat.eos.evaluate(rho, 0.0);
            let step = (pt.pressure - p0) / (pt.sound_speed * pt.sound_speed);
            rho -= step;
            if step.abs() <= 1e-15 * rho {
                break;
            }
        }
        if !(rho.is_finite() && rho > 0.0) {
            return Err(Error::InvalidParameter {
                name: "initial_stress",
                value: p0,
                reason: "no positive density gives this initial pressure",
            });
        }
        density.push(rho);
        stress.push(s0.deviator());
    }
    Ok((density, stress))
}

/// Per particle, the fissures within a radius of its position (CSR: offsets, fissure ids). It
/// holds nothing when there are no fissures, so a specimen without them pays no offsets; every
/// reader goes through [`Self::row`].
#[derive(Clone, Debug, Default)]
pub(super) struct NearFissures {
    offsets: Vec<u32>,
    ids: Vec<u32>,
}

impl NearFissures {
    /// The fissures within `radius` \[m\] of each of the positions `x`.
    pub(super) fn new(x: &[Vector], fissures: &[Fissure], radius: f64) -> Self {
        if fissures.is_empty() {
            return Self::default();
        }
        let mut offsets = Vec::with_capacity(x.len() + 1);
        let mut ids = Vec::new();
        offsets.push(0);
        for &p in x {
            ids.extend(
                fissures
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| f.distance(p) < radius)
                    .map(|(k, _)| k as u32),
            );
            offsets.push(ids.len() as u32);
        }
        Self { offsets, ids }
    }

    /// The fissures near particle i (indices into the fissures; empty without any).
    #[inline]
    pub(super) fn row(&self, i: usize) -> &[u32] {
        if self.ids.is_empty() {
            return &[];
        }
        &self.ids[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}
