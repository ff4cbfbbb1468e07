//! Materials: what an object is made of (MODEL.md §1).
//!
//! A [`Material`] is always valid: it is made by [`Material::builder`] (or deserialised through
//! it), which rejects NaN, negative or missing values, a restitution outside (0, 1], both or
//! neither of mass and density, and a fracture strain that does not exceed the dent strain.
//!
//! # Particle masses
//! - [`MassSpec::Mass`]`(M)` (the thesis): every particle gets `M / N`, N the particle count,
//!   so the body's mass is exactly M whatever the rasterisation's volume error.
//! - [`MassSpec::Density`]`(ρ)`: every particle gets `ρ·l³`, the mass of its cell (in 2D a
//!   plate one cell thick, so also `ρ·l³`); the body's mass then follows the rasterised volume.

use acme_shape::{Dim, Real};
use serde::{Deserialize, Serialize};

use crate::error::{finite, positive};
use crate::{CoreError, Stencil};

/// How the body's mass is given: exactly one of a total mass or a density.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum MassSpec {
    /// Total mass in kg, shared equally by the particles (M / N, the thesis's rule).
    Mass(Real),
    /// Density in kg/m³: each particle carries its cell, ρ·l³ (2D: a plate l thick).
    Density(Real),
}

/// When a spring dents (its rest length moves), MODEL.md §9.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum DentThreshold {
    /// Never dents.
    #[default]
    None,
    /// Dents past this strain, a fraction of the rest length (the thesis's threshold, e.g.
    /// 0.05 for 5 %).
    Strain(Real),
    /// Dents at the uniaxial yield stress σ_y in Pa; the bond threshold is σ_y / Y
    /// (VALIDATION.md §5).
    YieldStress(Real),
}

/// When a spring breaks, MODEL.md §9.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum FractureThreshold {
    /// Never breaks.
    #[default]
    None,
    /// Breaks past this strain, a fraction of the rest length (the thesis's threshold). Its
    /// toughness shrinks with the cell size.
    Strain(Real),
    /// Fracture energy G_c in J/m²; the breaking strain follows from the lattice,
    /// `s0 = sqrt(2·G_c·l² / Σ k r²)` over the springs of one site that cross a lattice
    /// plane (for 6 + 12: `s0 = sqrt(G_c / (1.8·Y·l))`, VALIDATION.md §5). The springs snap
    /// at s0.
    Energy(Real),
    /// Fracture energy G_c in J/m², dissipated by softening springs in modern mode: elastic to
    /// `s0/√8`, the force then falling linearly to zero at `√8·s0` (s0 as for
    /// [`Energy`](Self::Energy)), the damage irreversible, so each spring dissipates what a
    /// snapping one held and a crack G_c per area without the snapping lattice's trapping
    /// (docs/fracture.md §3, §6). In classic mode the springs snap at s0 as for `Energy`.
    Cohesive(Real),
}

/// A validated material. Build one with [`Material::builder`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MaterialBuilder", into = "MaterialBuilder")]
pub struct Material {
    name: String,
    color: [u8; 3],
    mass: MassSpec,
    young_modulus: Real,
    restitution: Real,
    friction: Friction,
    dent: DentThreshold,
    fracture: FractureThreshold,
}

/// Coulomb friction coefficients: a contact sticks while its tangential force stays within
/// `static_coefficient` times its normal force, and slides at `kinetic_coefficient` times it.
/// The default is frictionless.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Friction {
    /// μ_s ≥ 0.
    pub static_coefficient: Real,
    /// μ_k, 0 ≤ μ_k ≤ μ_s.
    pub kinetic_coefficient: Real,
}

impl Friction {
    /// No friction.
    pub const NONE: Self = Self {
        static_coefficient: 0.0,
        kinetic_coefficient: 0.0,
    };

    /// μ_s and μ_k.
    #[must_use]
    pub fn new(static_coefficient: Real, kinetic_coefficient: Real) -> Self {
        Self {
            static_coefficient,
            kinetic_coefficient,
        }
    }

    /// True when both coefficients are zero.
    #[must_use]
    pub fn is_none(&self) -> bool {
        self.static_coefficient == 0.0 && self.kinetic_coefficient == 0.0
    }

    /// The pair's friction by the default mixing rule: the geometric mean of each coefficient
    /// (so a frictionless surface makes a frictionless pair).
    #[must_use]
    pub fn mix(self, other: Self) -> Self {
        Self {
            static_coefficient: (self.static_coefficient * other.static_coefficient).sqrt(),
            kinetic_coefficient: (self.kinetic_coefficient * other.kinetic_coefficient).sqrt(),
        }
    }

