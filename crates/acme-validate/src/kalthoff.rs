//! The Kalthoff–Winkler test: dynamic fracture under shear loading (issue 12 item 4).
//!
//! A plate of maraging steel with two parallel edge notches is struck on its edge between the
//! notches. The material under the impactor is pushed into the plate while the material beside
//! it is not, so each notch tip is loaded in shear (mode II), and a brittle crack leaves each tip
//! at about 70° to the notch, away from the struck strip (Kalthoff & Winkler 1988, "Failure mode
//! transition at high rates of shear loading", in *Impact Loading and Dynamic Behavior of
//! Materials*, vol. 1, 185–195; Kalthoff 2000, Int. J. Fract. 101, 1–31: 70° for brittle
//! failure at 32 m/s). Peridynamic codes report 65–70° (Silling 2003, "Dynamic fracture modeling
//! with a meshfree peridynamic code", Computational Fluid and Solid Mechanics, 641–644: ~68°).
//!
//! **Set-up** (the plane-stress version of the peridynamics literature): a plate 100 mm along
//! x (the impact direction) by 200 mm along y; notches from the struck edge x = 0 to x = 50 mm at
//! y = 75 and 125 mm (50 mm apart, zero width: the springs across them are cut); E = 191 GPa,
//! ρ = 8000 kg/m³, G_c = 22,170 J/m², brittle (no dent threshold; modern springs break in
//! tension only). The impactor is the prescribed-motion boundary of the contact issue: the
//! struck strip of the edge (the particles of the first column between the notches) is held to
//! move at 16.5 m/s into the plate for the whole run, the particle velocity a 32 m/s impactor of
//! the same impedance gives (as Song, Wang & Belytschko 2008, Comput. Mech. 42, 239–250, and
//! the peridynamic studies that follow them). The run lasts 90 µs, about when the cracks reach
//! the far edge in those studies.
//!
//! **ν.** The 2D 4 + 4 lattice is a plane-stress sheet of ν = 1/3 (docs/fracture.md §3); the
//! steel's 0.3 is not reachable with central springs. The shear-wave speed, which with the
//! longitudinal one sets how the notch tip is loaded, is √(E/(2(1+ν)ρ)): 1.3 % slower at 1/3
//! than at 0.3, and the longitudinal plane-stress speed √(E/((1−ν²)ρ)) 1.2 % faster. The
//! maximum-hoop-stress kink angle of a pure mode-II crack (70.5°) does not depend on ν at all,
//! so the angle is expected to move by far less than its 5° tolerance.
//!
//! **The angle** is measured on the damage at the end: the particles that lost a spring, in
//! their reference positions, beyond each notch tip (x > 50 mm and on the side away from the
//! struck strip), between 5 and 40 mm from the tip; the direction through the tip that fits them
//! best (the principal axis of their second moment about the tip) gives the angle to the notch
//! direction, x. The case reports the mean of the two cracks.

use acme_core::statics::block_grid;
use acme_core::{Body, DentThreshold, FractureThreshold, LatticeOptions, Material, Mode, Scene};
use acme_shape::{Dim, Real, Vector};
use acme_sim::{ContactModel, PrescribedMotion, SimConfig, Simulation};

use crate::{CaseResult, Check, Fallible, Size};

/// Plate extent along the impact direction x (m).
pub const WIDTH: Real = 0.1;
/// Plate extent across it, y (m).
pub const HEIGHT: Real = 0.2;
/// Notch length from the struck edge (m).
pub const NOTCH_LENGTH: Real = 0.05;
/// Distance between the notches (m).
pub const NOTCH_GAP: Real = 0.05;
/// Maraging steel: Young's modulus (Pa).
pub const YOUNG: Real = 191e9;
/// Density (kg/m³).
pub const DENSITY: Real = 8000.0;
/// Fracture energy (J/m²).
pub const FRACTURE_ENERGY: Real = 22_170.0;
/// The struck strip's prescribed speed (m/s): half the 32 m/s impact.
pub const STRIP_SPEED: Real = 16.5;
/// Simulated time (s).
pub const DURATION: Real = 90e-6;
/// The measured angle of experiments (degrees).
pub const REFERENCE_ANGLE: Real = 70.0;

/// One run's set-up: the cell size and how long it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KalthoffSetup {
    /// Cell size (m); it must divide the notch positions: 100 mm / cell and 25 mm / cell whole
    /// numbers.
    pub cell: Real,
    /// Simulated time (s).
    pub duration: Real,
}

impl KalthoffSetup {
    /// `cells` across the 100 mm width, the run of [`DURATION`].
    #[must_use]
    pub fn with_cells(cells: usize) -> Self {
        Self {
            cell: WIDTH / cells as Real,
            duration: DURATION,
        }
    }
}

/// One crack's measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crack {
    /// Angle to the notch direction (degrees; 90° is straight across the plate).
    pub angle: Real,
    /// Damaged particles the fit used.
    pub points: usize,
    /// How far the damage reaches from the tip (m).
    pub length: Real,
}

