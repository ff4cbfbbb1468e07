//! Simple polygons in the plane z = 0 (thesis id 2), concave allowed; holes are extra shells.

use glam::DVec2;

use crate::budget::budgeted_patches;
use crate::error::{MIN_LENGTH, ShapeError, check_derived, check_finite, invalid};
use crate::exact::{orient2d, orient2d_sos};
use crate::{Real, SurfacePatch, Vector};

/// A simple polygon (no two edges touch except neighbours at their shared vertex).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Counter-clockwise.
    vertices: Vec<DVec2>,
    area: Real,
}

impl Polygon {
    /// A polygon through `vertices` in order, closed back to the first. Either orientation is
    /// accepted; a clockwise polygon is reversed, so [`Polygon::vertices`] is always
    /// counter-clockwise (outward normals to the right of each edge).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`vertices`) for fewer than three vertices, a coordinate
    /// that is not finite or beyond ±[`crate::MAX_COORDINATE`], an extent below
    /// [`crate::MIN_LENGTH`], a repeated consecutive vertex or zero area;
    /// [`ShapeError::SelfIntersecting`] when two edges cross or touch;
    /// [`ShapeError::Overflow`] (`vertices`) when the area or the perimeter overflows.
    pub fn new(vertices: Vec<DVec2>) -> Result<Self, ShapeError> {
        if vertices.len() < 3 {
            return Err(invalid(
                "vertices",
                format!(
                    "a polygon needs at least 3 vertices, got {}",
                    vertices.len()
                ),
            ));
        }
        for v in &vertices {
            check_finite("vertices", &v.to_array())?;
        }
        let (lo, hi) = bounds(&vertices);
        let extent = (hi - lo).max_element();
        if extent < MIN_LENGTH {
            return Err(invalid(
                "vertices",
                format!("the polygon's extent {extent} is below MIN_LENGTH = {MIN_LENGTH:e}"),
            ));
        }
        let n = vertices.len();
        for i in 0..n {
            if vertices[i] == vertices[(i + 1) % n] {
                return Err(invalid(
                    "vertices",
                    format!("vertex {i} repeats at {}: zero-length edge", (i + 1) % n),
                ));
            }
        }
        if let Some((first, second)) = first_self_intersection(&vertices) {
            return Err(ShapeError::SelfIntersecting {
                field: "vertices",
                first,
                second,
            });
        }
        let signed = signed_area(&vertices);
        check_derived("vertices", "area", signed)?;
        if signed == 0.0 {
            return Err(invalid("vertices", "the polygon encloses zero area"));
        }
        let perimeter: Real = (0..n)
            .map(|i| (vertices[(i + 1) % n] - vertices[i]).length())
            .sum();
        check_derived("vertices", "perimeter", perimeter)?;
        let mut vertices = vertices;
        if signed < 0.0 {
            vertices.reverse();
        }
        Ok(Self {
            vertices,
            area: signed.abs(),
        })
    }

    /// The vertices, counter-clockwise.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Edge i, from vertex i to vertex i + 1.
    pub(crate) fn edges(&self) -> impl Iterator<Item = [DVec2; 2]> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| [self.vertices[i], self.vertices[(i + 1) % n]])
    }

    /// Lower and upper corners of the bounding box (z = 0).
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        let (lo, hi) = bounds(&self.vertices);
        (lo.extend(0.0), hi.extend(0.0))
    }

    /// The enclosed area (shoelace formula).
    #[must_use]
    pub fn area(&self) -> Real {
        self.area
    }

    /// The sum of the edge lengths.
    #[must_use]
    pub fn perimeter(&self) -> Real {
        self.edges().map(|[a, b]| (b - a).length()).sum()
    }

    /// Inside, decided exactly: a point on an edge counts as shifted by (ε, ε²), the same rule
    /// the rasteriser applies to every cell centre.
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        contains_segments(self.edges(), p)
    }

    /// Distance to the nearest edge, negative inside.
    #[must_use]
    pub fn signed_distance(&self, p: DVec2) -> Real {
        let d = self
            .edges()
            .map(|[a, b]| point_segment_distance(p, a, b))
            .fold(Real::INFINITY, Real::min);
        if self.contains(p) { -d } else { d }
    }

    /// Each edge cut into equal pieces no longer than `max_size`, with the edge's outward normal.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        budgeted_patches(
            max_size,
            |m| self.patch_count(m),
            |m, out| self.patches_into(m, out),
        )
    }

    pub(crate) fn patch_count(&self, max_size: Real) -> Real {
        segment_patch_count(self.edges(), max_size)
    }

    pub(crate) fn patches_into(&self, max_size: Real, out: &mut Vec<SurfacePatch>) {
        segment_patches(self.edges(), max_size, out);
    }
}

