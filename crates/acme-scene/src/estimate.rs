//! When a run will end, before it runs: the scene's `end`, or sooner when `stop_after_contact`
//! stops it after the contact between bodies ends ([`Setup::estimate_end`]).
//!
//! The estimate follows the bodies along straight lines at their starting velocities: each
//! pair that approaches meets when the gap between them has closed at their closing speed,
//! and its contact lasts
//!
//! - for two 3D bodies that are spheres (every surface patch within 2 % of one distance from
//!   the centre of mass): Hertz's contact duration ([`HertzReference`]) from the bodies'
//!   masses, radii, Young's moduli and their stencils' Poisson's ratios;
//! - for other 3D bodies: Hertz's duration for the spheres that bound them (a rough figure);
//! - in 2D (plates one cell thick): a linear contact spring k = (π/4)·E*·l (E* the plane-stress
//!   modulus E₁E₂/(E₁ + E₂), l the thinner plate), t_c = π·√(m*/k). On
//!   examples/scenes/two_circles.ron it gives 10.4 ms against the run's 12.1 ms.
//!
//! Gravity, obstacles, holds and edits bend that straight-line motion: a scene with any of them
//! is not estimated (the estimate is its `end`, saying why).
//!
//! With `end_after`, the run ends a time after a named edit: after a timed edit that is exact;
//! after a triggered one the estimate is the latest end (the condition's `latest`), the
//! condition may come sooner.

use std::fmt;

use acme_core::{Body, BodyHandle};
use acme_shape::{Dim, Real, Vector};
use acme_sim::analysis::HertzReference;

use crate::Setup;
use crate::edit::{Due, Trigger};

/// How long a contact is expected to last, and by which model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactModel {
    /// Two spheres: Hertz's contact duration.
    HertzSpheres(HertzReference),
    /// Two 3D bodies that are not both spheres: Hertz for the spheres that bound them.
    HertzBoundingSpheres(HertzReference),
    /// Two 2D bodies: a linear contact spring.
    LinearPlates {
        /// The contact stiffness k = (π/4)·E*·l (N/m).
        stiffness: Real,
        /// The effective mass m₁m₂/(m₁ + m₂) (kg).
        effective_mass: Real,
    },
}

impl ContactModel {
    /// The contact duration this model gives (s).
    #[must_use]
    pub fn duration(&self) -> Real {
        match self {
            Self::HertzSpheres(h) | Self::HertzBoundingSpheres(h) => h.contact_duration,
            Self::LinearPlates {
                stiffness,
                effective_mass,
            } => std::f64::consts::PI * (effective_mass / stiffness).sqrt(),
        }
    }
}

impl fmt::Display for ContactModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::HertzSpheres(_) => f.write_str("Hertz's duration for two spheres"),
            Self::HertzBoundingSpheres(_) => f.write_str(
                "Hertz's duration for the spheres bounding the bodies (they are not spheres: rough)",
            ),
            Self::LinearPlates { .. } => {
                f.write_str("a 2D contact spring k = (π/4)·E*·l, t_c = π·√(m*/k)")
            }
        }
    }
}

/// One pair's expected contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEstimate {
    /// One body.
    pub a: BodyHandle,
    /// The other.
    pub b: BodyHandle,
    /// When they meet (s): the gap between their surfaces over their closing speed.
    pub start: Real,
    /// How long the contact lasts (s).
    pub duration: Real,
    /// The closing speed (m/s).
    pub speed: Real,
    /// The model of the duration.
    pub model: ContactModel,
    /// One of the bodies has the axis stencil, which has no shear stiffness: such bodies may
    /// not rebound (the thesis's 4-stencil discs of examples/scenes/two_circles_4stencil.ron
    /// stay in contact almost to the end), so the duration is then a lower bound.
    pub axis_stencil: bool,
}

impl ContactEstimate {
    /// When the contact ends (s).
    #[must_use]
    pub fn end(&self) -> Real {
        self.start + self.duration
    }
}

