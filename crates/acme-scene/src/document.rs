//! The scene document: what a `.ron` scene file holds, field by field (docs/scenes.md is the
//! reference, with each field's unit and default). Every struct refuses unknown fields.

use acme_core::{DentThreshold, FractureThreshold, Mode, Stencil};
use acme_io::{Background, View, VtkCompression};
use acme_shape::Real;
use acme_sim::{ContactDamping, Integrator, InternalDamping};
use serde::{Deserialize, Serialize};

use crate::shape::{ShapeEntry, Vec3};

fn yes() -> bool {
    true
}

/// A whole scene: what is in it, how it runs, what it writes and reports, and what is changed
/// while it runs. Read one with [`SceneFile::from_path`](crate::SceneFile::from_path) or
/// [`SceneFile::from_str`](crate::SceneFile::from_str); build it with
/// [`SceneFile::build`](crate::SceneFile::build).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub struct SceneFile {
    /// One line saying what the scene is (the summary's first line). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// 2 or 3. Default: the bodies' (3 without bodies).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dim: Option<u8>,
    /// The scene box, lower and upper corner (m); classic mode needs it. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extents: Option<(Vec3, Vec3)>,
    /// The configuration. Default: the mode's.
    #[serde(default)]
    pub config: ConfigEntry,
    /// The materials, by name.
    #[serde(default)]
    pub materials: Vec<MaterialEntry>,
    /// The bodies, inserted in this order.
    #[serde(default)]
    pub bodies: Vec<BodyEntry>,
    /// Obstacles (walls, floors, moving pistons), in this order (their indices in events).
    #[serde(default)]
    pub obstacles: Vec<ObstacleEntry>,
    /// Particles held on a prescribed motion.
    #[serde(default)]
    pub holds: Vec<HoldEntry>,
    /// The simulated time the run ends at (s): it steps while the time is below it.
    pub end: Real,
    /// Stops the run this long (s) after the contact between bodies ends, if that comes before
    /// `end`: at the first step more than this after the last step with a contact force
    /// (a contact that starts again waits for its own end). Default none: the run goes to
    /// `end`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_after_contact: Option<Real>,
    /// The frames to write. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<FramesEntry>,
    /// What the run's summary reports, in order. Default nothing beyond the counts.
    #[serde(default)]
    pub report: Vec<ReportEntry>,
    /// Changes made while the run goes, each at a simulated time or when a condition holds.
    #[serde(default)]
    pub edits: Vec<EditEntry>,
    /// Ends the run a time after a named edit is applied (`end` still bounds it). Default
    /// none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_after: Option<EndAfterEntry>,
    /// Where the document came from (not part of the file).
    #[serde(skip)]
    pub(crate) origin: crate::parse::Origin,
}

/// The configuration of a run: the mode's (`SimConfig::for_mode`) with the fields given here
/// changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Config")]
pub struct ConfigEntry {
    /// `Modern` (default) or `Classic`.
    #[serde(default)]
    pub mode: Mode,
    /// `VelocityVerlet` or `Classic`. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<Integrator>,
    /// The timestep rule. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timestep: Option<TimestepEntry>,
    /// The contact model. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactEntry>,
    /// The contact damping: `None`, `ClassicSpring`, `WaltonBraun`, `Dashpot`. Default: the
    /// mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<ContactDamping>,
    /// The springs' dashpots: `None`, `Ratio(ζ)`, `FromRestitution`. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub internal_damping: Option<InternalDamping>,
    /// `false` turns every dissipation off (contact damping and springs' dashpots), so the
    /// energy must stay where it started; then `damping` and `internal_damping` must not be
    /// given. Default true.
    #[serde(default = "yes")]
    pub dissipation: bool,
    /// Friction of material pairs that the mixing rule should not decide. Default none.
    #[serde(default)]
    pub friction_pairs: Vec<FrictionPairEntry>,
    /// Uniform gravity (m/s²). Default zero.
    #[serde(default)]
    pub gravity: Vec3,
    /// Classic affected-front skipping. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skip_unaffected: Option<bool>,
    /// The watchdog's energy blow-up factor (> 1). Default 10.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_blowup: Option<Real>,
    /// The watchdog's energy balance limit: a fraction, or `None` for no check. Default: the
    /// mode's (0.5 modern, none classic).
    #[serde(
        default,
        with = "explicit_option",
        skip_serializing_if = "Option::is_none"
    )]
    pub energy_balance: Option<Option<Real>>,
    /// Voxels per axis of the classic broadphase. Default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voxels_per_axis: Option<usize>,
}

