//! Measuring a two-body impact: contact time, peak force, largest approach, restitution.
//!
//! [`ImpactMeter`] follows two bodies through a run and measures, as acme's validation does
//! (VALIDATION.md §1.3):
//! - the contact time t_c, from the first step with a contact force to the first step without
//!   one after it (a later touch restarts the count from there);
//! - the peak force F_max, the largest contact force of a step;
//! - the largest approach δ_max of the two centres of mass along their line (the unit vector
//!   from a's centre to b's at the start), minus the `gap` between the surfaces at the start,
//!   so that it counts from first touch (it includes the bodies' vibration);
//! - the coefficient of restitution e: the separating speed of the centres of mass along that
//!   line at the end over the closing speed at the start.
//!
//! The force is [`StepReport::contact_force`], the sum of the normal contact forces between
//! all the bodies of the scene: with more than these two bodies touching it counts the others
//! too (a per-pair force is to replace it).
//!
//! ```
//! use acme_core::{Body, LatticeOptions, Material, Mode, Scene};
//! use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
//! use acme_sim::analysis::ImpactMeter;
//! use acme_sim::{SimConfig, Simulation};
//!
//! // Two rubber spheres, 5 cells across, 2 mm apart, meeting at 1 m/s.
//! let ball = |x: f64, v: f64| -> Result<Body, Box<dyn std::error::Error>> {
//!     let solid = Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), 0.05)?);
//!     let grid = solid.rasterize(&RasterOptions::with_cells(5))?;
//!     let rubber = Material::builder("rubber").density(1100.0).young_modulus(10e6).build()?;
//!     let mut body = Body::from_grid(&grid, &rubber, &LatticeOptions::for_mode(Mode::Modern))?;
//!     body.embed_surface(&solid.surface_patches(0.5 * grid.cell_size)?)?;
//!     body.set_velocity(Vector::new(v, 0.0, 0.0), Vector::ZERO)?;
//!     Ok(body)
//! };
//! let mut scene = Scene::with_extents(Dim::Three, (Vector::splat(-0.2), Vector::splat(0.2)))?;
//! let a = scene.insert(ball(-0.051, 0.5)?)?;
//! let b = scene.insert(ball(0.051, -0.5)?)?;
//! let mut sim = Simulation::new(scene, SimConfig::modern())?;
//! let mut meter = ImpactMeter::new(&sim, a, b, 0.002)?;
//! while sim.time() < 0.02 {
//!     let report = sim.step()?;
//!     meter.observe(&sim, &report)?;
//! }
//! let m = meter.finish(&sim)?;
//! assert!(m.contact_duration.is_some() && m.peak_force > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use acme_core::{Body, BodyHandle};
use acme_shape::{Real, Vector};

use super::{AnalysisError, HertzReference};
use crate::{Simulation, StepReport};

/// Follows two bodies through an impact; see the module docs for what it measures.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpactMeter {
    a: BodyHandle,
    b: BodyHandle,
    gap: Real,
    /// Unit vector from a's centre of mass to b's at the start.
    line: Vector,
    /// Distance of the centres along `line` at the start.
    start_distance: Real,
    /// Closing speed of the centres along `line` at the start.
    closing_speed: Real,
    contact_start: Option<Real>,
    contact_end: Option<Real>,
    peak_force: Real,
    /// Largest approach of the centres since the start, gap included.
    approach: Real,
    steps: u64,
}

/// What an [`ImpactMeter`] measured.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpactMeasurement {
    /// Contact time t_c (s); `None` while the contact has not both begun and ended.
    pub contact_duration: Option<Real>,
    /// Time of the first step with a contact force (s).
    pub contact_start: Option<Real>,
    /// Time of the first step without one after the last contact (s); `None` while touching.
    pub contact_end: Option<Real>,
    /// Largest contact force of a step (N); 0 without contact.
    pub peak_force: Real,
    /// Largest approach δ_max of the centres of mass from first touch (m).
    pub largest_approach: Real,
    /// Coefficient of restitution: separating speed now over closing speed at the start
    /// (negative while the bodies still approach).
    pub restitution: Real,
    /// Closing speed of the centres of mass along their line at the start (m/s).
    pub closing_speed: Real,
    /// Steps observed.
    pub steps: u64,
}

/// Relative errors `measured/reference − 1` of an [`ImpactMeasurement`] against Hertz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactErrors {
    /// Of the contact time; `None` without a complete contact.
    pub contact_duration: Option<Real>,
    /// Of the peak force.
    pub peak_force: Real,
    /// Of the largest approach.
    pub largest_approach: Real,
}