/// Why the estimate is the time it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndBasis {
    /// The scene has no `stop_after_contact`: the run goes to `end`.
    NoStopAfterContact,
    /// Gravity, obstacles, holds or edits change the bodies' motion: not estimated, `end`.
    NotStraight(&'static str),
    /// No pair of bodies approaches: no contact ends, the run goes to `end`.
    NoApproach,
    /// The contact is expected to end, and `stop_after_contact` to pass, before `end`.
    AfterContact,
    /// The contact (and `stop_after_contact` after it) is expected to outlast `end`.
    ContactOutlastsEnd,
    /// `end_after`: the run ends a time after an edit at a known time.
    AfterTimedEdit,
    /// `end_after`: the run ends a time after an edit that a condition triggers; the estimate
    /// is the latest it can end (the condition's `latest`, or `end`), the condition may come
    /// sooner.
    AfterTriggeredEdit,
}

/// When a run of a setup is expected to end, and why ([`Setup::estimate_end`]).
#[derive(Clone, Debug, PartialEq)]
pub struct EndEstimate {
    /// The expected end (s): at most the scene's `end`.
    pub time: Real,
    /// The scene's `end` (s).
    pub end: Real,
    /// The scene's `stop_after_contact` (s).
    pub stop_after_contact: Option<Real>,
    /// Why.
    pub basis: EndBasis,
    /// The first expected contact (whether or not it decides the end), if one is expected.
    pub first_contact: Option<ContactEstimate>,
    /// When the contact is expected to end (s): the first contact's end, or the last of the
    /// contacts that follow it within `stop_after_contact`; `None` when not estimated.
    pub contact_end: Option<Real>,
    /// Pairs of bodies expected to meet.
    pub pairs: usize,
}

impl fmt::Display for EndEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (t, end) = (self.time, self.end);
        match self.basis {
            EndBasis::NoStopAfterContact => write!(f, "end {end:e} s (the scene's `end`)")?,
            EndBasis::NotStraight(why) => write!(
                f,
                "end {end:e} s (the scene's `end`; `stop_after_contact` not estimated: {why})"
            )?,
            EndBasis::NoApproach => write!(
                f,
                "end {end:e} s (the scene's `end`: no pair of bodies approaches, so no contact \
                 ends)"
            )?,
            EndBasis::AfterContact => write!(
                f,
                "expected end {t:.4e} s, before the scene's `end` {end:e} s: the contact is \
                 expected to end at {:.4e} s and the run to stop `stop_after_contact` {:e} s \
                 after",
                self.contact_end.unwrap_or(t),
                self.stop_after_contact.unwrap_or(0.0)
            )?,
            EndBasis::ContactOutlastsEnd => write!(
                f,
                "end {end:e} s (the scene's `end`: the contact and `stop_after_contact` are \
                 expected to outlast it)"
            )?,
            EndBasis::AfterTimedEdit => write!(
                f,
                "expected end {t:.4e} s: `end_after` its edit, before the scene's `end` {end:e} s"
            )?,
            EndBasis::AfterTriggeredEdit => write!(
                f,
                "end at most {t:.4e} s: `end_after` an edit that a condition triggers (at its \
                 `latest`, or sooner once the condition holds; the scene's `end` is {end:e} s)"
            )?,
        }
        if let Some(c) = &self.first_contact {
            write!(
                f,
                "\n  first contact expected at {:.4e} s (gap over the closing speed {:.4} m/s), \
                 lasting {:.4e} s by {}",
                c.start, c.speed, c.duration, c.model
            )?;
            if c.axis_stencil {
                f.write_str(
                    " (a lower bound: a body of the axis stencil has no shear stiffness and may \
                     not rebound)",
                )?;
            }
            if self.pairs > 1 {
                write!(f, "; {} pairs are expected to meet", self.pairs)?;
            }
        }
        Ok(())
    }
}