impl Default for ConfigEntry {
    fn default() -> Self {
        Self {
            mode: Mode::Modern,
            integrator: None,
            timestep: None,
            contact: None,
            damping: None,
            internal_damping: None,
            dissipation: true,
            friction_pairs: Vec::new(),
            gravity: [0.0; 3],
            skip_unaffected: None,
            energy_blowup: None,
            energy_balance: None,
            voxels_per_axis: None,
        }
    }
}

/// A field whose absence means "the default" and whose `None` means "none": absent is
/// `None`, `None` is `Some(None)`, a value `v` is `Some(Some(v))`.
mod explicit_option {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer, T: Serialize>(
        value: &Option<Option<T>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        value.as_ref().and_then(Option::as_ref).serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
    ) -> Result<Option<Option<T>>, D::Error> {
        Option::<T>::deserialize(d).map(Some)
    }
}

/// How the step length is chosen (docs/time-stepping.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Timestep")]
pub enum TimestepEntry {
    /// The thesis's halving rule from a trial step `trial` (s), no particle moving more than
    /// `rho` of the smallest separation.
    Displacement {
        /// Trial step (s).
        trial: Real,
        /// Fraction of the smallest separation.
        rho: Real,
    },
    /// The modern rule: the displacement rule below `safety` × the stability bound.
    Stable {
        /// Fraction of the smallest separation.
        rho: Real,
        /// Fraction of the stability bound, in (0, 1).
        safety: Real,
    },
    /// A fixed step (s), checked against the stability bound.
    Fixed(Real),
    /// A fixed step (s) with no check.
    FixedUnchecked(Real),
}

/// How bodies push on each other (docs/contact.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Contact")]
pub enum ContactEntry {
    /// The thesis's bumper springs within the tolerance (m); `None` for the thesis's value.
    Bumper {
        /// d_t (m). Default: the largest particle separation.
        #[serde(default)]
        tolerance: Option<Real>,
    },
    /// The embedded-surface contact with stiffness factor β.
    Surface {
        /// β (of order 1–3).
        beta: Real,
    },
}

/// Coulomb friction coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Friction")]
pub struct FrictionEntry {
    /// μ_s ≥ 0.
    #[serde(rename = "static")]
    pub static_coefficient: Real,
    /// μ_k, 0 ≤ μ_k ≤ μ_s.
    #[serde(rename = "kinetic")]
    pub kinetic_coefficient: Real,
}

/// The friction of two materials (by name, in either order).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "FrictionPair")]
pub struct FrictionPairEntry {
    /// One material.
    pub a: String,
    /// The other (the same for a material against itself).
    pub b: String,
    /// Their friction.
    pub friction: FrictionEntry,
}

/// A material (docs/lattice.md, docs/fracture.md): Young's modulus and one of mass or
/// density are required.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Material")]
pub struct MaterialEntry {
    /// Its name, which bodies refer to (and, by default, their name).
    pub name: String,
    /// RGB colour. Default (200, 200, 200).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[u8; 3]>,
    /// A body's total mass (kg), shared equally by its particles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Real>,
    /// Density (kg/m³): each particle carries its cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<Real>,
    /// Young's modulus (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub young_modulus: Option<Real>,
    /// Coefficient of restitution, in (0, 1]. Default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<Real>,
    /// Coulomb friction of its surface. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<FrictionEntry>,
    /// `None`, `Strain(s)` or `YieldStress(Pa)`. Default `None`.
    #[serde(default)]
    pub dent: DentThreshold,
    /// `None`, `Strain(s)` or `Energy(G_c in J/m²)`. Default `None`.
    #[serde(default)]
    pub fracture: FractureThreshold,
}

/// A body: a solid cut from one shape or several shells, of a material, at a resolution,
/// moving.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Body")]
pub struct BodyEntry {
    /// Its name (reports and edits refer to it). Default: the material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The material's name.
    pub material: String,
    /// RGB colour of this body, instead of its material's (bodies of one material told apart
    /// in pictures; the material is otherwise the same, friction included). Default: the
    /// material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[u8; 3]>,
    /// The shape, for a solid of one shell (give this or `shells`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeEntry>,
    /// The shells, for a solid of several (a point is inside when it is inside an odd number
    /// of them: nested shells make a hollow body).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shells: Vec<ShapeEntry>,
    /// Moves the shape(s) by this before cutting (m). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<Vec3>,
    /// `Cells(n)` along the largest extent or `CellSize(l)` in metres. Default `Cells(60)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<ResolutionEntry>,
    /// `ScanParity` (default) or `SeedFill`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill: Option<FillEntry>,
    /// Velocity of the centre of mass (m/s). Default zero.
    #[serde(default)]
    pub velocity: Vec3,
    /// Angular velocity about the centre of mass (rad/s). Default zero.
    #[serde(default)]
    pub spin: Vec3,
    /// `Axis`, `FaceDiagonal` or `BodyDiagonal`. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stencil: Option<Stencil>,
    /// Stiffen the boundary springs. Default: the mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_correction: Option<bool>,
}

