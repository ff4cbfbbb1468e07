//! Building a scene document into a simulation and what its run needs: [`Setup`].

use acme_collide::{MeshObstacle, Obstacle};
use acme_core::{Body, BodyBuilder, Friction, MassSpec, Material, Mode, Resolution, Scene};
use acme_io::{FrameFields, FrameFormats, FrameSchedule, GifOptions, PngOptions, RecorderOptions};
use acme_shape::{Dim, FillMethod, Real, Solid, Vector};
use acme_sim::analysis::accuracy::{AccuracyTarget, ErrorModel, ImpactQuantity, ResolutionChoice};
use acme_sim::analysis::{ElasticSphere, HertzReference};
use acme_sim::{ContactModel, FrictionPair, PrescribedMotion, SimConfig, Simulation, TimestepRule};

use crate::SceneFile;
use crate::document::{
    BodyEntry, ConfigEntry, ContactEntry, EditAction, FillEntry, FramesEntry, FrictionEntry,
    ImageEntry, MotionEntry, ObstacleEntry, ObstacleShapeEntry, ParticlesEntry, PlaceEntry,
    QuantityEntry, ReportEntry, ResolutionEntry, TimestepEntry, TriggerEntry,
};
use crate::edit::{Due, Edit, Names, Place, ScheduledEdit, Trigger};
use crate::error::{Cause, SceneError};
use crate::parse::Origin;
use crate::path::FieldPath;
use crate::run::Report;
use crate::shape::ShapeEntry;
use crate::shape::v3;

/// A built scene: the simulation with its bodies, obstacles and holds, and what its run needs
/// (end time, frames, reports, edits). [`Run::new`](crate::Run::new) runs it; a caller may
/// change any of it first (the end time for `--until`, the recorder's progress bar).
pub struct Setup {
    /// The simulation, at t = 0.
    pub simulation: Simulation,
    /// The bodies and obstacles by name.
    pub names: Names,
    /// The simulated time the run ends at (s).
    pub end_time: Real,
    /// The run stops this long (s) after the contact between bodies ends, if that is sooner
    /// than `end_time`; `None`: it goes to `end_time`.
    pub stop_after_contact: Option<Real>,
    /// The frames and pictures to write; `None` for none.
    pub frames: Option<FrameSetup>,
    /// What the summary reports, in order.
    pub reports: Vec<Report>,
    /// The edits: those due at a time in order of time, then those a condition triggers in
    /// file order.
    pub edits: Vec<ScheduledEdit>,
    /// The run ends this long after the named edit is applied (if sooner than `end_time`).
    pub end_after: Option<EndAfter>,
    /// The scene's one-line description.
    pub description: Option<String>,
    /// The scene file's name (errors of the run name it).
    pub file: String,
    /// The bodies whose resolution an accuracy target chose (`Accuracy` in the file), by
    /// name, with what was chosen and the error the model expects.
    pub accuracy: Vec<(String, ResolutionChoice)>,
}

/// The end of a run measured from an edit: `time` (s) after the edit named `edit` is applied.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EndAfter {
    /// The edit's name.
    pub edit: String,
    /// How long after it the run ends (s).
    pub time: Real,
}

/// The frames a run writes.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSetup {
    /// Schedule and formats (the end time set, no progress bar: a caller may add one).
    pub options: RecorderOptions,
    /// The pictures of the end state: file name and drawing options.
    pub pictures: Vec<(String, PngOptions)>,
}

/// Turns entry errors into scene errors that name the file, line, column and path.
struct Ctx<'a> {
    origin: &'a Origin,
}

impl Ctx<'_> {
    fn invalid(&self, path: &FieldPath, reason: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            at: self.origin.at(path),
            path: path.to_string(),
            reason: reason.into(),
        }
    }

    fn refused(&self, path: &FieldPath, cause: impl Into<Cause>) -> SceneError {
        SceneError::Build {
            at: self.origin.at(path),
            path: path.to_string(),
            source: Box::new(cause.into()),
        }
    }
}

fn friction(f: &FrictionEntry) -> Friction {
    Friction::new(f.static_coefficient, f.kinetic_coefficient)
}

fn motion(m: &MotionEntry) -> PrescribedMotion {
    match m {
        MotionEntry::Static => PrescribedMotion::Static,
        MotionEntry::Velocity(v) => PrescribedMotion::Velocity(v3(*v)),
        MotionEntry::Keyframes(k) => {
            PrescribedMotion::Keyframes(k.iter().map(|&(t, d)| (t, v3(d))).collect())
        }
    }
}