/// How many pieces [`segment_patches`] makes.
pub(crate) fn segment_patch_count(edges: impl Iterator<Item = [DVec2; 2]>, max_size: Real) -> Real {
    edges
        .map(|[a, b]| ((b - a).length() / max_size).ceil().max(1.0))
        .sum()
}

/// Pieces of polyline edges (counter-clockwise, outward to the right).
pub(crate) fn segment_patches(
    edges: impl Iterator<Item = [DVec2; 2]>,
    max_size: Real,
    out: &mut Vec<SurfacePatch>,
) {
    for [a, b] in edges {
        let d = b - a;
        let len = d.length();
        let n = ((len / max_size).ceil() as usize).max(1);
        let normal = DVec2::new(d.y, -d.x) / len;
        for k in 0..n {
            let t = (k as Real + 0.5) / n as Real;
            out.push(SurfacePatch {
                centroid: (a + t * d).extend(0.0),
                normal: normal.extend(0.0),
                area: len / n as Real,
            });
        }
    }
}

/// Crossing-number test along +x with the (ε, ε²) perturbation of `p`.
pub(crate) fn contains_segments(edges: impl Iterator<Item = [DVec2; 2]>, p: DVec2) -> bool {
    let mut inside = false;
    for [a, b] in edges {
        if let Some(before) = crossing_before_x(a, b, p) {
            inside ^= before;
        }
    }
    inside
}

/// For the line along x through p: `None` when edge ab does not cross it, else whether the
/// crossing lies before (at smaller x than) p.
#[inline]
pub(crate) fn crossing_before_x(a: DVec2, b: DVec2, p: DVec2) -> Option<bool> {
    let (a_below, b_below) = (a.y <= p.y, b.y <= p.y);
    if a_below == b_below {
        return None;
    }
    let (lo, hi) = if a_below { (a, b) } else { (b, a) };
    Some(orient2d_sos(lo.to_array(), hi.to_array(), p.to_array()) < 0)
}

/// For the line along y through p: `None` when edge ab does not cross it, else whether the
/// crossing lies before (at smaller y than) p.
#[inline]
pub(crate) fn crossing_before_y(a: DVec2, b: DVec2, p: DVec2) -> Option<bool> {
    let (a_left, b_left) = (a.x <= p.x, b.x <= p.x);
    if a_left == b_left {
        return None;
    }
    let (left, right) = if a_left { (a, b) } else { (b, a) };
    Some(orient2d_sos(left.to_array(), right.to_array(), p.to_array()) > 0)
}

pub(crate) fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> Real {
    let d = b - a;
    let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    (p - (a + t * d)).length()
}

pub(crate) fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    points.iter().fold(
        (
            DVec2::splat(Real::INFINITY),
            DVec2::splat(Real::NEG_INFINITY),
        ),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Twice-halved shoelace sum, taken about the first vertex to limit cancellation.
pub(crate) fn signed_area(v: &[DVec2]) -> Real {
    let o = v[0];
    let n = v.len();
    let mut s = 0.0;
    for i in 1..n - 1 {
        s += (v[i] - o).perp_dot(v[i + 1] - o);
    }
    0.5 * s
}

fn on_segment(a: DVec2, b: DVec2, c: DVec2) -> bool {
    // c is collinear with ab: inside the closed box of ab means on the closed segment.
    c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
}

/// Closed segments ab and cd share a point (exact).
fn segments_touch(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (pa, pb, pc, pd) = (a.to_array(), b.to_array(), c.to_array(), d.to_array());
    let o1 = orient2d(pa, pb, pc);
    let o2 = orient2d(pa, pb, pd);
    let o3 = orient2d(pc, pd, pa);
    let o4 = orient2d(pc, pd, pb);
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && on_segment(a, b, c))
        || (o2 == 0 && on_segment(a, b, d))
        || (o3 == 0 && on_segment(c, d, a))
        || (o4 == 0 && on_segment(c, d, b))
}