impl ImpactMeasurement {
    /// The relative errors against `reference`.
    #[must_use]
    pub fn compare(&self, reference: &HertzReference) -> ImpactErrors {
        let rel = |m: Real, r: Real| m / r - 1.0;
        ImpactErrors {
            contact_duration: self
                .contact_duration
                .map(|t| rel(t, reference.contact_duration)),
            peak_force: rel(self.peak_force, reference.peak_force),
            largest_approach: rel(self.largest_approach, reference.largest_approach),
        }
    }
}

impl ImpactMeasurement {
    /// The measurement beside `reference` as a printable table: contact duration (ms), peak
    /// force (N) and largest approach (mm), each measured, Hertz's and the error in per cent,
    /// then the restitution. One row per line, indented by two spaces.
    ///
    /// ```
    /// use acme_sim::analysis::{ElasticSphere, HertzReference, ImpactMeasurement};
    ///
    /// let rubber = ElasticSphere { radius: 0.05, young_modulus: 10e6, poisson: 0.25, density: 1100.0 };
    /// let hertz = HertzReference::identical_spheres(&rubber, 1.0)?;
    /// let m = ImpactMeasurement {
    ///     contact_duration: Some(1.02 * hertz.contact_duration),
    ///     contact_start: Some(0.0),
    ///     contact_end: Some(1.02 * hertz.contact_duration),
    ///     peak_force: hertz.peak_force,
    ///     largest_approach: hertz.largest_approach,
    ///     restitution: 1.0,
    ///     closing_speed: 1.0,
    ///     steps: 100,
    /// };
    /// let table = m.table(&hertz).to_string();
    /// assert!(table.contains("contact duration") && table.contains("+2.0%"));
    /// # Ok::<(), acme_sim::analysis::AnalysisError>(())
    /// ```
    #[must_use]
    pub fn table<'a>(&'a self, reference: &'a HertzReference) -> ImpactTable<'a> {
        ImpactTable {
            measured: self,
            reference,
        }
    }
}

/// An [`ImpactMeasurement`] beside Hertz, printed as a table; see
/// [`ImpactMeasurement::table`].
#[derive(Clone, Copy, Debug)]
pub struct ImpactTable<'a> {
    measured: &'a ImpactMeasurement,
    reference: &'a HertzReference,
}

impl std::fmt::Display for ImpactTable<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (m, h) = (self.measured, self.reference);
        writeln!(
            f,
            "  {:<22} {:>12} {:>12} {:>9}",
            "quantity", "measured", "Hertz", "error"
        )?;
        let rows = [
            (
                "contact duration",
                m.contact_duration.unwrap_or(Real::NAN),
                h.contact_duration,
                "ms",
                1e3,
            ),
            ("peak force", m.peak_force, h.peak_force, "N", 1.0),
            (
                "largest approach",
                m.largest_approach,
                h.largest_approach,
                "mm",
                1e3,
            ),
        ];
        for (name, measured, hertz, unit, scale) in rows {
            let error = 100.0 * (measured / hertz - 1.0);
            writeln!(
                f,
                "  {name:<22} {:>9.3} {unit:<2} {:>9.3} {unit:<2} {error:>+8.1}%",
                measured * scale,
                hertz * scale
            )?;
        }
        write!(
            f,
            "  {:<22} {:>12.4} {:>12}",
            "restitution e", m.restitution, "-"
        )
    }
}

/// A centre of mass and its velocity.
type Centre = (Vector, Vector);

fn centre(body: &Body) -> Centre {
    (body.centre_of_mass(), body.momentum() / body.total_mass())
}