fn png_options(image: Option<&ImageEntry>, default: PngOptions) -> PngOptions {
    let mut o = default;
    if let Some(i) = image {
        (o.width, o.height, o.view) = (i.width, i.height, i.view);
        (o.point_radius_px, o.background, o.outline) = (i.point_radius_px, i.background, i.outline);
    }
    o
}

impl ConfigEntry {
    fn build(&self, ctx: &Ctx<'_>, path: &FieldPath) -> Result<SimConfig, SceneError> {
        let mut c = SimConfig::for_mode(self.mode);
        if let Some(i) = self.integrator {
            c.integrator = i;
        }
        if let Some(t) = self.timestep {
            c.timestep = match t {
                TimestepEntry::Displacement { trial, rho } => {
                    TimestepRule::Displacement { trial, rho }
                }
                TimestepEntry::Stable { rho, safety } => TimestepRule::Stable { rho, safety },
                TimestepEntry::Fixed(dt) => TimestepRule::Fixed(dt),
                TimestepEntry::FixedUnchecked(dt) => TimestepRule::FixedUnchecked(dt),
            };
        }
        if let Some(contact) = self.contact {
            c.contact = match contact {
                ContactEntry::Bumper { tolerance } => ContactModel::Bumper { tolerance },
                ContactEntry::Surface { beta } => ContactModel::Surface { beta },
            };
        }
        if !self.dissipation {
            for (field, given) in [
                ("damping", self.damping.is_some()),
                ("internal_damping", self.internal_damping.is_some()),
            ] {
                if given {
                    return Err(ctx.invalid(
                        &path.field(field),
                        "`dissipation: false` turns every dissipation off: leave this out, or \
                         drop `dissipation: false`",
                    ));
                }
            }
            c = c.without_dissipation();
        }
        if let Some(d) = self.damping {
            c.damping = d;
        }
        if let Some(d) = self.internal_damping {
            c.internal_damping = d;
        }
        c.friction_pairs = self
            .friction_pairs
            .iter()
            .map(|p| FrictionPair {
                a: p.a.clone(),
                b: p.b.clone(),
                friction: friction(&p.friction),
            })
            .collect();
        c.gravity = v3(self.gravity);
        if let Some(s) = self.skip_unaffected {
            c.skip_unaffected = s;
        }
        if let Some(b) = self.energy_blowup {
            c.energy_blowup = b;
        }
        if let Some(b) = self.energy_balance {
            c.energy_balance = b;
        }
        if let Some(v) = self.voxels_per_axis {
            c.voxels_per_axis = v;
        }
        Ok(c)
    }
}

/// The materials by name.
struct Materials(Vec<(String, Material)>);

impl Materials {
    fn get(&self, ctx: &Ctx<'_>, path: &FieldPath, name: &str) -> Result<&Material, SceneError> {
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, m)| m)
            .ok_or_else(|| {
                let known: Vec<&str> = self.0.iter().map(|(n, _)| n.as_str()).collect();
                ctx.invalid(
                    path,
                    format!(
                        "no material is named `{name}`: expected one of the `materials` ({})",
                        if known.is_empty() {
                            "there are none".to_owned()
                        } else {
                            known.join(", ")
                        }
                    ),
                )
            })
    }
}

/// A body of the document as an elastic sphere, for accuracy targets.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SphereBody {
    centre: Vector,
    velocity: Vector,
    sphere: ElasticSphere,
}

impl BodyEntry {
    /// The body as an elastic sphere: one `Sphere` or `NurbsSphere` shell and a material given
    /// by density (the lattice's ν = 1/4); `None` for any other body.
    fn as_sphere(
        &self,
        ctx: &Ctx<'_>,
        path: &FieldPath,
        materials: &Materials,
    ) -> Option<SphereBody> {
        let shell = match (&self.shape, self.shells.as_slice()) {
            (Some(s), []) | (None, [s]) => s,
            _ => return None,
        };
        let (centre, radius) = match shell {
            ShapeEntry::Sphere { centre, radius } | ShapeEntry::NurbsSphere { centre, radius } => {
                (v3(*centre), *radius)
            }
            _ => return None,
        };
        let material = materials
            .get(ctx, &path.field("material"), &self.material)
            .ok()?;
        let MassSpec::Density(density) = material.mass_spec() else {
            return None;
        };
        Some(SphereBody {
            centre: centre + self.offset.map_or(Vector::ZERO, v3),
            velocity: v3(self.velocity),
            sphere: ElasticSphere {
                radius,
                young_modulus: material.young_modulus(),
                poisson: 0.25,
                density,
            },
        })
    }