    /// Checks the coefficients.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] or [`CoreError::OutOfRange`] (field `friction.static` or
    /// `friction.kinetic`) for a NaN, infinite or negative coefficient, or μ_k > μ_s.
    pub fn validate(&self) -> Result<(), CoreError> {
        let s = finite("friction.static", self.static_coefficient)?;
        let k = finite("friction.kinetic", self.kinetic_coefficient)?;
        if s < 0.0 {
            return Err(CoreError::OutOfRange {
                field: "friction.static",
                value: s,
                expected: "μ_s >= 0",
            });
        }
        if !(0.0..=s).contains(&k) {
            return Err(CoreError::OutOfRange {
                field: "friction.kinetic",
                value: k,
                expected: "0 <= μ_k <= μ_s",
            });
        }
        Ok(())
    }
}

impl Material {
    /// Starts a material with the given name. Young's modulus and one of mass or density are
    /// required; the rest have defaults (see [`MaterialBuilder`]).
    pub fn builder(name: impl Into<String>) -> MaterialBuilder {
        MaterialBuilder::new(name)
    }

    /// Name of the material (and, by default, of bodies made of it).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Display colour, RGB.
    #[must_use]
    pub fn color(&self) -> [u8; 3] {
        self.color
    }

    /// The mass or the density.
    #[must_use]
    pub fn mass_spec(&self) -> MassSpec {
        self.mass
    }

    /// Young's modulus Y in Pa.
    #[must_use]
    pub fn young_modulus(&self) -> Real {
        self.young_modulus
    }

    /// Coefficient of restitution e, in (0, 1].
    #[must_use]
    pub fn restitution(&self) -> Real {
        self.restitution
    }

    /// Coulomb friction of the material's surface (default none).
    #[must_use]
    pub fn friction(&self) -> Friction {
        self.friction
    }

    /// The dent threshold as given.
    #[must_use]
    pub fn dent(&self) -> DentThreshold {
        self.dent
    }

    /// The fracture threshold as given.
    #[must_use]
    pub fn fracture(&self) -> FractureThreshold {
        self.fracture
    }

    /// The bond strain past which a spring dents: the given strain, or σ_y / Y.
    #[must_use]
    pub fn dent_strain(&self) -> Option<Real> {
        match self.dent {
            DentThreshold::None => None,
            DentThreshold::Strain(s) => Some(s),
            DentThreshold::YieldStress(sy) => Some(sy / self.young_modulus),
        }
    }

    /// The bond strain past which a spring breaks in a lattice of this stencil and cell size:
    /// the given strain, or the one that dissipates G_c per unit crack area (see
    /// [`FractureThreshold::Energy`]; for [`FractureThreshold::Cohesive`] the snapping strain
    /// of the same energy, the geometric mean of the softening law's peak and failure strains).
    ///
    /// # Errors
    /// A cell size that is not finite and positive, or a stencil that has no form in `dim`.
    pub fn fracture_strain(
        &self,
        stencil: Stencil,
        dim: Dim,
        cell_size: Real,
    ) -> Result<Option<Real>, CoreError> {
        let l = positive("cell_size", cell_size)?;
        Ok(match self.fracture {
            FractureThreshold::None => None,
            FractureThreshold::Strain(s) => Some(s),
            FractureThreshold::Energy(gc) | FractureThreshold::Cohesive(gc) => {
                let crossing = stencil.crossing_stiffness(dim, self.young_modulus, l)?;
                Some((2.0 * gc * l * l / crossing).sqrt())
            }
        })
    }

    /// Checks the thresholds against a lattice of this stencil and cell size: a breaking
    /// strain derived from a fracture energy must exceed the dent strain (two strains are
    /// checked by [`MaterialBuilder::build`]; an energy's strain depends on the lattice, so it
    /// is checked here, before a body is built). A yield stress counts as σ_y / Y, the axis
    /// springs' dent strain, the largest of the stencil's.
    ///
    /// # Errors
    /// [`CoreError::FractureNotAboveDent`] with the derived breaking strain;
    /// [`CoreError::NotFinite`] (`fracture strain`) when it overflows; the errors of
    /// [`fracture_strain`](Self::fracture_strain).
    pub fn check_thresholds(
        &self,
        stencil: Stencil,
        dim: Dim,
        cell_size: Real,
    ) -> Result<(), CoreError> {
        let Some(fracture) = self.fracture_strain(stencil, dim, cell_size)? else {
            return Ok(());
        };
        let fracture = positive("fracture strain", fracture)?;
        match self.dent_strain() {
            Some(dent) if fracture <= dent => {
                Err(CoreError::FractureNotAboveDent { dent, fracture })
            }
            _ => Ok(()),
        }
    }