/// How fine a body's lattice is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Resolution")]
pub enum ResolutionEntry {
    /// This many cells along the solid's largest extent.
    Cells(usize),
    /// Cells of this size (m).
    CellSize(Real),
    /// The coarsest lattice whose error on `quantity` stays within `tolerance` (relative) in
    /// this body's impacts, from the measured error laws
    /// (`acme_sim::analysis::accuracy::ErrorModel`, docs/accuracy.md): for a 3D body of one
    /// sphere shell and a material given by density, against every other such body that
    /// approaches it at the start; the finest of those pairs' resolutions.
    Accuracy {
        /// The quantity the tolerance is on.
        quantity: QuantityEntry,
        /// The largest relative error, in (0, 1).
        tolerance: Real,
    },
}

/// A quantity of an impact an accuracy target names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Quantity")]
pub enum QuantityEntry {
    /// The contact time t_c.
    ContactDuration,
    /// The peak contact force F_max.
    PeakForce,
    /// The largest approach δ_max.
    Approach,
}

/// How the inside of a solid is found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Fill")]
pub enum FillEntry {
    /// Parity along every row (the modern default).
    ScanParity,
    /// The thesis's seed fill.
    SeedFill,
}

/// An obstacle: a fixed or moving wall the bodies cannot enter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "ObstacleShape")]
pub enum ObstacleShapeEntry {
    /// Everything behind a plane through `point` with outward `normal`.
    HalfSpace {
        /// A point on the plane (m).
        point: Vec3,
        /// Outward normal (towards the free side).
        normal: Vec3,
    },
    /// A box.
    Box {
        /// Centre (m).
        centre: Vec3,
        /// Half the edge lengths (m).
        half_extents: Vec3,
        /// Orientation, a unit quaternion (x, y, z, w). Default: axis-aligned.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rotation: Option<[Real; 4]>,
    },
    /// A solid ball.
    Ball {
        /// Centre (m).
        centre: Vec3,
        /// Radius (m).
        radius: Real,
    },
    /// A triangle mesh (closed: a solid; open: a wall).
    Mesh {
        /// Vertices (m).
        vertices: Vec<Vec3>,
        /// Triangles `[i, j, k]`, counter-clockwise seen from outside.
        triangles: Vec<Vec<u32>>,
    },
    /// A triangle mesh from an OBJ or STL file (faces of more than three vertices are split
    /// into fans); a relative path is taken from the scene file's folder.
    MeshFile {
        /// The file.
        path: String,
    },
}

/// An obstacle entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Obstacle")]
pub struct ObstacleEntry {
    /// Its name (reports and edits refer to it). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Its shape.
    pub shape: ObstacleShapeEntry,
    /// How it moves. Default `Static`.
    #[serde(default)]
    pub motion: MotionEntry,
    /// Its friction with every body. Default: each body's own material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<FrictionEntry>,
    /// Moves it, when it is added, to a place relative to the bodies then (a lid on a pile).
    /// Default none: where `shape` puts it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub place: Option<PlaceEntry>,
}