    /// The resolution for an accuracy target: the finest over the approaching partners.
    fn accuracy_cells(
        &self,
        ctx: &Ctx<'_>,
        path: &FieldPath,
        materials: &Materials,
        partners: &[Option<SphereBody>],
        quantity: QuantityEntry,
        tolerance: Real,
    ) -> Result<ResolutionChoice, SceneError> {
        let me = self.as_sphere(ctx, path, materials).ok_or_else(|| {
            ctx.invalid(
                path,
                "an accuracy target needs a 3D body of one sphere shell whose material gives a \
                 density (the error laws are measured for sphere impacts)",
            )
        })?;
        let quantity = match quantity {
            QuantityEntry::ContactDuration => ImpactQuantity::ContactDuration,
            QuantityEntry::PeakForce => ImpactQuantity::PeakForce,
            QuantityEntry::Approach => ImpactQuantity::Approach,
        };
        let target = AccuracyTarget::new(quantity, tolerance).map_err(|e| ctx.refused(path, e))?;
        let model = ErrorModel::measured();
        let mut finest: Option<ResolutionChoice> = None;
        for other in partners.iter().flatten() {
            let d = other.centre - me.centre;
            if d.length() == 0.0 {
                continue;
            }
            // The closing speed along the line of centres.
            let closing = -(other.velocity - me.velocity).dot(d.normalize());
            if closing.is_nan() || closing <= 0.0 {
                continue;
            }
            let hertz = HertzReference::two_spheres(&me.sphere, &other.sphere, closing)
                .map_err(|e| ctx.refused(path, e))?;
            let choice = model
                .resolution_for(&target, &hertz, me.sphere.radius)
                .map_err(|e| ctx.refused(path, e))?;
            if finest.is_none_or(|f| choice.cells_per_radius > f.cells_per_radius) {
                finest = Some(choice);
            }
        }
        finest.ok_or_else(|| {
            ctx.invalid(
                path,
                "no sphere approaches this body at the start: an accuracy target needs an \
                 impact to size (give Cells or CellSize instead)",
            )
        })
    }

    /// The builder of this body.
    fn builder(
        &self,
        ctx: &Ctx<'_>,
        path: &FieldPath,
        materials: &Materials,
        dim: Dim,
        partners: &[Option<SphereBody>],
    ) -> Result<(BodyBuilder, Option<ResolutionChoice>), SceneError> {
        let named = materials.get(ctx, &path.field("material"), &self.material)?;
        let recoloured;
        let material = match self.color {
            None => named,
            Some(c) => {
                recoloured = acme_core::MaterialBuilder::from(named.clone())
                    .color(c)
                    .build()
                    .map_err(|e| ctx.refused(&path.field("color"), e))?;
                &recoloured
            }
        };
        let offset = self.offset.map(v3);
        let shells = match (&self.shape, self.shells.is_empty()) {
            (Some(shape), true) => vec![(path.field("shape"), shape)],
            (None, false) => self
                .shells
                .iter()
                .enumerate()
                .map(|(i, s)| (path.field("shells").index(i), s))
                .collect(),
            (Some(_), false) => {
                return Err(ctx.invalid(
                    &path.field("shells"),
                    "give `shape` (one shell) or `shells` (several), not both",
                ));
            }
            (None, true) => {
                return Err(ctx.invalid(
                    path,
                    "a body needs `shape` (one shell) or `shells` (several)",
                ));
            }
        };
        let mut built = Vec::with_capacity(shells.len());
        for (p, shape) in shells {
            if shape.is_planar() != (dim == Dim::Two) {
                return Err(ctx.invalid(
                    &p,
                    format!(
                        "a {} shape in a {} scene",
                        if shape.is_planar() { "2D" } else { "3D" },
                        if dim == Dim::Two { "2D" } else { "3D" }
                    ),
                ));
            }
            built.push(
                shape
                    .shell(offset, &ctx.origin.dir)
                    .map_err(|e| ctx.refused(&p, e))?,
            );
        }
        let solid = if built.len() == 1 {
            Solid::from_shell(built.remove(0))
        } else {
            Solid::new(built).map_err(|e| ctx.refused(&path.field("shells"), e))?
        };
        let mut chosen = None;
        let mut b = Body::builder(&solid, material)
            .velocity(v3(self.velocity))
            .spin(v3(self.spin));
        b = match self.resolution {
            Some(ResolutionEntry::Cells(n)) => b.resolution(Resolution::Cells(n)),
            Some(ResolutionEntry::CellSize(l)) => b.resolution(Resolution::CellSize(l)),
            Some(ResolutionEntry::Accuracy {
                quantity,
                tolerance,
            }) => {
                let p = path.field("resolution");
                let choice =
                    self.accuracy_cells(ctx, &p, materials, partners, quantity, tolerance)?;
                chosen = Some(choice);
                b.resolution(Resolution::Cells(2 * choice.cells_per_radius))
            }
            None => b,
        };
        if let Some(fill) = self.fill {
            b = b.fill(match fill {
                FillEntry::ScanParity => FillMethod::ScanParity,
                FillEntry::SeedFill => FillMethod::SeedFill,
            });
        }
        if let Some(name) = &self.name {
            b = b.name(name.clone());
        }
        if let Some(s) = self.stencil {
            b = b.stencil(s);
        }
        if let Some(s) = self.surface_correction {
            b = b.surface_correction(s);
        }
        Ok((b, chosen))
    }