/// The first pair of edges of the closed polygon `v` that cross, touch or (for neighbours)
/// fold back onto each other; a sweep over x keeps it near-linear for curve tessellations.
pub(crate) fn first_self_intersection(v: &[DVec2]) -> Option<(usize, usize)> {
    let n = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % n]);
    let mut order: Vec<usize> = (0..n).collect();
    let min_x = |i: usize| {
        let (a, b) = edge(i);
        a.x.min(b.x)
    };
    order.sort_by(|&i, &j| min_x(i).total_cmp(&min_x(j)));
    for (pos, &i) in order.iter().enumerate() {
        let (a, b) = edge(i);
        let max_x = a.x.max(b.x);
        let (ylo, yhi) = (a.y.min(b.y), a.y.max(b.y));
        for &j in &order[pos + 1..] {
            let (c, d) = edge(j);
            if c.x.min(d.x) > max_x {
                break;
            }
            if c.y.max(d.y) < ylo || c.y.min(d.y) > yhi {
                continue;
            }
            let (first, second) = (i.min(j), i.max(j));
            let adjacent = second == first + 1 || (first == 0 && second == n - 1);
            let hit = if adjacent {
                // Neighbours share one vertex; they must not run back along each other.
                let (p, shared, q) = if second == first + 1 {
                    (v[first], v[second], v[(second + 1) % n])
                } else {
                    (v[n - 1], v[0], v[1])
                };
                orient2d(p.to_array(), shared.to_array(), q.to_array()) == 0
                    && (q - shared).dot(p - shared) > 0.0
            } else {
                segments_touch(a, b, c, d)
            };
            if hit {
                return Some((first, second));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Vec<DVec2> {
        [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect()
    }

    #[test]
    fn l_shape_area_orientation_and_containment() {
        let mut cw = l_shape();
        cw.reverse();
        let p = Polygon::new(cw).unwrap();
        assert_eq!(p.area(), 3.0);
        assert_eq!(p.perimeter(), 8.0);
        assert!(signed_area(p.vertices()) > 0.0);
        assert!(p.contains(DVec2::new(0.5, 1.5)));
        assert!(!p.contains(DVec2::new(1.5, 1.5)));
        // On the reflex vertex and on edges: the (ε, ε²) shift decides, consistently.
        assert!(!p.contains(DVec2::new(1.0, 1.0)));
        assert!(p.contains(DVec2::new(0.0, 0.5)));
        assert!(!p.contains(DVec2::new(2.0, 0.5)));
        assert!((p.signed_distance(DVec2::new(0.5, 0.5)) + 0.5).abs() < 1e-15);
        assert!((p.signed_distance(DVec2::new(1.5, 1.5)) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn bad_polygons_are_rejected() {
        let v = |pts: &[(f64, f64)]| pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        assert!(matches!(
            Polygon::new(v(&[(0.0, 0.0), (1.0, 0.0)])),
            Err(ShapeError::InvalidField {
                field: "vertices",
                ..
            })
        ));
        assert!(Polygon::new(v(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)])).is_err());
        assert!(Polygon::new(v(&[(0.0, 0.0), (Real::NAN, 0.0), (0.0, 1.0)])).is_err());
        // A bow tie.
        assert!(matches!(
            Polygon::new(v(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)])),
            Err(ShapeError::SelfIntersecting { .. })
        ));
        // Touching at a vertex (two squares meeting at a corner, as one loop).
        assert!(
            Polygon::new(v(&[
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (2.0, 1.0),
                (2.0, 2.0),
                (1.0, 2.0),
                (1.0, 1.0),
                (0.0, 1.0)
            ]))
            .is_err()
        );
        assert!(Polygon::new(v(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)])).is_err());
    }

    #[test]
    fn patches_sum_to_perimeter_with_outward_normals() {
        let p = Polygon::new(l_shape()).unwrap();
        let patches = p.surface_patches(0.3).unwrap();
        let total: Real = patches.iter().map(|q| q.area).sum();
        assert!((total - 8.0).abs() < 1e-12);
        for q in &patches {
            let probe = q.centroid.truncate() + 1e-6 * q.normal.truncate();
            assert!(!p.contains(probe));
            assert!(q.area <= 0.3);
        }
    }
}