/// What a run measured, and the simulation at its end (for pictures).
pub struct KalthoffRun {
    /// The crack from the notch at y = 125 mm, growing towards +y.
    pub upper: Option<Crack>,
    /// The crack from the notch at y = 75 mm, growing towards −y.
    pub lower: Option<Crack>,
    /// Particles of the plate.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Springs broken.
    pub broken: usize,
    /// Pieces at the end.
    pub pieces: usize,
    /// The reference positions (x, y; m) of the particles that lost a spring.
    pub damaged: Vec<[Real; 2]>,
    /// The simulation at the end.
    pub sim: Simulation,
}

impl KalthoffRun {
    /// The upper crack's path above its tip, in bands of `band` (m) of height: (the band's
    /// middle y, the mean x of its damaged particles beyond the tip, their count), bands
    /// without damage left out.
    #[must_use]
    pub fn upper_path(&self, band: Real) -> Vec<(Real, Real, usize)> {
        let tip = 0.5 * (HEIGHT + NOTCH_GAP);
        let bands = ((HEIGHT - tip) / band).ceil() as usize;
        (0..bands)
            .filter_map(|i| {
                let y0 = tip + band * i as Real;
                let xs: Vec<Real> = self
                    .damaged
                    .iter()
                    .filter(|p| p[1] >= y0 && p[1] < y0 + band && p[0] > NOTCH_LENGTH)
                    .map(|p| p[0])
                    .collect();
                (!xs.is_empty()).then(|| {
                    (
                        y0 + 0.5 * band,
                        xs.iter().sum::<Real>() / xs.len() as Real,
                        xs.len(),
                    )
                })
            })
            .collect()
    }

    /// The mean angle of the cracks found (degrees), `None` when neither grew.
    #[must_use]
    pub fn mean_angle(&self) -> Option<Real> {
        let a: Vec<Real> = [self.upper, self.lower]
            .iter()
            .flatten()
            .map(|c| c.angle)
            .collect();
        (!a.is_empty()).then(|| a.iter().sum::<Real>() / a.len() as Real)
    }
}

/// The notched plate, at rest, as built.
///
/// # Errors
/// A message when the cell size does not divide the geometry, or the body cannot be built.
pub fn plate(cell: Real) -> Fallible<Body> {
    let whole = |v: Real, what: &str| -> Fallible<usize> {
        let n = v / cell;
        if !(n.is_finite() && n >= 1.0 && (n - n.round()).abs() < 1e-9) {
            return Err(format!("the cell size {cell} m does not divide {what} ({v} m)").into());
        }
        Ok(n.round() as usize)
    };
    let (nx, ny) = (whole(WIDTH, "the width")?, whole(HEIGHT, "the height")?);
    let (notch, lo) = (
        whole(NOTCH_LENGTH, "the notch length")?,
        whole(0.5 * (HEIGHT - NOTCH_GAP), "the notch position")?,
    );
    let hi = ny - lo;
    let m = Material::builder("maraging steel")
        .density(DENSITY)
        .young_modulus(YOUNG)
        .dent(DentThreshold::None)
        .fracture(FractureThreshold::Energy(FRACTURE_ENERGY))
        .build()?;
    let mut body = Body::from_grid(
        &block_grid(Dim::Two, [nx, ny, 1], cell),
        &m,
        &LatticeOptions::modern(),
    )?;
    // The notches: the springs across the rows' boundaries at `lo` and `hi` whose midpoints lie
    // within the notch length (sites' x from 0; a site i spans [i, i+1) cells).
    let cut: Vec<u32> = (0..body.spring_count())
        .filter(|&s| {
            let [p, q] = body.springs.ends[s];
            let (a, b) = (
                body.particles.site[p as usize],
                body.particles.site[q as usize],
            );
            let crosses = |row: i32| a[1].min(b[1]) < row && a[1].max(b[1]) >= row;
            let mid_x = 0.5 * Real::from(a[0] + b[0]) + 0.5;
            (crosses(lo as i32) || crosses(hi as i32)) && mid_x < notch as Real
        })
        .map(|s| s as u32)
        .collect();
    body.remove_springs(&cut)?;
    body.reclassify_exposed();
    // The notches are part of the plate as made: its particles' damage counts from here.
    for (p, built) in body.particles.built_springs.iter_mut().enumerate() {
        *built = body.spring_table.of(p as u32).len() as u32;
    }
    Ok(body)
}