    /// The name the body gets: its own or its material's.
    fn body_name(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.material)
    }
}

/// The obstacle, its motion and its friction.
type ObstacleParts = (Option<String>, Obstacle, PrescribedMotion, Option<Friction>);

/// The placement of an obstacle entry, checked (the gap finite; a half-space facing the
/// bodies is checked when it is placed).
fn place(
    entry: Option<&PlaceEntry>,
    ctx: &Ctx<'_>,
    path: &FieldPath,
) -> Result<Option<Place>, SceneError> {
    let Some(p) = entry else { return Ok(None) };
    let (above, axis, gap) = match *p {
        PlaceEntry::Above { axis, gap } => (true, axis, gap),
        PlaceEntry::Below { axis, gap } => (false, axis, gap),
    };
    if !gap.is_finite() {
        return Err(ctx.invalid(
            &path.field("gap"),
            format!("the gap must be finite (m), got {gap}"),
        ));
    }
    Ok(Some(Place {
        above,
        axis: axis.index(),
        gap,
    }))
}

impl ObstacleEntry {
    fn parts(&self, ctx: &Ctx<'_>, path: &FieldPath) -> Result<ObstacleParts, SceneError> {
        let shape_path = path.field("shape");
        let mesh = |vertices: Vec<Vector>, triangles: &[[u32; 3]]| {
            MeshObstacle::new(&vertices, triangles)
                .map(|m| Obstacle::TriMesh(Box::new(m)))
                .map_err(|e| ctx.refused(&shape_path, e))
        };
        let obstacle = match &self.shape {
            ObstacleShapeEntry::HalfSpace { point, normal } => Obstacle::HalfSpace {
                point: v3(*point),
                normal: v3(*normal),
            },
            ObstacleShapeEntry::Box {
                centre,
                half_extents,
                rotation,
            } => match rotation {
                None => Obstacle::aabb(v3(*centre), v3(*half_extents)),
                Some(q) => Obstacle::Cuboid {
                    centre: v3(*centre),
                    half_extents: v3(*half_extents),
                    rotation: glam::DQuat::from_array(*q),
                },
            },
            ObstacleShapeEntry::Ball { centre, radius } => Obstacle::Ball {
                centre: v3(*centre),
                radius: *radius,
            },
            ObstacleShapeEntry::Mesh {
                vertices,
                triangles,
            } => {
                let mut tris = Vec::with_capacity(triangles.len());
                for (i, t) in triangles.iter().enumerate() {
                    let &[a, b, c] = t.as_slice() else {
                        return Err(ctx.invalid(
                            &shape_path.field("triangles").index(i),
                            format!("a triangle has three vertex indices, not {}", t.len()),
                        ));
                    };
                    tris.push([a, b, c]);
                }
                mesh(vertices.iter().map(|v| v3(*v)).collect(), &tris)?
            }
            ObstacleShapeEntry::MeshFile { path: file } => {
                let (vertices, faces) = crate::mesh_file::read(&ctx.origin.dir.join(file))
                    .map_err(|e| ctx.refused(&shape_path, e))?;
                // Fans: an OBJ polygon face becomes triangles around its first vertex.
                let mut triangles = Vec::new();
                for f in &faces {
                    for k in 1..f.len().saturating_sub(1) {
                        triangles.push([f[0], f[k], f[k + 1]]);
                    }
                }
                mesh(vertices, &triangles)?
            }
        };
        Ok((
            self.name.clone(),
            obstacle,
            motion(&self.motion),
            self.friction.as_ref().map(friction),
        ))
    }
}

