//! What a run is made of: mode, integrator, timestep rule, contact model and damping.

use acme_core::Mode;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::dissipation::ContactDamping;
use crate::integrate::Integrator;

/// How the step length is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TimestepRule {
    /// The thesis's halving rule alone (classic): start from `trial`, halve until no particle
    /// moves more than `rho · d_min`. Unbounded for a resting, undeformed body (the defect).
    Displacement {
        /// The trial step t (s).
        trial: Real,
        /// The fraction ρ of the smallest separation (thesis: e.g. 0.5).
        rho: Real,
    },
    /// The modern rule: the displacement rule started from `safety · 2/ω_max`, so
    /// t = min(displacement rule, safety · stability bound), recomputed every step.
    Stable {
        /// The fraction ρ of the smallest separation.
        rho: Real,
        /// The fraction of the stability bound 2/ω_max (0.3–0.5 recommended, < 1).
        safety: Real,
    },
    /// A fixed step, checked against the stability bound: a step above it is an error before
    /// the run ([`SimError::UnstableTimestep`](crate::SimError::UnstableTimestep)).
    Fixed(Real),
    /// A fixed step with no check (for experiments at the bound; the watchdog still runs).
    FixedUnchecked(Real),
}

/// The dashpot on every internal spring: `c·(v_b − v_a)·n` along the spring, `c = 2ζ·√(k·m/2)`
/// with ζ the damping ratio of the spring's own two-particle oscillation. Its force is along
/// the spring and opposes the ends' relative motion, so it conserves linear and angular momentum
/// and its work is never positive. It damps a mode of frequency ω by about `ζ·ω/ω₀`
/// (stiffness-proportional damping, ω₀ = √(2k/m)): the lattice's grid-scale ringing strongly,
/// a body's slow deformation in an impact hardly (docs/damping.md, "Internal damping").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum InternalDamping {
    /// No dashpot: a body's vibration rings forever.
    None,
    /// The same ratio ζ ≥ 0 for every body.
    Ratio(Real),
    /// Each body's ζ from its material's restitution e, `ζ = −ln e/√(π² + ln² e)` (the ratio
    /// at which a spring–dashpot keeps e of its speed over one half-period: 0.215 for e = 0.5,
    /// 0 for e = 1), while the contact damping is a dissipative model
    /// ([`ContactDamping::WaltonBraun`] or [`ContactDamping::Dashpot`]); none when the contact
    /// damping is off. An elastic material (e = 1) stays exactly elastic, a lossy one loses
    /// its vibration too, so bodies at rest come to rest (issue 11: without it a pile of discs
    /// kept 1 % of the energy it released as ringing).
    FromRestitution,
}

impl InternalDamping {
    /// The damping ratio for a body of restitution `e` under contact damping `contact`, or
    /// `None` when no dashpot acts (ζ = 0 included).
    #[must_use]
    pub fn ratio(self, e: Real, contact: ContactDamping) -> Option<Real> {
        let z = match self {
            Self::None => return None,
            Self::Ratio(z) => z,
            Self::FromRestitution => match contact {
                ContactDamping::WaltonBraun | ContactDamping::Dashpot if e < 1.0 => {
                    crate::dissipation::dashpot_ratio(e)
                }
                _ => return None,
            },
        };
        (z > 0.0).then_some(z)
    }
}

/// The friction of one pair of materials (by name, in either order), overriding the mixing
/// rule ([`Friction::mix`](acme_core::Friction::mix), the geometric mean of each coefficient).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrictionPair {
    /// One material's name.
    pub a: String,
    /// The other's (the same name for a material against itself).
    pub b: String,
    /// Their friction.
    pub friction: acme_core::Friction,
}

/// How bodies push on each other.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ContactModel {
    /// The thesis's bumper springs between peripheral particles within the tolerance d_t:
    /// `k_new = k_A·k_B/(k_A + k_B)`, `f = k_new·(d_t − d)`, repulsive only.
    Bumper {
        /// d_t (m); `None` takes the thesis's value, the largest particle separation over all
        /// bodies.
        tolerance: Option<Real>,
    },
    /// The modern embedded-surface contact (MODEL.md §4): each body's exact surface patches,
    /// carried by the lattice, press against the other body's current surface with traction
    /// `κ·overlap`, `κ = β·E/l` per body, in series for a pair; no tolerance offset.
    Surface {
        /// β (of order 1–3).
        beta: Real,
    },
}