impl ImpactMeter {
    /// A meter for bodies `a` and `b` of `sim`, whose surfaces are `gap` (m) apart now.
    ///
    /// # Errors
    /// [`AnalysisError::NoBody`] for a handle not in the scene; [`AnalysisError::InvalidParameter`]
    /// for `a == b`, a negative or non-finite gap, or coincident centres of mass;
    /// [`AnalysisError::NotApproaching`] unless the centres approach each other.
    pub fn new(
        sim: &Simulation,
        a: BodyHandle,
        b: BodyHandle,
        gap: Real,
    ) -> Result<Self, AnalysisError> {
        if a == b {
            return Err(AnalysisError::InvalidParameter {
                field: "b",
                reason: "must be another body than a".into(),
            });
        }
        if !(gap.is_finite() && gap >= 0.0) {
            return Err(AnalysisError::InvalidParameter {
                field: "gap",
                reason: format!("must be finite and not negative, got {gap}"),
            });
        }
        let mut meter = Self {
            a,
            b,
            gap,
            line: Vector::X,
            start_distance: 0.0,
            closing_speed: 0.0,
            contact_start: None,
            contact_end: None,
            peak_force: 0.0,
            approach: 0.0,
            steps: 0,
        };
        let ((xa, va), (xb, vb)) = meter.centres(sim)?;
        let d = xb - xa;
        let length = d.length();
        if !(length.is_finite() && length > 0.0) {
            return Err(AnalysisError::InvalidParameter {
                field: "b",
                reason: format!("its centre of mass must differ from a's (distance {length})"),
            });
        }
        // Divided, not multiplied by 1/length: a line along an axis is then exactly that
        // axis, and the measurement along it exactly the coordinate difference.
        meter.line = d / length;
        meter.start_distance = d.dot(meter.line);
        meter.closing_speed = (va - vb).dot(meter.line);
        if meter.closing_speed.is_nan() || meter.closing_speed <= 0.0 {
            return Err(AnalysisError::NotApproaching {
                closing_speed: meter.closing_speed,
            });
        }
        Ok(meter)
    }

    fn centres(&self, sim: &Simulation) -> Result<(Centre, Centre), AnalysisError> {
        let bodies = &sim.scene().bodies();
        let a = bodies.get(self.a).ok_or(AnalysisError::NoBody {
            role: "a",
            handle: self.a,
        })?;
        let b = bodies.get(self.b).ok_or(AnalysisError::NoBody {
            role: "b",
            handle: self.b,
        })?;
        Ok((centre(a), centre(b)))
    }

    /// Records the step `report` just did on `sim`.
    ///
    /// # Errors
    /// [`AnalysisError::NoBody`] when a body has left the scene.
    pub fn observe(&mut self, sim: &Simulation, report: &StepReport) -> Result<(), AnalysisError> {
        let ((xa, _), (xb, _)) = self.centres(sim)?;
        if report.contact_force > 0.0 {
            self.contact_start.get_or_insert(report.time);
            self.contact_end = None;
            self.peak_force = self.peak_force.max(report.contact_force);
        } else if self.contact_start.is_some() && self.contact_end.is_none() {
            self.contact_end = Some(report.time);
        }
        self.approach = self
            .approach
            .max(self.start_distance - (xb - xa).dot(self.line));
        self.steps += 1;
        Ok(())
    }

    /// Time of the first step with a contact force (s).
    #[must_use]
    pub fn contact_start(&self) -> Option<Real> {
        self.contact_start
    }

    /// Time of the first step without a contact force after the last contact (s); `None`
    /// before the contact or while it lasts.
    #[must_use]
    pub fn contact_end(&self) -> Option<Real> {
        self.contact_end
    }

    /// The measurement as of now (the restitution from the bodies' current velocities).
    ///
    /// # Errors
    /// [`AnalysisError::NoBody`] when a body has left the scene.
    pub fn finish(&self, sim: &Simulation) -> Result<ImpactMeasurement, AnalysisError> {
        let ((_, va), (_, vb)) = self.centres(sim)?;
        let contact_duration = match (self.contact_start, self.contact_end) {
            (Some(on), Some(off)) => Some(off - on),
            _ => None,
        };
        Ok(ImpactMeasurement {
            contact_duration,
            contact_start: self.contact_start,
            contact_end: self.contact_end,
            peak_force: self.peak_force,
            largest_approach: self.approach - self.gap,
            restitution: (vb - va).dot(self.line) / self.closing_speed,
            closing_speed: self.closing_speed,
            steps: self.steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SimConfig;
    use acme_core::{LatticeOptions, Material, Mode, Scene};
    use acme_shape::{Dim, RasterOptions, Solid, Sphere};

    /// Two rubber spheres, `cells` across, half a cell apart, meeting at 1 m/s along x.
    fn pair(cells: usize, mode: Mode) -> (Simulation, BodyHandle, BodyHandle, Real) {
        let r = 0.05;
        let gap = 0.5 * 2.0 * r / cells as Real;
        let ball = |x: Real, v: Real| {
            let solid = Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), r).unwrap());
            let grid = solid.rasterize(&RasterOptions::with_cells(cells)).unwrap();
            let m = Material::builder("rubber")
                .density(1100.0)
                .young_modulus(10e6)
                .build()
                .unwrap();
            let mut body = Body::from_grid(&grid, &m, &LatticeOptions::for_mode(mode)).unwrap();
            if mode == Mode::Modern {
                body.embed_surface(&solid.surface_patches(0.5 * grid.cell_size).unwrap())
                    .unwrap();
            }
            body.set_velocity(Vector::new(v, 0.0, 0.0), Vector::ZERO)
                .unwrap();
            body
        };
        let extent = Vector::new(3.0 * r, 1.5 * r, 1.5 * r);
        let mut scene = Scene::with_extents(Dim::Three, (-extent, extent)).unwrap();
        let a = scene.insert(ball(-(r + 0.5 * gap), 0.5)).unwrap();
        let b = scene.insert(ball(r + 0.5 * gap, -0.5)).unwrap();
        (
            Simulation::new(scene, SimConfig::for_mode(mode)).unwrap(),
            a,
            b,
            gap,
        )
    }