/// Adds an obstacle with its motion and friction to `sim`; returns its index.
pub(crate) fn add_obstacle(
    sim: &mut Simulation,
    (_, obstacle, motion, friction): ObstacleParts,
) -> Result<usize, Cause> {
    let i = match motion {
        PrescribedMotion::Static => sim.add_obstacle(obstacle)?,
        m => sim.add_moving_obstacle(obstacle, m)?,
    };
    if let Some(f) = friction {
        sim.set_obstacle_friction(i, f)?;
    }
    Ok(i)
}

impl SceneFile {
    /// Builds the scene: the simulation with its bodies (inserted in order, named), obstacles
    /// and holds under the configuration, and the end time, frames, reports and edits of its
    /// run.
    ///
    /// # Errors
    /// [`SceneError::Invalid`] for an entry that does not fit the rest (an unknown material or
    /// body, two resolutions, a 2D shape in a 3D scene, an end time that is not positive, ...)
    /// and [`SceneError::Build`] for one the acme API refused (its error inside); both name
    /// the file, the line and column of the entry, and its field path.
    pub fn build(&self) -> Result<Setup, SceneError> {
        let ctx = Ctx {
            origin: &self.origin,
        };
        let root = FieldPath::root();
        let mut materials = Materials(Vec::new());
        for (i, m) in self.materials.iter().enumerate() {
            let path = root.field("materials").index(i);
            if materials.0.iter().any(|(n, _)| *n == m.name) {
                return Err(ctx.invalid(
                    &path.field("name"),
                    format!("a second material named `{}`: names must differ", m.name),
                ));
            }
            let mut b = Material::builder(m.name.clone())
                .dent(m.dent)
                .fracture(m.fracture);
            b.color = m.color.unwrap_or(b.color);
            b.mass = m.mass;
            b.density = m.density;
            b.young_modulus = m.young_modulus;
            b.restitution = m.restitution.unwrap_or(b.restitution);
            b.friction = m.friction.as_ref().map_or(b.friction, friction);
            let material = b.build().map_err(|e| ctx.refused(&path, e))?;
            materials.0.push((m.name.clone(), material));
        }

        let dim = match (self.dim, self.first_shape_planar()) {
            (None, planar) => {
                if planar == Some(true) {
                    Dim::Two
                } else {
                    Dim::Three
                }
            }
            (Some(2), _) => Dim::Two,
            (Some(3), _) => Dim::Three,
            (Some(d), _) => {
                return Err(ctx.invalid(&root.field("dim"), format!("expected 2 or 3, got {d}")));
            }
        };
        let config = self.config.build(&ctx, &root.field("config"))?;
        let mode = config.mode;
        let scene = match self.extents {
            None => Scene::new(dim),
            Some((lo, hi)) => Scene::with_extents(dim, (v3(lo), v3(hi)))
                .map_err(|e| ctx.refused(&root.field("extents"), e))?,
        };
        let mut sim = Simulation::new(scene, config).map_err(|e| {
            // Classic mode's voxel grid needs the scene box: that is the `extents` entry.
            let field = match &e {
                acme_sim::SimError::InvalidParameter { field, .. } if *field == "scene.extents" => {
                    "extents"
                }
                _ => "config",
            };
            ctx.refused(&root.field(field), e)
        })?;

        let mut names = Names::default();
        let partners = self.sphere_bodies(&ctx, &root, &materials);
        let mut accuracy = Vec::new();
        for (i, b) in self.bodies.iter().enumerate() {
            let path = root.field("bodies").index(i);
            let mut others = partners.clone();
            others[i] = None;
            let (builder, chosen) = b.builder(&ctx, &path, &materials, dim, &others)?;
            if let Some(choice) = chosen {
                accuracy.push((b.body_name().to_owned(), choice));
            }
            let h = sim.add_body(&builder).map_err(|e| ctx.refused(&path, e))?;
            names.add_body(b.body_name(), h);
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            let path = root.field("obstacles").index(i);
            let mut parts = o.parts(&ctx, &path)?;
            if let Some(p) = place(o.place.as_ref(), &ctx, &path.field("place"))? {
                parts.1 = p
                    .apply(&parts.1, &sim)
                    .map_err(|reason| ctx.invalid(&path.field("place"), reason))?;
            }
            let name = parts.0.clone();
            let index = add_obstacle(&mut sim, parts).map_err(|e| ctx.refused(&path, e))?;
            if let Some(name) = name {
                names.add_obstacle(&name, index);
            }
        }
        for (i, h) in self.holds.iter().enumerate() {
            let path = root.field("holds").index(i);
            let handle = names
                .body(&h.body)
                .map_err(|reason| ctx.invalid(&path.field("body"), reason))?;
            let particles: Vec<u32> = {
                let body = sim.scene().get(handle).ok_or_else(|| {
                    ctx.invalid(&path.field("body"), "the body is not in the scene")
                })?;
                match &h.particles {
                    ParticlesEntry::All => (0..body.particle_count() as u32).collect(),
                    ParticlesEntry::Indices(list) => list.clone(),
                    ParticlesEntry::Within { min, max } => {
                        let (lo, hi) = (v3(*min), v3(*max));
                        (0..body.particle_count())
                            .filter(|&p| {
                                let x = body.particles.position[p];
                                x.cmpge(lo).all() && x.cmple(hi).all()
                            })
                            .map(|p| p as u32)
                            .collect()
                    }
                }
            };
            sim.hold(handle, &particles, motion(&h.motion))
                .map_err(|e| ctx.refused(&path.field("particles"), e))?;
        }

        let end = self.end;
        if !(end.is_finite() && end > 0.0) {
            return Err(ctx.invalid(
                &root.field("end"),
                format!("the end time must be positive and finite (s), got {end}"),
            ));
        }
        if let Some(delay) = self.stop_after_contact
            && !(delay.is_finite() && delay >= 0.0)
        {
            return Err(ctx.invalid(
                &root.field("stop_after_contact"),
                format!(
                    "the time after the contact must be finite and not negative (s), got {delay}"
                ),
            ));
        }
        let frames = self
            .frames
            .as_ref()
            .map(|f| frame_setup(f, end, &ctx, &root.field("frames")))
            .transpose()?;
        let reports = self
            .report
            .iter()
            .enumerate()
            .map(|(i, r)| report(r, &names, &ctx, &root.field("report").index(i)))
            .collect::<Result<_, _>>()?;
        let edits = self.edits(&ctx, &materials, dim, mode, &names, &partners)?;
        let end_after = match &self.end_after {
            None => None,
            Some(a) => {
                let path = root.field("end_after");
                if !edits
                    .iter()
                    .any(|e| e.name.as_deref() == Some(a.edit.as_str()))
                {
                    let known: Vec<String> = edits
                        .iter()
                        .filter_map(|e| e.name.as_ref().map(|n| format!("`{n}`")))
                        .collect();
                    return Err(ctx.invalid(
                        &path.field("edit"),
                        format!(
                            "no edit is named `{}`: expected one of the edits' names ({})",
                            a.edit,
                            if known.is_empty() {
                                "none has a `name`".to_owned()
                            } else {
                                known.join(", ")
                            }
                        ),
                    ));
                }
                if !(a.time.is_finite() && a.time >= 0.0) {
                    return Err(ctx.invalid(
                        &path.field("time"),
                        format!(
                            "the time after the edit must be finite and not negative (s), got {}",
                            a.time
                        ),
                    ));
                }
                Some(EndAfter {
                    edit: a.edit.clone(),
                    time: a.time,
                })
            }
        };
        Ok(Setup {
            simulation: sim,
            names,
            end_time: end,
            stop_after_contact: self.stop_after_contact,
            frames,
            reports,
            edits,
            end_after,
            description: self.description.clone(),
            file: self.origin.name.clone(),
            accuracy,
        })
    }