/// The configuration of a run. Build it with [`SimConfig::modern`] or [`SimConfig::classic`]
/// and change fields as needed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Classic or modern; decides the defaults below and the classic internal-spring rule.
    pub mode: Mode,
    /// Default: velocity Verlet (modern), the thesis's update (classic).
    pub integrator: Integrator,
    /// Default: [`TimestepRule::Stable`] with ρ = 0.5, safety = 0.5 (modern);
    /// [`TimestepRule::Displacement`] with trial 1e-3 s, ρ = 0.5 (classic).
    pub timestep: TimestepRule,
    /// Default: [`ContactModel::Surface`] with β = 1 (modern), bumper springs (classic).
    pub contact: ContactModel,
    /// Default: Walton–Braun (modern), the thesis's k_comp / k_extn rule (classic).
    pub damping: ContactDamping,
    /// The dashpot on every internal spring, which damps the lattice's own vibration.
    /// Default: [`InternalDamping::FromRestitution`] (modern), none (classic).
    pub internal_damping: InternalDamping,
    /// Friction of material pairs that the mixing rule should not decide (default none).
    /// Friction acts in modern mode on the embedded-surface contact; classic mode is
    /// frictionless, as the thesis.
    pub friction_pairs: Vec<FrictionPair>,
    /// Uniform gravity (m/s²), default zero.
    pub gravity: Vector,
    /// Classic affected-front skipping: particles not yet reached by a collision skip force
    /// evaluation (thesis ch. 5). Default on in classic, off in modern.
    pub skip_unaffected: bool,
    /// The watchdog stops the run when the total energy exceeds this multiple of its largest
    /// earlier value plus the work of gravity (default 10).
    pub energy_blowup: Real,
    /// The watchdog stops the run when the energy account's residual (energy no force accounts
    /// for, [`WorkAccount::residual`](crate::WorkAccount::residual)) exceeds this fraction of
    /// the energy in play, checked every 16 steps. Default 0.5 (modern); none in classic mode,
    /// whose update and affected-front skipping make energy by design (docs/time-stepping.md).
    pub energy_balance: Option<Real>,
    /// Voxels per axis of the classic broadphase (thesis: 8).
    pub voxels_per_axis: usize,
    /// Rigid flight (issue 10): a body with nothing but a translation to round-off — no
    /// contact near it, no hold on it, every particle at the body's velocity and every net
    /// spring force at round-off — advances as a rigid body until something can touch it or an
    /// edit changes it (pipeline/sleep.rs gives the rule, the thresholds and what is exact).
    /// `Some(strain)` turns it on with that strain threshold; `None` turns it off. Default
    /// `Some(`[`RIGID_FLIGHT_STRAIN`]`)` in modern mode, `None` in classic mode (whose affected
    /// front and update keep the thesis's behaviour). See
    /// [`Simulation::in_rigid_flight`](crate::Simulation::in_rigid_flight).
    #[serde(default)]
    pub rigid_flight: Option<Real>,
}

/// The default strain threshold of rigid flight ([`SimConfig::rigid_flight`]): a body sleeps
/// only while its internal motion is below `1e-13` of a cell (plus the positions' own
/// round-off), so what rigid flight leaves out is below 1e-12 of the body's size and of its
/// lattice's wave speed (pipeline/sleep.rs).
pub const RIGID_FLIGHT_STRAIN: Real = 1e-13;

impl SimConfig {
    /// The friction between materials `a` and `b`: a [`FrictionPair`] that names them, else
    /// the mixing rule; none in classic mode.
    #[must_use]
    pub fn friction_between(
        &self,
        a: &acme_core::Material,
        b: &acme_core::Material,
    ) -> acme_core::Friction {
        if self.mode == Mode::Classic {
            return acme_core::Friction::NONE;
        }
        let (na, nb) = (a.name(), b.name());
        self.friction_pairs
            .iter()
            .find(|p| (p.a == na && p.b == nb) || (p.a == nb && p.b == na))
            .map_or_else(|| a.friction().mix(b.friction()), |p| p.friction)
    }

    /// This configuration with every dissipation off: no contact damping
    /// ([`ContactDamping::None`]) and no springs' dashpots ([`InternalDamping::None`]), so that
    /// the energy must stay where it started (what validation and stress runs check; friction
    /// still acts where the materials have it).
    ///
    /// ```
    /// use acme_sim::{ContactDamping, InternalDamping, SimConfig};
    /// let c = SimConfig::modern().without_dissipation();
    /// assert_eq!((c.damping, c.internal_damping), (ContactDamping::None, InternalDamping::None));
    /// ```
    #[must_use]
    pub fn without_dissipation(self) -> Self {
        Self {
            damping: ContactDamping::None,
            internal_damping: InternalDamping::None,
            ..self
        }
    }

    /// The corrected model (the default).
    #[must_use]
    pub fn modern() -> Self {
        Self {
            mode: Mode::Modern,
            integrator: Integrator::VelocityVerlet,
            timestep: TimestepRule::Stable {
                rho: 0.5,
                safety: 0.5,
            },
            contact: ContactModel::Surface { beta: 1.0 },
            damping: ContactDamping::WaltonBraun,
            internal_damping: InternalDamping::FromRestitution,
            friction_pairs: Vec::new(),
            gravity: Vector::ZERO,
            skip_unaffected: false,
            energy_blowup: 10.0,
            energy_balance: Some(0.5),
            voxels_per_axis: 8,
            rigid_flight: Some(RIGID_FLIGHT_STRAIN),
        }
    }

    /// The thesis's model, defects included.
    #[must_use]
    pub fn classic() -> Self {
        Self {
            mode: Mode::Classic,
            integrator: Integrator::Classic,
            timestep: TimestepRule::Displacement {
                trial: 1e-3,
                rho: 0.5,
            },
            contact: ContactModel::Bumper { tolerance: None },
            damping: ContactDamping::ClassicSpring,
            internal_damping: InternalDamping::None,
            friction_pairs: Vec::new(),
            gravity: Vector::ZERO,
            skip_unaffected: true,
            energy_blowup: 10.0,
            energy_balance: None,
            voxels_per_axis: 8,
            rigid_flight: None,
        }
    }

    /// The configuration of a mode.
    #[must_use]
    pub fn for_mode(mode: Mode) -> Self {
        match mode {
            Mode::Classic => Self::classic(),
            Mode::Modern => Self::modern(),
        }
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        Self::modern()
    }
}
