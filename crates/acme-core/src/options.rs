//! The run mode shared by every crate, and the options that turn a grid into a lattice.

use serde::{Deserialize, Serialize};

use crate::Stencil;

/// Which model a run follows: the thesis as written, or acme's corrections (MODEL.md).
///
/// Every crate reads the same `Mode`: here it picks the default lattice, later the integrator,
/// the timestep rule, contact, damping, denting and fracture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// The thesis's model, faithfully, defects included (for replication).
    Classic,
    /// acme's corrected model (the default).
    #[default]
    Modern,
}

/// A name that does not spell any value of an option (see the `FromStr` impls of [`Mode`]
/// and of acme-sim's option enums): says which option, what was given and what is accepted.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {option} `{given}`: expected one of {}", expected.join(", "))]
pub struct UnknownName {
    /// The option, e.g. `mode`.
    pub option: &'static str,
    /// What was given.
    pub given: String,
    /// The accepted names.
    pub expected: &'static [&'static str],
}

impl UnknownName {
    /// Looks `given` up (ignoring ASCII case) among `names`, each with its value.
    ///
    /// # Errors
    /// [`UnknownName`] when no name matches; `expected` lists the names.
    pub fn lookup<T: Copy>(
        option: &'static str,
        given: &str,
        names: &'static [&'static str],
        values: &[T],
    ) -> Result<T, Self> {
        names
            .iter()
            .zip(values)
            .find(|(n, _)| n.eq_ignore_ascii_case(given))
            .map(|(_, v)| *v)
            .ok_or_else(|| Self {
                option,
                given: given.to_owned(),
                expected: names,
            })
    }
}

/// `"modern"` or `"classic"` (any case).
///
/// ```
/// use acme_core::Mode;
/// assert_eq!("classic".parse::<Mode>(), Ok(Mode::Classic));
/// assert!("thesis".parse::<Mode>().unwrap_err().to_string().contains("modern, classic"));
/// ```
impl std::str::FromStr for Mode {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        UnknownName::lookup(
            "mode",
            s,
            &["modern", "classic"],
            &[Self::Modern, Self::Classic],
        )
    }
}

/// How a rasterised grid becomes particles and springs.
///
/// `Default` is [`LatticeOptions::modern`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct LatticeOptions {
    /// Which neighbours each particle is joined to. Default: [`Stencil::FaceDiagonal`].
    pub stencil: Stencil,
    /// Stiffen the springs that lie in a free boundary plane so that a finite body is as stiff
    /// as its material (docs/lattice.md derives the factors). Default: on. Has no effect with
    /// [`Stencil::Axis`], whose factors are 1.
    pub surface_correction: bool,
    /// The run mode the body belongs to. Default: [`Mode::Modern`].
    pub mode: Mode,
}

impl LatticeOptions {
    /// The thesis's lattice: axis springs only (4 in 2D, 6 in 3D) with k = Y·l, no correction.
    #[must_use]
    pub fn classic() -> Self {
        Self {
            stencil: Stencil::Axis,
            surface_correction: false,
            mode: Mode::Classic,
        }
    }

    /// acme's lattice: axis and face-diagonal springs (shear-stable, E = Y), surface correction
    /// on.
    #[must_use]
    pub fn modern() -> Self {
        Self {
            stencil: Stencil::FaceDiagonal,
            surface_correction: true,
            mode: Mode::Modern,
        }
    }

    /// [`classic`](Self::classic) or [`modern`](Self::modern).
    #[must_use]
    pub fn for_mode(mode: Mode) -> Self {
        match mode {
            Mode::Classic => Self::classic(),
            Mode::Modern => Self::modern(),
        }
    }
}

impl Default for LatticeOptions {
    fn default() -> Self {
        Self::modern()
    }
}