    /// Whether the first body's first shape is planar (`None` without bodies or shapes).
    fn first_shape_planar(&self) -> Option<bool> {
        let b = self.bodies.first()?;
        b.shape
            .as_ref()
            .or(b.shells.first())
            .map(crate::shape::ShapeEntry::is_planar)
    }

    /// The document's bodies as elastic spheres where they are ones (3D only), for accuracy
    /// targets.
    fn sphere_bodies(
        &self,
        ctx: &Ctx<'_>,
        root: &FieldPath,
        materials: &Materials,
    ) -> Vec<Option<SphereBody>> {
        self.bodies
            .iter()
            .enumerate()
            .map(|(i, b)| b.as_sphere(ctx, &root.field("bodies").index(i), materials))
            .collect()
    }

    /// The edits, checked and their bodies built, in order of time (stable).
    fn edits(
        &self,
        ctx: &Ctx<'_>,
        materials: &Materials,
        dim: Dim,
        mode: Mode,
        names: &Names,
        partners: &[Option<SphereBody>],
    ) -> Result<Vec<ScheduledEdit>, SceneError> {
        // Timed edits in order of time (stable), then the triggered ones in file order.
        let mut order: Vec<usize> = (0..self.edits.len()).collect();
        order.sort_by(|&a, &b| {
            let key = |i: usize| self.edits[i].time.unwrap_or(Real::INFINITY);
            key(a).total_cmp(&key(b))
        });
        // The names known when each edit comes: the scene's and those added before it.
        let mut known = names.clone();
        let mut out = Vec::with_capacity(order.len());
        for i in order {
            let e = &self.edits[i];
            let path = FieldPath::root().field("edits").index(i);
            if let Some(n) = &e.name
                && self.edits[..i].iter().any(|o| o.name.as_ref() == Some(n))
            {
                return Err(ctx.invalid(
                    &path.field("name"),
                    format!("a second edit named `{n}`: names must differ"),
                ));
            }
            let due = match (e.time, &e.when) {
                (Some(t), None) => {
                    if !(t.is_finite() && t >= 0.0) {
                        return Err(ctx.invalid(
                            &path.field("time"),
                            format!("an edit's time must be finite and not negative (s), got {t}"),
                        ));
                    }
                    Due::At(t)
                }
                (None, Some(w)) => Due::When(trigger(w, ctx, &path.field("when"))?),
                (Some(_), Some(_)) => {
                    return Err(ctx.invalid(&path.field("when"), "give `time` or `when`, not both"));
                }
                (None, None) => {
                    return Err(
                        ctx.invalid(&path, "an edit needs `time` (s) or `when` (a condition)")
                    );
                }
            };
            let action = path.field("action");
            let check_body = |name: &str| {
                known
                    .body(name)
                    .map(|_| ())
                    .map_err(|reason| ctx.invalid(&action.field("body"), reason))
            };
            let edit = match &e.action {
                EditAction::AddBody { body } => {
                    let p = action.field("body");
                    let (builder, _) = body.builder(ctx, &p, materials, dim, partners)?;
                    let built = builder.build(mode).map_err(|e| ctx.refused(&p, e))?;
                    Edit::AddBody(Box::new(built))
                }
                EditAction::MoveBy { body, by } => {
                    check_body(body)?;
                    Edit::MoveBy {
                        body: body.clone(),
                        by: v3(*by),
                    }
                }
                EditAction::MoveTo { body, centre } => {
                    check_body(body)?;
                    Edit::MoveTo {
                        body: body.clone(),
                        centre: v3(*centre),
                    }
                }
                EditAction::SetVelocity {
                    body,
                    velocity,
                    spin,
                } => {
                    check_body(body)?;
                    Edit::SetVelocity {
                        body: body.clone(),
                        velocity: v3(*velocity),
                        spin: v3(*spin),
                    }
                }
                EditAction::Delete { body } => {
                    check_body(body)?;
                    Edit::Delete { body: body.clone() }
                }
                EditAction::AddObstacle { obstacle: entry } => {
                    let p = action.field("obstacle");
                    let (name, obstacle, motion, friction) = entry.parts(ctx, &p)?;
                    Edit::AddObstacle {
                        name,
                        obstacle: Box::new(obstacle),
                        motion,
                        friction,
                        place: place(entry.place.as_ref(), ctx, &p.field("place"))?,
                    }
                }
                EditAction::SetObstacleMotion {
                    obstacle,
                    motion: m,
                } => {
                    known
                        .obstacle(obstacle)
                        .map_err(|reason| ctx.invalid(&action.field("obstacle"), reason))?;
                    Edit::SetObstacleMotion {
                        obstacle: obstacle.clone(),
                        motion: motion(m),
                    }
                }
            };
            // Placeholders: only the names matter to the later edits' checks.
            match &edit {
                Edit::AddBody(body) => known.add_body(&body.name, PLACEHOLDER),
                Edit::AddObstacle { name: Some(n), .. } => known.add_obstacle(n, usize::MAX),
                _ => {}
            }
            out.push(ScheduledEdit {
                due,
                edit,
                name: e.name.clone(),
                path: path.to_string(),
            });
        }
        Ok(out)
    }
}