    /// Mass of each particle of a body of `particle_count` particles on cells of edge
    /// `cell_size`: M / N for a mass, ρ·l³ for a density (see the module docs).
    #[must_use]
    pub fn particle_mass(&self, particle_count: usize, cell_size: Real) -> Real {
        match self.mass {
            MassSpec::Mass(m) => m / particle_count as Real,
            MassSpec::Density(rho) => rho * cell_size * cell_size * cell_size,
        }
    }
}

/// Builds a [`Material`]; [`build`](Self::build) validates.
///
/// Defaults: colour `[200, 200, 200]`, restitution 1 (perfectly elastic), no dent and no
/// fracture. Young's modulus and exactly one of mass and density have no default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[must_use]
pub struct MaterialBuilder {
    /// Name.
    pub name: String,
    /// RGB colour. Default `[200, 200, 200]`.
    #[serde(default = "default_color")]
    pub color: [u8; 3],
    /// Total mass in kg (give this or `density`).
    #[serde(default)]
    pub mass: Option<Real>,
    /// Density in kg/m³ (give this or `mass`).
    #[serde(default)]
    pub density: Option<Real>,
    /// Young's modulus in Pa (required).
    #[serde(default)]
    pub young_modulus: Option<Real>,
    /// Coefficient of restitution in (0, 1]. Default 1.
    #[serde(default = "default_restitution")]
    pub restitution: Real,
    /// Coulomb friction. Default none.
    #[serde(default)]
    pub friction: Friction,
    /// Dent threshold. Default none.
    #[serde(default)]
    pub dent: DentThreshold,
    /// Fracture threshold. Default none.
    #[serde(default)]
    pub fracture: FractureThreshold,
}

fn default_color() -> [u8; 3] {
    [200, 200, 200]
}

fn default_restitution() -> Real {
    1.0
}

impl MaterialBuilder {
    /// A builder with the defaults and no mass, density or modulus.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            color: default_color(),
            mass: None,
            density: None,
            young_modulus: None,
            restitution: default_restitution(),
            friction: Friction::NONE,
            dent: DentThreshold::None,
            fracture: FractureThreshold::None,
        }
    }

    /// RGB colour.
    pub fn color(mut self, rgb: [u8; 3]) -> Self {
        self.color = rgb;
        self
    }

    /// Total mass in kg.
    pub fn mass(mut self, kg: Real) -> Self {
        self.mass = Some(kg);
        self
    }

    /// Density in kg/m³.
    pub fn density(mut self, kg_per_m3: Real) -> Self {
        self.density = Some(kg_per_m3);
        self
    }

    /// Young's modulus in Pa.
    pub fn young_modulus(mut self, pascal: Real) -> Self {
        self.young_modulus = Some(pascal);
        self
    }

    /// Coefficient of restitution in (0, 1].
    pub fn restitution(mut self, e: Real) -> Self {
        self.restitution = e;
        self
    }

    /// Coulomb friction: static and kinetic coefficients (μ_k ≤ μ_s).
    pub fn friction(mut self, static_coefficient: Real, kinetic_coefficient: Real) -> Self {
        self.friction = Friction::new(static_coefficient, kinetic_coefficient);
        self
    }

    /// Dent threshold.
    pub fn dent(mut self, dent: DentThreshold) -> Self {
        self.dent = dent;
        self
    }

    /// Fracture threshold.
    pub fn fracture(mut self, fracture: FractureThreshold) -> Self {
        self.fracture = fracture;
        self
    }

    /// Validates and builds.
    ///
    /// An energy-based fracture threshold is checked against the dent strain once the lattice
    /// is known, by [`Material::check_thresholds`].
    ///
    /// # Errors
    /// [`CoreError::Missing`] without a modulus or without mass and density,
    /// [`CoreError::MassAndDensity`] with both, [`CoreError::NotFinite`] /
    /// [`CoreError::NotPositive`] for NaN, infinite, zero or negative numbers,
    /// [`CoreError::OutOfRange`] for a restitution outside (0, 1] or a friction coefficient
    /// below zero or μ_k > μ_s, and
    /// [`CoreError::FractureNotAboveDent`] when both thresholds are strains (a yield stress
    /// counts as the strain σ_y / Y) and the fracture strain is not larger.
    pub fn build(self) -> Result<Material, CoreError> {
        let mass = match (self.mass, self.density) {
            (Some(_), Some(_)) => return Err(CoreError::MassAndDensity),
            (None, None) => return Err(CoreError::Missing { field: "mass" }),
            (Some(m), None) => MassSpec::Mass(positive("mass", m)?),
            (None, Some(rho)) => MassSpec::Density(positive("density", rho)?),
        };
        let young_modulus = positive(
            "young_modulus",
            self.young_modulus.ok_or(CoreError::Missing {
                field: "young_modulus",
            })?,
        )?;
        let e = finite("restitution", self.restitution)?;
        if !(e > 0.0 && e <= 1.0) {
            return Err(CoreError::OutOfRange {
                field: "restitution",
                value: e,
                expected: "0 < e <= 1",
            });
        }
        self.friction.validate()?;
        match self.dent {
            DentThreshold::None => {}
            DentThreshold::Strain(s) => {
                positive("dent strain", s)?;
            }
            DentThreshold::YieldStress(s) => {
                positive("dent yield stress", s)?;
            }
        }
        match self.fracture {
            FractureThreshold::None => {}
            FractureThreshold::Strain(s) => {
                positive("fracture strain", s)?;
            }
            FractureThreshold::Energy(g) | FractureThreshold::Cohesive(g) => {
                positive("fracture energy", g)?;
            }
        }
        let material = Material {
            name: self.name,
            color: self.color,
            mass,
            young_modulus,
            restitution: e,
            friction: self.friction,
            dent: self.dent,
            fracture: self.fracture,
        };
        if let (Some(dent), FractureThreshold::Strain(fracture)) =
            (material.dent_strain(), material.fracture)
            && fracture <= dent
        {
            return Err(CoreError::FractureNotAboveDent { dent, fracture });
        }
        Ok(material)
    }
}