/// Where an obstacle goes relative to the bodies when it is added: moved along an axis so that
/// its side facing the bodies lies `gap` beyond their farthest particle (its centre) along it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Place")]
pub enum PlaceEntry {
    /// Above the bodies: its lowest point along `axis` at the highest particle plus `gap`.
    Above {
        /// `X`, `Y` or `Z`.
        axis: AxisEntry,
        /// How far above (m), finite; negative presses into the bodies.
        gap: Real,
    },
    /// Below the bodies: its highest point along `axis` at the lowest particle minus `gap`.
    Below {
        /// `X`, `Y` or `Z`.
        axis: AxisEntry,
        /// How far below (m), finite.
        gap: Real,
    },
}

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Axis")]
pub enum AxisEntry {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl AxisEntry {
    /// 0, 1 or 2.
    #[must_use]
    pub fn index(self) -> usize {
        match self {
            Self::X => 0,
            Self::Y => 1,
            Self::Z => 2,
        }
    }
}

/// A prescribed motion, from where the obstacle or the held particles are when it is set.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Motion")]
pub enum MotionEntry {
    /// It stays where it is.
    #[default]
    Static,
    /// A constant velocity (m/s).
    Velocity(Vec3),
    /// A piecewise-linear displacement through `(time, displacement)` points (s, m), times
    /// from when the motion is set, strictly increasing; it stops at the last point.
    Keyframes(Vec<(Real, Vec3)>),
}

/// Particles of a body held on a prescribed motion (a clamp, a grip).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Hold")]
pub struct HoldEntry {
    /// The body's name.
    pub body: String,
    /// Which of its particles.
    pub particles: ParticlesEntry,
    /// How they move. Default `Static` (a clamp).
    #[serde(default)]
    pub motion: MotionEntry,
}

/// A choice of a body's particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Particles")]
pub enum ParticlesEntry {
    /// Every particle.
    All,
    /// These particle indices.
    Indices(Vec<u32>),
    /// The particles inside this box when the body is built (m).
    Within {
        /// Lower corner.
        min: Vec3,
        /// Upper corner.
        max: Vec3,
    },
}

/// The frames a run writes (docs/frames.md), into the directory the runner is given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Frames")]
pub struct FramesEntry {
    /// How far apart.
    pub every: EveryEntry,
    /// At most this many. Default no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_frames: Option<u64>,
    /// The file formats. Default plain text and VTK.
    #[serde(default)]
    pub formats: FormatsEntry,
    /// The per-particle fields each frame carries, any of `Velocity` (m/s), `Displacement`
    /// (m, from the reference configuration), `Strain`, `Damage` and `Stress` (Pa); `[]` for
    /// positions only. Default `[Velocity, Strain, Damage]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<FieldEntry>>,
    /// Pictures of the state at the end of the run. Default none.
    #[serde(default)]
    pub pictures: Vec<PictureEntry>,
    /// Skip fsync before each rename. Default false.
    #[serde(default)]
    pub no_sync: bool,
}

/// How far apart frames are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Every")]
pub enum EveryEntry {
    /// Every n steps.
    Steps(u64),
    /// Every Δt of simulated time (s).
    Time(Real),
    /// n frames spread evenly over the run, the first at the start and the last at `end`.
    Evenly(u64),
}

/// A per-particle field of the frames (docs/frames.md defines each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Field")]
pub enum FieldEntry {
    /// Velocity (m/s).
    Velocity,
    /// Displacement from the reference configuration (m).
    Displacement,
    /// The signed largest strain of the particle's springs.
    Strain,
    /// The broken fraction of the springs the particle was built with.
    Damage,
    /// The virial stress (Pa).
    Stress,
}

/// Frame file formats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Formats")]
pub struct FormatsEntry {
    /// Plain text, `frame_NNNNNN.txt`. Default true.
    #[serde(default = "yes")]
    pub plain: bool,
    /// VTK, `frame_NNNNNN.vtu`, and the ParaView index `frames.pvd`. Default true.
    #[serde(default = "yes")]
    pub vtk: bool,
    /// How the VTK arrays are compressed: `Zlib` (default), `Lz4` or `None`.
    #[serde(default)]
    pub vtk_compression: VtkCompression,
    /// A picture per frame, `frame_NNNNNN.png`. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub png: Option<ImageEntry>,
    /// An animated GIF of the run, `frames.gif`. Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gif: Option<GifEntry>,
}

impl Default for FormatsEntry {
    fn default() -> Self {
        Self {
            plain: true,
            vtk: true,
            vtk_compression: VtkCompression::default(),
            png: None,
            gif: None,
        }
    }
}

fn width() -> u32 {
    800
}

fn height() -> u32 {
    600
}

/// How a picture is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Image")]
pub struct ImageEntry {
    /// Width in pixels. Default 800.
    #[serde(default = "width")]
    pub width: u32,
    /// Height in pixels. Default 600.
    #[serde(default = "height")]
    pub height: u32,
    /// `Auto` (default), `Xy`, `Xz`, `Yz` or `Oblique`.
    #[serde(default)]
    pub view: View,
    /// Particle radius in pixels. Default: from each body's particle spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_radius_px: Option<f32>,
    /// `White` (default) or `Dark`.
    #[serde(default)]
    pub background: Background,
    /// Draw the scene extents as a thin box. Default true.
    #[serde(default = "yes")]
    pub outline: bool,
}

fn gif_delay() -> u32 {
    50
}

fn every_one() -> u64 {
    1
}

/// The animated GIF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Gif")]
pub struct GifEntry {
    /// How each GIF frame is drawn. Default 320 × 240.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<ImageEntry>,
    /// Display time of each frame (ms). Default 50.
    #[serde(default = "gif_delay")]
    pub frame_delay_ms: u32,
    /// Every n-th frame goes into the GIF. Default 1.
    #[serde(default = "every_one")]
    pub every_nth: u64,
}

/// A picture of the state at the end of the run, written into the frames' directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Picture")]
pub struct PictureEntry {
    /// The file name (`.png`).
    pub file: String,
    /// How it is drawn. Default 800 × 600, `Auto`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<ImageEntry>,
}

fn eight() -> usize {
    8
}

/// One thing the run's summary reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Report")]
pub enum ReportEntry {
    /// The impact of bodies `a` and `b` (contact time, peak force, largest approach,
    /// restitution) beside Hertz's values for two identical spheres.
    Impact {
        /// One body's name.
        a: String,
        /// The other's.
        b: String,
        /// The gap between their surfaces at the start (m).
        gap: Real,
        /// The spheres Hertz's values are for.
        hertz: HertzEntry,
    },
    /// The energy account (start, now, what each dissipation took, the residual).
    Energy,
    /// Springs broken, splits and dents.
    Events,
    /// The bodies at the end, heaviest first: the pieces after fracture.
    Pieces {
        /// Bodies left out, by name. Default none.
        #[serde(default)]
        excluding: Vec<String>,
        /// How many are listed one by one. Default 8.
        #[serde(default = "eight")]
        largest: usize,
    },
}

/// Two identical elastic spheres meeting head-on, for Hertz's values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Hertz")]
pub struct HertzEntry {
    /// Radius (m).
    pub radius: Real,
    /// Young's modulus (Pa).
    pub young_modulus: Real,
    /// Poisson's ratio.
    pub poisson: Real,
    /// Density (kg/m³).
    pub density: Real,
    /// The closing speed (m/s).
    pub speed: Real,
}

/// A change made while the run goes: at a time, or when a condition first holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Edit")]
pub struct EditEntry {
    /// Its name (`end_after` refers to it). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// When (s): before the first step that starts at or after it. Give `time` or `when`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<Real>,
    /// A condition instead of a time: applied once, before the first step at which it holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when: Option<TriggerEntry>,
    /// What.
    pub action: EditAction,
}

/// A condition on the run's state that triggers an edit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Trigger")]
pub enum TriggerEntry {
    /// The bodies have settled: once the time is past `after`, the mean speed of all particles
    /// is below `speed`; or the time has reached `latest`, settled or not.
    Settled {
        /// The mean particle speed (m/s), positive.
        speed: Real,
        /// Not before this time (s): the condition holds only after it. Default 0.
        #[serde(default)]
        after: Real,
        /// At this time (s) at the latest. Default none: only when settled.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        latest: Option<Real>,
    },
}

/// The end of a run measured from an edit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "EndAfter")]
pub struct EndAfterEntry {
    /// The edit's `name`.
    pub edit: String,
    /// How long after it is applied the run ends (s), finite, not negative: the run steps
    /// while the time is below the edit's time plus this (and below `end`).
    pub time: Real,
}

/// What an edit does. Bodies and obstacles are named as in the scene (a body added by an
/// earlier edit included).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Action")]
pub enum EditAction {
    /// Adds a body.
    AddBody {
        /// The body.
        body: BodyEntry,
    },
    /// Moves a body by a displacement (m).
    MoveBy {
        /// Its name.
        body: String,
        /// The displacement.
        by: Vec3,
    },
    /// Moves a body so that its centre of mass is at `centre` (m).
    MoveTo {
        /// Its name.
        body: String,
        /// Where its centre of mass goes.
        centre: Vec3,
    },
    /// Sets a body moving rigidly: every particle's velocity becomes `velocity` (m/s) plus
    /// `spin` (rad/s) about the centre of mass.
    SetVelocity {
        /// Its name.
        body: String,
        /// Velocity of the centre of mass.
        velocity: Vec3,
        /// Angular velocity. Default zero.
        #[serde(default)]
        spin: Vec3,
    },
    /// Takes a body out of the scene.
    Delete {
        /// Its name.
        body: String,
    },
    /// Adds an obstacle.
    AddObstacle {
        /// The obstacle.
        obstacle: ObstacleEntry,
    },
    /// Sets how an obstacle moves from now on, from where it is.
    SetObstacleMotion {
        /// Its name.
        obstacle: String,
        /// The motion.
        motion: MotionEntry,
    },
}