/// A trigger entry, checked.
fn trigger(w: &TriggerEntry, ctx: &Ctx<'_>, path: &FieldPath) -> Result<Trigger, SceneError> {
    match *w {
        TriggerEntry::Settled {
            speed,
            after,
            latest,
        } => {
            if !(speed.is_finite() && speed > 0.0) {
                return Err(ctx.invalid(
                    &path.field("speed"),
                    format!("the settled speed must be positive and finite (m/s), got {speed}"),
                ));
            }
            if !(after.is_finite() && after >= 0.0) {
                return Err(ctx.invalid(
                    &path.field("after"),
                    format!("`after` must be finite and not negative (s), got {after}"),
                ));
            }
            if let Some(l) = latest
                && !(l.is_finite() && l >= 0.0)
            {
                return Err(ctx.invalid(
                    &path.field("latest"),
                    format!("`latest` must be finite and not negative (s), got {l}"),
                ));
            }
            Ok(Trigger::Settled {
                speed,
                after,
                latest,
            })
        }
    }
}

/// The handle of a body an edit adds later, in the names an edit is checked against.
const PLACEHOLDER: acme_core::BodyHandle = acme_core::BodyHandle {
    index: u32::MAX,
    generation: 0,
};

fn frame_setup(
    f: &FramesEntry,
    end: Real,
    ctx: &Ctx<'_>,
    path: &FieldPath,
) -> Result<FrameSetup, SceneError> {
    use crate::document::EveryEntry;
    let mut schedule = match f.every {
        EveryEntry::Steps(n) => FrameSchedule::every_steps(n),
        EveryEntry::Time(dt) => FrameSchedule::every_time(dt),
        EveryEntry::Evenly(n) => FrameSchedule::evenly(end, n),
    };
    if let Some(m) = f.max_frames {
        schedule = schedule.with_max_frames(m);
    }
    let mut formats = FrameFormats::default();
    (formats.plain, formats.vtk) = (f.formats.plain, f.formats.vtk);
    formats.vtk_compression = f.formats.vtk_compression;
    formats.png = f
        .formats
        .png
        .as_ref()
        .map(|i| png_options(Some(i), PngOptions::default()));
    formats.gif = f.formats.gif.as_ref().map(|g| GifOptions {
        render: png_options(g.image.as_ref(), GifOptions::default().render),
        frame_delay_ms: g.frame_delay_ms,
        every_nth: g.every_nth,
    });
    let mut options = RecorderOptions::new(schedule);
    options.formats = formats;
    options.no_sync = f.no_sync;
    if let Some(fields) = &f.fields {
        use crate::document::FieldEntry;
        options.fields = FrameFields::NONE;
        for field in fields {
            match field {
                FieldEntry::Velocity => options.fields.velocity = true,
                FieldEntry::Displacement => options.fields.displacement = true,
                FieldEntry::Strain => options.fields.strain = true,
                FieldEntry::Damage => options.fields.damage = true,
                FieldEntry::Stress => options.fields.stress = true,
            }
        }
    }
    options.end_time = Some(end);
    options.validate().map_err(|e| ctx.refused(path, e))?;
    let pictures = f
        .pictures
        .iter()
        .map(|p| {
            (
                p.file.clone(),
                png_options(p.image.as_ref(), PngOptions::default()),
            )
        })
        .collect();
    Ok(FrameSetup { options, pictures })
}