/// Runs the test at `setup`.
///
/// # Errors
/// A message when the plate cannot be built or the simulation stops with an error.
pub fn run(setup: KalthoffSetup) -> Fallible<KalthoffRun> {
    let l = setup.cell;
    let body = plate(l)?;
    let particles = body.particle_count();
    let (lo, hi) = (
        0.5 * (HEIGHT - NOTCH_GAP) / l,
        0.5 * (HEIGHT + NOTCH_GAP) / l,
    );
    let strip: Vec<u32> = (0..particles)
        .filter(|&p| {
            let s = body.particles.site[p];
            let y = Real::from(s[1]) + 0.5;
            s[0] == 0 && y > lo && y < hi
        })
        .map(|p| p as u32)
        .collect();
    let springs = body.spring_count();
    let margin = 0.1 * WIDTH;
    let mut scene = Scene::with_extents(
        Dim::Two,
        (
            Vector::new(-margin, -margin, 0.0),
            Vector::new(WIDTH + margin, HEIGHT + margin, 0.0),
        ),
    )?;
    let handle = scene.insert(body)?;
    // One body cut from a block grid has no embedded surface; its pieces meet through the
    // lattice's bumpers (only the crack faces could touch, and the cracks open).
    let config = SimConfig {
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config)?;
    sim.hold(
        handle,
        &strip,
        PrescribedMotion::Velocity(Vector::new(STRIP_SPEED, 0.0, 0.0)),
    )?;
    while sim.time() < setup.duration {
        sim.step()?;
    }
    let intact: usize = sim.scene().iter().map(|(_, b)| b.spring_count()).sum();
    let damaged: Vec<[Real; 2]> = sim
        .scene()
        .iter()
        .flat_map(|(_, b)| {
            (0..b.particle_count()).filter_map(move |p| {
                let has = b.spring_table.of(p as u32).len() as u32;
                let s = b.particles.site[p];
                (has < b.particles.built_springs[p])
                    .then(|| [(Real::from(s[0]) + 0.5) * l, (Real::from(s[1]) + 0.5) * l])
            })
        })
        .collect();
    let y_tip = 0.5 * (HEIGHT + NOTCH_GAP);
    let upper = fit_crack(&damaged, [NOTCH_LENGTH, y_tip], 1.0);
    let lower = fit_crack(&damaged, [NOTCH_LENGTH, HEIGHT - y_tip], -1.0);
    Ok(KalthoffRun {
        upper,
        lower,
        particles,
        steps: sim.steps(),
        broken: springs - intact,
        pieces: sim.scene().len(),
        damaged,
        sim,
    })
}

/// The crack from the tip at `tip` growing towards `side` (+1: +y) through the damaged points:
/// those beyond the tip in x and on `side` of it, 5 to 40 mm away; the angle to x of the
/// principal axis of their second moment about the tip.
fn fit_crack(damaged: &[[Real; 2]], tip: [Real; 2], side: Real) -> Option<Crack> {
    let (mut sxx, mut sxy, mut syy, mut n, mut reach) = (0.0, 0.0, 0.0, 0usize, 0.0 as Real);
    for p in damaged {
        let (dx, dy) = (p[0] - tip[0], side * (p[1] - tip[1]));
        let r = dx.hypot(dy);
        if dx <= 0.0 || dy <= 0.0 {
            continue;
        }
        reach = reach.max(r);
        if !(5e-3..=40e-3).contains(&r) {
            continue;
        }
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
        n += 1;
    }
    if n < 3 {
        return None;
    }
    // The major axis of [[sxx, sxy], [sxy, syy]]: θ = ½·atan2(2 sxy, sxx − syy).
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some(Crack {
        angle: theta.to_degrees(),
        points: n,
        length: reach,
    })
}

/// The cells across the 100 mm width of the two runs at `size`.
#[must_use]
pub fn resolutions(size: Size) -> [usize; 2] {
    match size {
        Size::Fast => [40, 80],
        Size::Full => [100, 200],
    }
}

/// `kalthoff-winkler-angle` at two resolutions: the mean crack angle against 70° ± 5°.
#[must_use]
pub fn cases(size: Size) -> Vec<CaseResult> {
    const CASE: &str = "kalthoff-winkler-angle";
    let check = Check::Absolute(5.0);
    resolutions(size)
        .into_iter()
        .map(|cells| {
            let setup = KalthoffSetup::with_cells(cells);
            match run(setup) {
                Ok(r) => {
                    let show = |c: Option<Crack>| {
                        c.map_or_else(
                            || "none".to_owned(),
                            |c| {
                                format!(
                                    "{:.1}° ({} points, reaching {:.0} mm)",
                                    c.angle,
                                    c.points,
                                    c.length * 1e3
                                )
                            },
                        )
                    };
                    let note = format!(
                        "plane-stress 4 + 4 plate {cells} × {} cells (l = {:.2} mm, {} particles), \
                         strip at {STRIP_SPEED} m/s for {:.0} µs ({} steps): {} springs broken, {} \
                         pieces; upper crack {}, lower {}",
                        2 * cells,
                        setup.cell * 1e3,
                        r.particles,
                        setup.duration * 1e6,
                        r.steps,
                        r.broken,
                        r.pieces,
                        show(r.upper),
                        show(r.lower)
                    );
                    CaseResult::new(
                        CASE,
                        Mode::Modern,
                        r.mean_angle().unwrap_or(Real::NAN),
                        REFERENCE_ANGLE,
                        check,
                    )
                    .with_note(note)
                }
                Err(e) => CaseResult::new(CASE, Mode::Modern, Real::NAN, REFERENCE_ANGLE, check)
                    .with_note(format!("error: {e}")),
            }
        })
        .collect()
}