impl TryFrom<MaterialBuilder> for Material {
    type Error = CoreError;

    fn try_from(builder: MaterialBuilder) -> Result<Self, Self::Error> {
        builder.build()
    }
}

impl From<Material> for MaterialBuilder {
    fn from(m: Material) -> Self {
        let (mass, density) = match m.mass {
            MassSpec::Mass(kg) => (Some(kg), None),
            MassSpec::Density(rho) => (None, Some(rho)),
        };
        Self {
            name: m.name,
            color: m.color,
            mass,
            density,
            young_modulus: Some(m.young_modulus),
            restitution: m.restitution,
            friction: m.friction,
            dent: m.dent,
            fracture: m.fracture,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rubber() -> MaterialBuilder {
        Material::builder("rubber")
            .density(1100.0)
            .young_modulus(1e7)
    }

    #[test]
    fn valid_material_builds_with_defaults() {
        let m = rubber().build().unwrap();
        assert_eq!(m.restitution(), 1.0);
        assert_eq!(m.mass_spec(), MassSpec::Density(1100.0));
        assert_eq!(m.dent_strain(), None);
    }

    #[test]
    fn mass_and_density_exactly_one() {
        assert_eq!(
            rubber().mass(1.0).build().unwrap_err(),
            CoreError::MassAndDensity
        );
        assert_eq!(
            Material::builder("x")
                .young_modulus(1.0)
                .build()
                .unwrap_err(),
            CoreError::Missing { field: "mass" }
        );
        assert_eq!(
            Material::builder("x").mass(1.0).build().unwrap_err(),
            CoreError::Missing {
                field: "young_modulus"
            }
        );
    }

    #[test]
    fn bad_numbers_are_named() {
        let e = rubber().young_modulus(Real::NAN).build().unwrap_err();
        assert!(matches!(
            e,
            CoreError::NotFinite {
                field: "young_modulus",
                ..
            }
        ));
        let e = rubber().young_modulus(-1.0).build().unwrap_err();
        assert!(matches!(
            e,
            CoreError::NotPositive {
                field: "young_modulus",
                ..
            }
        ));
        let e = Material::builder("x")
            .density(-3.0)
            .young_modulus(1.0)
            .build()
            .unwrap_err();
        assert!(matches!(
            e,
            CoreError::NotPositive {
                field: "density",
                ..
            }
        ));
        for bad in [0.0, -0.1, 1.0 + 1e-12, Real::NAN] {
            let e = rubber().restitution(bad).build().unwrap_err();
            assert!(
                matches!(
                    e,
                    CoreError::OutOfRange {
                        field: "restitution",
                        ..
                    } | CoreError::NotFinite {
                        field: "restitution",
                        ..
                    }
                ),
                "{bad}: {e}"
            );
        }
        let e = rubber()
            .dent(DentThreshold::Strain(Real::NAN))
            .build()
            .unwrap_err();
        assert!(matches!(
            e,
            CoreError::NotFinite {
                field: "dent strain",
                ..
            }
        ));
        let e = rubber()
            .fracture(FractureThreshold::Energy(0.0))
            .build()
            .unwrap_err();
        assert!(matches!(
            e,
            CoreError::NotPositive {
                field: "fracture energy",
                ..
            }
        ));
    }

    #[test]
    fn fracture_must_exceed_dent() {
        let e = rubber()
            .dent(DentThreshold::Strain(0.1))
            .fracture(FractureThreshold::Strain(0.1))
            .build()
            .unwrap_err();
        assert_eq!(
            e,
            CoreError::FractureNotAboveDent {
                dent: 0.1,
                fracture: 0.1
            }
        );
        // A yield stress counts as σ_y / Y = 2e5 / 1e7 = 0.02.
        let e = rubber()
            .dent(DentThreshold::YieldStress(2e5))
            .fracture(FractureThreshold::Strain(0.01))
            .build()
            .unwrap_err();
        assert!(matches!(e, CoreError::FractureNotAboveDent { .. }));
        assert!(
            rubber()
                .dent(DentThreshold::Strain(0.05))
                .fracture(FractureThreshold::Strain(0.2))
                .build()
                .is_ok()
        );
    }

    #[test]
    fn fracture_energy_gives_the_lattice_strain() {
        // VALIDATION.md §5: 6 + 12 with k = 2El/5 gives s0 = sqrt(G/(1.8 E l)); 6 gives
        // s0 = sqrt(2 G / (E l)).
        let (g, y, l) = (50.0, 1e7, 2e-3);
        let m = rubber()
            .young_modulus(y)
            .fracture(FractureThreshold::Energy(g))
            .build()
            .unwrap();
        let s = m
            .fracture_strain(Stencil::FaceDiagonal, Dim::Three, l)
            .unwrap()
            .unwrap();
        assert!((s / (g / (1.8 * y * l)).sqrt() - 1.0).abs() < 1e-12);
        let s = m
            .fracture_strain(Stencil::Axis, Dim::Three, l)
            .unwrap()
            .unwrap();
        assert!((s / (2.0 * g / (y * l)).sqrt() - 1.0).abs() < 1e-12);
    }

    /// Issue 14: an energy-based fracture threshold below the dent strain was accepted
    /// silently; on a known lattice it is now `FractureNotAboveDent` with the derived strain.
    #[test]
    fn energy_fracture_below_the_dent_strain_is_rejected_on_a_lattice() {
        let (g, y, l) = (1.0, 1e6, 0.01);
        let m = rubber()
            .young_modulus(y)
            .dent(DentThreshold::YieldStress(1e4))
            .fracture(FractureThreshold::Energy(g))
            .build()
            .unwrap();
        let s0 = (g / (1.8 * y * l)).sqrt();
        match m.check_thresholds(Stencil::FaceDiagonal, Dim::Three, l) {
            Err(CoreError::FractureNotAboveDent { dent, fracture }) => {
                assert_eq!(dent, 1e4 / y);
                assert!((fracture / s0 - 1.0).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        // Finer cells raise the breaking strain above the dent strain.
        assert!(
            m.check_thresholds(Stencil::FaceDiagonal, Dim::Three, 1e-4)
                .is_ok()
        );
        // Without a dent there is nothing to exceed.
        let plain = rubber()
            .fracture(FractureThreshold::Energy(g))
            .build()
            .unwrap();
        assert!(plain.check_thresholds(Stencil::Axis, Dim::Two, l).is_ok());
        // A fracture energy that makes the strain overflow is named.
        let huge = rubber()
            .young_modulus(1e-300)
            .fracture(FractureThreshold::Energy(1e300))
            .build()
            .unwrap();
        assert!(matches!(
            huge.check_thresholds(Stencil::Axis, Dim::Three, 1.0),
            Err(CoreError::NotFinite { .. } | CoreError::NotPositive { .. })
        ));
    }

    #[test]
    fn serde_round_trip_validates() {
        let m = rubber().restitution(0.8).build().unwrap();
        let b: MaterialBuilder = m.clone().into();
        assert_eq!(Material::try_from(b).unwrap(), m);
        let mut bad: MaterialBuilder = m.into();
        bad.restitution = 2.0;
        assert!(Material::try_from(bad).is_err());
    }

    #[test]
    fn particle_mass_rules() {
        let m = Material::builder("m")
            .mass(2.0)
            .young_modulus(1.0)
            .build()
            .unwrap();
        assert_eq!(m.particle_mass(8, 0.1), 0.25);
        let d = rubber().build().unwrap();
        assert!((d.particle_mass(8, 0.1) - 1100.0 * 1e-3).abs() < 1e-12);
    }
}