fn report(
    r: &ReportEntry,
    names: &Names,
    ctx: &Ctx<'_>,
    path: &FieldPath,
) -> Result<Report, SceneError> {
    Ok(match r {
        ReportEntry::Impact { a, b, gap, hertz } => {
            let ha = names
                .body(a)
                .map_err(|reason| ctx.invalid(&path.field("a"), reason))?;
            let hb = names
                .body(b)
                .map_err(|reason| ctx.invalid(&path.field("b"), reason))?;
            let sphere = ElasticSphere {
                radius: hertz.radius,
                young_modulus: hertz.young_modulus,
                poisson: hertz.poisson,
                density: hertz.density,
            };
            let reference = HertzReference::identical_spheres(&sphere, hertz.speed)
                .map_err(|e| ctx.refused(&path.field("hertz"), e))?;
            Report::Impact {
                a: ha,
                b: hb,
                gap: *gap,
                hertz: reference,
            }
        }
        ReportEntry::Energy => Report::Energy,
        ReportEntry::Events => Report::Events,
        ReportEntry::Pieces { excluding, largest } => Report::Pieces {
            excluding: excluding
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    names
                        .body(n)
                        .map_err(|reason| ctx.invalid(&path.field("excluding").index(i), reason))
                })
                .collect::<Result<_, _>>()?,
            largest: *largest,
        },
    })
}