/// A body seen from outside: where its centre is, how fast it goes, how far it reaches.
struct Outline {
    handle: BodyHandle,
    centre: Vector,
    velocity: Vector,
    mass: Real,
    /// The largest distance of the surface from the centre of mass (m).
    radius: Real,
    /// The surface lies within 2 % of `radius` everywhere (a sphere, or a disc in 2D).
    round: bool,
    young: Real,
    poisson: Option<Real>,
    cell: Real,
    axis: bool,
}

/// How far apart the surface's distances from the centre may be for a sphere (a fraction).
const ROUND: Real = 0.02;

impl Outline {
    fn of(handle: BodyHandle, body: &Body) -> Option<Self> {
        let n = body.particle_count();
        let mass = body.total_mass();
        if n == 0 || mass.is_nan() || mass <= 0.0 {
            return None;
        }
        let reference: Vector = (0..n)
            .map(|i| body.reference_position(i) * body.particles.mass[i])
            .sum::<Vector>()
            / mass;
        let patches = &body.surface.reference;
        let (near, far) = if patches.is_empty() {
            // No embedded surface (the bumper contact): the particles and half a cell.
            let far = (0..n)
                .map(|i| (body.reference_position(i) - reference).length())
                .fold(0.0, Real::max);
            (0.0, far + 0.5 * body.cell_size)
        } else {
            patches.iter().fold((Real::INFINITY, 0.0), |(lo, hi), p| {
                let d = (p.centroid - reference).length();
                (lo.min(d), Real::max(hi, d))
            })
        };
        Some(Self {
            handle,
            centre: body.centre_of_mass(),
            velocity: body.momentum() / mass,
            mass,
            radius: far,
            round: !patches.is_empty() && far - near <= ROUND * far,
            young: body.material.young_modulus(),
            poisson: body.options.stencil.poisson_ratio(body.dim).ok(),
            cell: body.cell_size,
            axis: body.options.stencil == acme_core::Stencil::Axis,
        })
    }
}

/// `x₁x₂/(x₁ + x₂)`.
fn series(a: Real, b: Real) -> Real {
    a * b / (a + b)
}

/// The contact of `a` and `b` if they approach.
fn contact(a: &Outline, b: &Outline, dim: Dim) -> Option<ContactEstimate> {
    let d = b.centre - a.centre;
    let distance = d.length();
    if distance.is_nan() || distance <= 0.0 {
        return None;
    }
    let speed = -(b.velocity - a.velocity).dot(d / distance);
    if !(speed > 0.0 && speed.is_finite()) {
        return None;
    }
    let gap = (distance - a.radius - b.radius).max(0.0);
    let m = series(a.mass, b.mass);
    let model = if dim == Dim::Two {
        ContactModel::LinearPlates {
            stiffness: std::f64::consts::PI / 4.0 * series(a.young, b.young) * a.cell.min(b.cell),
            effective_mass: m,
        }
    } else {
        let plane = |o: &Outline| o.young / (1.0 - o.poisson.unwrap_or(0.25).powi(2));
        let hertz = HertzReference::from_effective(
            m,
            series(a.radius, b.radius),
            series(plane(a), plane(b)),
            speed,
        )
        .ok()?;
        if a.round && b.round {
            ContactModel::HertzSpheres(hertz)
        } else {
            ContactModel::HertzBoundingSpheres(hertz)
        }
    };
    let duration = model.duration();
    duration.is_finite().then_some(ContactEstimate {
        a: a.handle,
        b: b.handle,
        start: gap / speed,
        duration,
        speed,
        model,
        axis_stencil: a.axis || b.axis,
    })
}