    /// The meter gives the same bits as the x-axis measurement the validation and the
    /// two_spheres example made by hand before it existed.
    #[test]
    fn meter_matches_the_hand_written_measurement_bit_for_bit() {
        let (mut sim, ha, hb, gap) = pair(9, Mode::Modern);
        let com = |sim: &Simulation| {
            let s = sim.scene();
            let (a, b) = (s.bodies().get(ha).unwrap(), s.bodies().get(hb).unwrap());
            (
                a.centre_of_mass().x,
                b.centre_of_mass().x,
                a.momentum().x / a.total_mass(),
                b.momentum().x / b.total_mass(),
            )
        };
        let mut meter = ImpactMeter::new(&sim, ha, hb, gap).unwrap();
        let (xa0, xb0, va0, vb0) = com(&sim);
        let (d0, v_before) = (xb0 - xa0, va0 - vb0);
        let (mut t_on, mut t_off): (Option<Real>, Option<Real>) = (None, None);
        let (mut peak, mut approach): (Real, Real) = (0.0, 0.0);
        while sim.time() < 0.02 {
            let rep = sim.step().unwrap();
            meter.observe(&sim, &rep).unwrap();
            if rep.contact_force > 0.0 {
                t_on.get_or_insert(rep.time);
                t_off = None;
                peak = peak.max(rep.contact_force);
            } else if t_on.is_some() && t_off.is_none() {
                t_off = Some(rep.time);
            }
            let (xa, xb, _, _) = com(&sim);
            approach = approach.max(d0 - (xb - xa));
        }
        let (_, _, va1, vb1) = com(&sim);
        let m = meter.finish(&sim).unwrap();
        assert!(
            t_on.is_some() && t_off.is_some(),
            "the spheres must touch and part"
        );
        assert_eq!(m.contact_duration, Some(t_off.unwrap() - t_on.unwrap()));
        assert_eq!(m.peak_force.to_bits(), peak.to_bits());
        assert_eq!(m.largest_approach.to_bits(), (approach - gap).to_bits());
        assert_eq!(m.restitution.to_bits(), ((vb1 - va1) / v_before).to_bits());
        assert_eq!(m.steps, sim.steps());
        let hertz = HertzReference::identical_spheres(
            &super::super::ElasticSphere {
                radius: 0.05,
                young_modulus: 10e6,
                poisson: 0.25,
                density: 1100.0,
            },
            1.0,
        )
        .unwrap();
        let err = m.compare(&hertz);
        assert_eq!(
            err.peak_force.to_bits(),
            (peak / hertz.peak_force - 1.0).to_bits()
        );
        assert!(err.contact_duration.is_some());
    }

    #[test]
    fn bad_input_is_named() {
        let (mut sim, a, b, gap) = pair(5, Mode::Classic);
        let field = |r: Result<ImpactMeter, AnalysisError>| match r {
            Err(AnalysisError::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(ImpactMeter::new(&sim, a, a, gap)), "b");
        assert_eq!(field(ImpactMeter::new(&sim, a, b, -1.0)), "gap");
        let apart = |sim: &mut Simulation, h, v| {
            let body = sim.scene_mut().get_mut(h).unwrap();
            body.set_velocity(Vector::new(v, 0.0, 0.0), Vector::ZERO)
                .unwrap();
        };
        apart(&mut sim, a, -0.5);
        apart(&mut sim, b, 0.5);
        assert!(matches!(
            ImpactMeter::new(&sim, a, b, gap),
            Err(AnalysisError::NotApproaching { .. })
        ));
        apart(&mut sim, a, 0.5);
        apart(&mut sim, b, -0.5);
        let meter = ImpactMeter::new(&sim, a, b, gap).unwrap();
        sim.scene_mut().remove(b);
        assert_eq!(
            meter.finish(&sim),
            Err(AnalysisError::NoBody {
                role: "b",
                handle: b
            })
        );
    }
}
