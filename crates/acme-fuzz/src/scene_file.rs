//! The `scene_file` target (issue 14): scene files, mutated from small valid ones or made of
//! random tokens, through [`SceneFile::from_str`] and [`SceneFile::build`].

use acme_scene::SceneFile;

use crate::alloc::request_stages;
use crate::source::Source;
use crate::targets::{Outcome, variant};

/// Small valid scenes that between them use most of the format: every kind of section, 2D and
/// 3D shapes, several shells, NURBS, inline meshes, obstacles of every kind, motions, holds,
/// frames, reports and edits.
const SEEDS: [&str; 4] = [
    r#"Scene(
    description: "disc",
    config: (gravity: (0, -9.81, 0), timestep: Stable(rho: 0.5, safety: 0.4), energy_balance: None),
    materials: [(name: "rubber", density: 1100, young_modulus: 1e7, restitution: 0.5, friction: (static: 0.3, kinetic: 0.2))],
    bodies: [
        (name: "a", material: "rubber", shape: Circle(centre: (0, 0.0101), radius: 0.01), resolution: Cells(6), velocity: (0, -1, 0)),
        (name: "p", material: "rubber", shape: Polygon(vertices: [(0.03, 0), (0.05, 0), (0.05, 0.02)]), resolution: CellSize(0.004), stencil: Axis),
    ],
    obstacles: [(name: "floor", shape: HalfSpace(point: (0, 0, 0), normal: (0, 1, 0)), friction: (static: 0.5, kinetic: 0.5))],
    holds: [(body: "p", particles: Within(min: (0.04, -1, -1), max: (1, 1, 1)), motion: Velocity((0.1, 0, 0)))],
    end: 1e-3,
    frames: (every: Evenly(3), formats: (vtk: false), fields: [Velocity, Damage]),
    report: [Energy, Events, Pieces(excluding: ["p"], largest: 2)],
    edits: [
        (time: 1e-4, action: MoveBy(body: "a", by: (0, 0.001, 0))),
        (time: 2e-4, action: SetVelocity(body: "a", velocity: (0, -2, 0), spin: (0, 0, 3))),
        (time: 3e-4, action: AddBody(body: (name: "b", material: "rubber", shape: NurbsCircle(centre: (0, 0.05), radius: 0.01), resolution: Cells(5)))),
        (time: 4e-4, action: Delete(body: "p")),
    ],
)"#,
    r#"Scene(
    extents: ((-0.1, -0.1, -0.1), (0.1, 0.1, 0.1)),
    config: (mode: Classic, voxels_per_axis: 4),
    materials: [
        (name: "shell", mass: 0.01, young_modulus: 5e9, fracture: Energy(15), dent: Strain(0.0001)),
        (name: "steel", density: 7800, young_modulus: 2e11, color: (200, 60, 40)),
    ],
    bodies: [
        (name: "egg", material: "shell", shells: [NurbsEgg(centre: (0, 0, 0.03), radius: 0.02, elongation: 1.3), NurbsSphere(centre: (0, 0, 0.03), radius: 0.012)], resolution: Cells(8), fill: SeedFill),
        (name: "block", material: "steel", shape: Mesh(vertices: [(0, 0, 0), (0.02, 0, 0), (0, 0.02, 0), (0, 0, 0.02)], faces: [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]), offset: (0.05, 0, 0), resolution: Cells(5)),
        (name: "t", material: "steel", shape: Torus(centre: (-0.05, 0, 0), major_radius: 0.02, minor_radius: 0.008, segments: (8, 6)), resolution: Cells(6)),
    ],
    obstacles: [
        (shape: Box(centre: (0, 0, -0.01), half_extents: (0.05, 0.05, 0.01), rotation: (0, 0, 0, 1))),
        (name: "ball", shape: Ball(centre: (0, 0.08, 0), radius: 0.01), motion: Keyframes([(0, (0, 0, 0)), (1e-3, (0, -0.01, 0))])),
        (shape: Mesh(vertices: [(-1, -1, -0.05), (1, -1, -0.05), (0, 1, -0.05)], triangles: [[0, 1, 2]])),
    ],
    end: 2e-3,
    report: [Impact(a: "egg", b: "block", gap: 0.001, hertz: (radius: 0.02, young_modulus: 5e9, poisson: 0.25, density: 2000, speed: 1))],
    edits: [(time: 0, action: SetObstacleMotion(obstacle: "ball", motion: Static)), (time: 1e-4, action: MoveTo(body: "t", centre: (0, 0, 0.08)))],
)"#,
    r#"Scene(
    dim: 3,
    config: (dissipation: false, contact: Surface(beta: 2), integrator: VelocityVerlet, friction_pairs: [(a: "m", b: "m", friction: (static: 0.1, kinetic: 0.1))]),
    materials: [(name: "m", density: 1000, young_modulus: 1e6)],
    bodies: [
        (material: "m", shape: NurbsRevolve(profile: (degree: 2, knots: [0, 0, 0, 0.5, 0.5, 1, 1, 1], control_points: [(0, -0.01), (0.01, -0.01), (0.01, 0), (0.01, 0.01), (0, 0.01)], weights: [1, 0.7071, 1, 0.7071, 1]), centre: (0, 0, 0)), resolution: Cells(5), spin: (0, 0, 10)),
        (material: "m", shape: Cuboid(centre: (0.03, 0, 0), half_extents: (0.01, 0.005, 0.005)), resolution: Cells(6), surface_correction: false),
        (material: "m", shape: Icosphere(centre: (-0.03, 0, 0), radius: 0.01, subdivisions: 1), resolution: Cells(5)),
    ],
    end: 1e-3,
    frames: (every: Steps(10), max_frames: 4, formats: (plain: true, vtk: true, vtk_compression: Lz4)),
)"#,
    r#"Scene(
    materials: [(name: "r", density: 1100, young_modulus: 1e7, restitution: 0.5)],
    bodies: [
        (name: "a", material: "r", color: (10, 20, 30), shape: Sphere(centre: (-0.0105, 0, 0), radius: 0.01), resolution: Accuracy(quantity: ContactDuration, tolerance: 0.3), velocity: (1, 0, 0)),
        (name: "b", material: "r", shape: Sphere(centre: (0.0105, 0, 0), radius: 0.01), resolution: Accuracy(quantity: PeakForce, tolerance: 0.4), velocity: (-1, 0, 0)),
    ],
    edits: [(name: "floor", when: Settled(speed: 0.5, after: 1e-4, latest: 1e-3), action: AddObstacle(obstacle: (name: "f", shape: HalfSpace(point: (0, 0, 0), normal: (0, 0, 1)), place: Below(axis: Z, gap: 0.001))))],
    end_after: (edit: "floor", time: 1e-4),
    end: 2e-3,
)"#,
];