impl Setup {
    /// When the run of this setup is expected to end, and why: the scene's `end`, or, with
    /// `stop_after_contact`, `stop_after_contact` after the expected end of the contact
    /// between bodies when that comes first (the module doc of `estimate` gives the models:
    /// Hertz for two spheres, a stated fallback otherwise). `acme info` prints it.
    ///
    /// Contacts follow one another as one contact while each starts within
    /// `stop_after_contact` of the end of those before it (the run stops only once the bodies
    /// have been apart that long).
    ///
    /// ```
    /// use acme_scene::{EndBasis, SceneFile};
    ///
    /// let text = r#"Scene(
    ///     materials: [(name: "rubber", density: 1100, young_modulus: 1e7)],
    ///     bodies: [
    ///         (name: "a", material: "rubber", shape: Circle(centre: (-0.011, 0), radius: 0.01),
    ///          resolution: Cells(8), velocity: (1, 0, 0)),
    ///         (name: "b", material: "rubber", shape: Circle(centre: (0.011, 0), radius: 0.01),
    ///          resolution: Cells(8)),
    ///     ],
    ///     end: 1.0,
    ///     stop_after_contact: 1e-3,
    /// )"#;
    /// let estimate = SceneFile::from_str(text, "doc.ron")?.build()?.estimate_end();
    /// assert_eq!(estimate.basis, EndBasis::AfterContact);
    /// assert!(estimate.time < 0.01, "{estimate}");
    /// # Ok::<(), acme_scene::SceneError>(())
    /// ```
    #[must_use]
    pub fn estimate_end(&self) -> EndEstimate {
        let mut estimate = self.contact_end_estimate();
        let Some(after) = &self.end_after else {
            return estimate;
        };
        let Some(edit) = self
            .edits
            .iter()
            .find(|e| e.name.as_deref() == Some(after.edit.as_str()))
        else {
            return estimate;
        };
        let (at, basis) = match edit.due {
            Due::At(t) => (t, EndBasis::AfterTimedEdit),
            Due::When(Trigger::Settled { latest, .. }) => (
                latest.unwrap_or(self.end_time),
                EndBasis::AfterTriggeredEdit,
            ),
        };
        let t = at + after.time;
        if t < estimate.time {
            estimate.time = t;
            estimate.basis = basis;
        }
        estimate
    }

    /// The estimate from the scene's `end` and `stop_after_contact` alone.
    fn contact_end_estimate(&self) -> EndEstimate {
        let sim = &self.simulation;
        let mut estimate = EndEstimate {
            time: self.end_time,
            end: self.end_time,
            stop_after_contact: self.stop_after_contact,
            basis: EndBasis::NoStopAfterContact,
            first_contact: None,
            contact_end: None,
            pairs: 0,
        };
        let bent = if sim.config().gravity != Vector::ZERO {
            Some("gravity bends the bodies' paths")
        } else if !sim.obstacles().is_empty() {
            Some("obstacles turn the bodies back")
        } else if !sim.hold_reactions().is_empty() {
            Some("held particles move on their own paths")
        } else if !self.edits.is_empty() {
            Some("edits change the bodies while the run goes")
        } else {
            None
        };
        let outlines: Vec<Outline> = sim
            .scene()
            .iter()
            .filter_map(|(h, b)| Outline::of(h, b))
            .collect();
        let mut contacts: Vec<ContactEstimate> = Vec::new();
        if bent.is_none() {
            for (i, a) in outlines.iter().enumerate() {
                for b in &outlines[i + 1..] {
                    contacts.extend(contact(a, b, sim.scene().dim()));
                }
            }
        }
        contacts.sort_by(|x, y| x.start.total_cmp(&y.start));
        estimate.first_contact = contacts.first().copied();
        estimate.pairs = contacts.len();
        let Some(delay) = self.stop_after_contact else {
            return estimate;
        };
        if let Some(why) = bent {
            estimate.basis = EndBasis::NotStraight(why);
            return estimate;
        }
        let Some(first) = contacts.first() else {
            estimate.basis = EndBasis::NoApproach;
            return estimate;
        };
        let mut ended = first.end();
        for c in &contacts[1..] {
            if c.start > ended + delay {
                break;
            }
            ended = ended.max(c.end());
        }
        estimate.contact_end = Some(ended);
        if ended + delay < self.end_time {
            estimate.time = ended + delay;
            estimate.basis = EndBasis::AfterContact;
        } else {
            estimate.basis = EndBasis::ContactOutlastsEnd;
        }
        estimate
    }
}
