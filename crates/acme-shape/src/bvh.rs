//! A small bounding-volume hierarchy over triangles, in f64, for nearest-point and scan-line
//! queries (parry3d is f32, which would cost the signed distance its last seven digits).

use crate::{Real, Vector};

const LEAF_SIZE: usize = 4;

/// Peak bytes per triangle of building a [`Bvh`]: its box (48), its place in the order (4),
/// and its share of the nodes (56 per node, about one node per two triangles, doubled for the
/// growth of the node list).
pub(crate) const BVH_BYTES_PER_TRIANGLE: usize = 112;

#[derive(Clone, Debug)]
struct Node {
    lo: Vector,
    hi: Vector,
    /// Leaf: first item; inner: index of the left child (the right child is `first + 1`).
    first: u32,
    /// Leaf: number of items (> 0); inner: 0.
    count: u32,
}

/// Boxes of items (triangles) in a binary tree; `order` lists item indices leaf by leaf.
#[derive(Clone, Debug)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

pub(crate) fn triangle_box(v: &[Vector], t: [u32; 3]) -> (Vector, Vector) {
    let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
    (a.min(b).min(c), a.max(b).max(c))
}

impl Bvh {
    pub(crate) fn new(vertices: &[Vector], triangles: &[[u32; 3]]) -> Self {
        let boxes: Vec<(Vector, Vector)> = triangles
            .iter()
            .map(|&t| triangle_box(vertices, t))
            .collect();
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut nodes = vec![Node {
            lo: Vector::ZERO,
            hi: Vector::ZERO,
            first: 0,
            count: 0,
        }];
        // Explicit work list instead of recursion: (node, start, end) of `order`.
        let mut work = vec![(0usize, 0usize, order.len())];
        while let Some((node, start, end)) = work.pop() {
            let (mut lo, mut hi) = (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            );
            for &i in &order[start..end] {
                lo = lo.min(boxes[i as usize].0);
                hi = hi.max(boxes[i as usize].1);
            }
            nodes[node].lo = lo;
            nodes[node].hi = hi;
            if end - start <= LEAF_SIZE {
                nodes[node].first = start as u32;
                nodes[node].count = (end - start) as u32;
                continue;
            }
            let centre = |i: u32| boxes[i as usize].0 + boxes[i as usize].1;
            let ext = hi - lo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                centre(a)[axis].total_cmp(&centre(b)[axis])
            });
            let left = nodes.len();
            nodes[node].first = left as u32;
            nodes[node].count = 0;
            for _ in 0..2 {
                nodes.push(Node {
                    lo: Vector::ZERO,
                    hi: Vector::ZERO,
                    first: 0,
                    count: 0,
                });
            }
            work.push((left, start, mid));
            work.push((left + 1, mid, end));
        }
        Self { nodes, order }
    }

    /// Calls `visit` on every item whose box may contain a point `q` with `q[u] = p[u]` and
    /// `q[v] = p[v]` (the other two axes of `axis`) and `q[axis] <= p[axis]` when `before_only`.
    pub(crate) fn for_each_on_line(
        &self,
        axis: usize,
        p: Vector,
        before_only: bool,
        mut visit: impl FnMut(u32),
    ) {
        if self.order.is_empty() {
            return;
        }
        let (u, v) = other_axes(axis);
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            if p[u] < node.lo[u] || p[u] > node.hi[u] || p[v] < node.lo[v] || p[v] > node.hi[v] {
                continue;
            }
            if before_only && node.lo[axis] > p[axis] {
                continue;
            }
            if node.count > 0 {
                let s = node.first as usize;
                for &i in &self.order[s..s + node.count as usize] {
                    visit(i);
                }
            } else {
                stack.push(node.first as usize);
                stack.push(node.first as usize + 1);
            }
        }
    }

    /// The item minimising `dist2(item)` (a squared distance to `p` that is never less than the
    /// squared distance from `p` to the item's box), with that value.
    pub(crate) fn nearest(
        &self,
        p: Vector,
        mut dist2: impl FnMut(u32) -> Real,
    ) -> Option<(u32, Real)> {
        if self.order.is_empty() {
            return None;
        }
        let box_d2 = |n: &Node| {
            let d = (n.lo - p).max(p - n.hi).max(Vector::ZERO);
            d.length_squared()
        };
        let mut best: Option<(u32, Real)> = None;
        let mut stack = vec![(0usize, box_d2(&self.nodes[0]))];
        while let Some((n, d2)) = stack.pop() {
            if best.is_some_and(|(_, b)| d2 >= b) {
                continue;
            }
            let node = &self.nodes[n];
            if node.count > 0 {
                let s = node.first as usize;
                for &i in &self.order[s..s + node.count as usize] {
                    let d = dist2(i);
                    if best.is_none_or(|(_, b)| d < b) {
                        best = Some((i, d));
                    }
                }
            } else {
                let l = node.first as usize;
                let (dl, dr) = (box_d2(&self.nodes[l]), box_d2(&self.nodes[l + 1]));
                // Nearer child last, so it is popped first.
                if dl < dr {
                    stack.push((l + 1, dr));
                    stack.push((l, dl));
                } else {
                    stack.push((l, dl));
                    stack.push((l + 1, dr));
                }
            }
        }
        best
    }
}

/// The two axes other than `axis`, in increasing order.
#[inline]
pub(crate) fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
pub(crate) fn closest_point_on_triangle(p: Vector, a: Vector, b: Vector, c: Vector) -> Vector {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}