/// Words the format uses, for token mutations and random documents.
const WORDS: [&str; 50] = [
    "Scene",
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "bodies",
    "materials",
    "shape",
    "shells",
    "Sphere",
    "Circle",
    "Polygon",
    "Mesh",
    "NurbsCurve",
    "NurbsSurface",
    "NurbsEgg",
    "resolution",
    "Cells",
    "CellSize",
    "end",
    "edits",
    "time",
    "action",
    "Delete",
    "AddBody",
    "MoveBy",
    "body",
    "\"a\"",
    "\"rubber\"",
    "None",
    "Some",
    "obstacles",
    "HalfSpace",
    "report",
    "Energy",
    "0",
    "1e308",
    "-1",
    "when",
    "Settled",
    "place",
    "Above",
    "Below",
    "end_after",
    "stop_after_contact",
    "Accuracy",
    "ContactDuration",
    "color",
];

/// A number in the text, written as the format reads it (special values as RON spells them).
fn number(src: &mut Source) -> String {
    let x = src.float();
    match src.below(4) {
        0 => format!("{}", src.below(1 << 40)),
        1 => format!("{}", src.below(20)),
        _ if x.is_nan() => "NaN".into(),
        _ if x.is_infinite() => if x > 0.0 { "inf" } else { "-inf" }.into(),
        _ => format!("{x:e}"),
    }
}

/// Char boundaries of `s` near byte `i`.
fn boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A seed with a few mutations: numbers replaced by extreme ones, words swapped, bytes cut,
/// duplicated or changed.
fn mutated(src: &mut Source) -> String {
    let mut text = SEEDS[src.index(SEEDS.len())].to_owned();
    for _ in 0..1 + src.index(4) {
        let at = boundary(&text, src.index(text.len().max(1)));
        match src.below(5) {
            // A number: the next one after `at`, replaced.
            0 | 1 => {
                if let Some(off) = text[at..].find(|c: char| c.is_ascii_digit()) {
                    let start = at + off;
                    let len = text[start..]
                        .find(|c: char| !(c.is_ascii_alphanumeric() || "+-.".contains(c)))
                        .unwrap_or(text.len() - start);
                    let n = number(src);
                    text.replace_range(start..start + len, &n);
                }
            }
            // A word inserted.
            2 => {
                let w = src.pick(&WORDS);
                text.insert_str(at, w);
            }
            // A piece cut out or repeated.
            3 => {
                let end = boundary(&text, at + src.index(64));
                if src.chance(1, 2) {
                    text.replace_range(at..end, "");
                } else {
                    let piece = text[at..end].to_owned();
                    text.insert_str(end, &piece);
                }
            }
            // A byte changed to printable ASCII.
            _ => {
                let end = boundary(&text, at + 1);
                if end > at {
                    let c = (b' ' + src.below(95) as u8) as char;
                    text.replace_range(at..end, &c.to_string());
                }
            }
        }
    }
    text
}

/// Random words and numbers.
fn random_text(src: &mut Source) -> String {
    let n = src.count(24).min(400);
    let mut text = String::new();
    for _ in 0..n {
        if src.chance(1, 4) {
            text.push_str(&number(src));
        } else {
            text.push_str(src.pick(&WORDS));
        }
        text.push(' ');
    }
    text
}

/// `SceneFile::from_str` and `build` on mutated seed scenes and random text. Documents that
/// name a mesh file are parsed but not built: building reads the file system, which the
/// harness does not model.
pub fn scene_file(src: &mut Source) -> Outcome {
    let text = if src.chance(1, 8) {
        random_text(src)
    } else {
        mutated(src)
    };
    build(&text, true).map(|_| ())
}

/// Parses `text` (and writes it back as RON when `round_trip`) and builds it under the budget:
/// `None` for a document naming a mesh file, which is parsed but not built (building reads the
/// file system, which the harness does not model).
fn build(text: &str, round_trip: bool) -> Result<Option<acme_scene::Setup>, String> {
    let file = SceneFile::from_str(text, "fuzz.ron")
        .map_err(|e| variant(&e))?
        .with_base_dir("/nonexistent/acme-fuzz");
    if round_trip {
        let _ = file.to_ron();
    }
    if text.contains("MeshFile") {
        return Ok(None);
    }
    // Each body is built in four budgeted steps (see `body_builder`).
    let bodies = file.bodies.len()
        + file
            .edits
            .iter()
            .filter(|e| matches!(e.action, acme_scene::EditAction::AddBody { .. }))
            .count();
    let built = request_stages(4 * bodies.max(1), || file.build());
    built.map(Some).map_err(|e| variant(&e))
}

/// The `simulation` target (issue 14): a short run of a scene made as for [`scene_file`]. A
/// scene that builds is run for up to 12 steps through [`acme_scene::Run`] (edits applied,
/// reports gathered, no files), saved as a run checkpoint, restored and stepped once more.
/// Every step either goes or gives a typed error; the outcome is the first error, if any.
pub fn simulation(src: &mut Source) -> Outcome {
    let text = mutated(src);
    let Some(setup) = build(&text, false)? else {
        return Ok(());
    };
    let steps = 1 + src.index(12);
    let mut run = acme_scene::Run::new(setup, None, false).map_err(|e| variant(&e))?;
    for _ in 0..steps {
        if run.is_done() {
            break;
        }
        run.step().map_err(|e| variant(&e))?;
    }
    let saved = run.save().map_err(|e| variant(&e))?;
    let mut resumed = acme_scene::Run::restore(&saved, None).map_err(|e| variant(&e))?;
    if !resumed.is_done() {
        resumed.step().map_err(|e| variant(&e))?;
    }
    resumed.finish().map(|_| ()).map_err(|e| variant(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seed_scenes_build() {
        for seed in SEEDS {
            let file = SceneFile::from_str(seed, "seed.ron").unwrap_or_else(|e| panic!("{e}"));
            file.build().unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
