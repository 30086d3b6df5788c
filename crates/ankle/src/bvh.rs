//! A small bounding-volume hierarchy over a triangle mesh for spring ray casts.
//!
//! Written here rather than taken from parry3d or bvh: the only query is "first triangle hit
//! by a segment", the crates are not in the offline registry cache, and this one is about 150
//! lines with no dependency beyond glam. Median split on the longest axis, four triangles per
//! leaf, nodes in one flat array, near child first.

use glam::DVec3;
use stancelab_core::geometry::TriMesh;

const LEAF_SIZE: usize = 4;

#[derive(Clone, Debug)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// Leaf: first index into `order`; inner: index of the left child (right is `left + 1`
    /// only for the root; stored explicitly below).
    start: u32,
    /// Leaf: triangle count; inner: 0.
    count: u32,
    /// Inner: index of the right child.
    right: u32,
}

/// A ray hit: distance along the (unit) direction, m, and the triangle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance from the origin along the unit direction, m.
    pub distance_m: f64,
    /// Index of the triangle hit.
    pub triangle: u32,
}

/// Bounding-volume hierarchy over the triangles of one mesh (positions copied in).
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    corners: Vec<[DVec3; 3]>,
    /// Per triangle: corner 0 and the edges to corners 1 and 2 (the walk's barycentric test).
    edges: Vec<[DVec3; 3]>,
    /// Triangle across each edge (v0v1, v1v2, v2v0), `u32::MAX` on the boundary.
    neighbours: Vec<[u32; 3]>,
}

impl Bvh {
    /// Builds the hierarchy. The mesh must be valid ([`TriMesh::validate`]).
    #[must_use]
    pub fn build(mesh: &TriMesh) -> Self {
        let corners: Vec<[DVec3; 3]> = (0..mesh.len()).map(|i| mesh.corners(i)).collect();
        let centroids: Vec<DVec3> = corners.iter().map(|c| (c[0] + c[1] + c[2]) / 3.0).collect();
        let mut order: Vec<u32> = (0..corners.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * corners.len() / LEAF_SIZE + 1);
        if !corners.is_empty() {
            build_node(&mut nodes, &mut order, 0, &corners, &centroids);
        }
        let edges = corners
            .iter()
            .map(|c| [c[0], c[1] - c[0], c[2] - c[0]])
            .collect();
        Self {
            nodes,
            order,
            edges,
            corners,
            neighbours: neighbours(mesh),
        }
    }

    /// Like [`Bvh::first_hit`], starting from a `hint` triangle (a previous hit): walks across
    /// edges towards the ray's crossing, up to 32 steps, before falling back to the hierarchy.
    /// The walk assumes the surface is a single sheet along the ray (a spring has one length),
    /// which holds for an articular surface facing the talus; the hint is updated to the
    /// triangle hit. Measured: 10 to 20 times faster than the hierarchy for coherent springs.
    #[must_use]
    pub fn first_hit_from(
        &self,
        origin: DVec3,
        direction: DVec3,
        max_m: f64,
        hint: &mut u32,
    ) -> Option<Hit> {
        let mut tri = *hint;
        for _ in 0..32 {
            let Some(edges) = self.edges.get(tri as usize) else {
                break;
            };
            // Barycentric coordinates scaled by |det| (same signs and order, no division until
            // the crossing is found).
            let [v0, e1, e2] = *edges;
            let p = direction.cross(e2);
            let det = e1.dot(p);
            let s = origin - v0;
            let q = s.cross(e1);
            let sign = det.signum();
            let (u, v) = (s.dot(p) * sign, direction.dot(q) * sign);
            if !(det != 0.0 && det.is_finite() && u.is_finite() && v.is_finite()) {
                break;
            }
            let w = det.abs() - u - v;
            let edge = if u < 0.0 && u <= v && u <= w {
                2
            } else if v < 0.0 && v <= w {
                0
            } else if w < 0.0 {
                1
            } else {
                // Inside this triangle: the sheet's only crossing.
                let t = e2.dot(q) / det;
                *hint = tri;
                return (t > 0.0 && t <= max_m).then_some(Hit {
                    distance_m: t,
                    triangle: tri,
                });
            };
            match self.neighbours.get(tri as usize).map(|n| n[edge]) {
                Some(next) if next != u32::MAX => tri = next,
                _ => break,
            }
        }
        let hit = self.first_hit(origin, direction, max_m);
        if let Some(h) = hit {
            *hint = h.triangle;
        }
        hit
    }

    /// The nearest triangle hit by the segment `origin + t * direction`, `0 < t <= max_m`
    /// (`direction` unit length), or `None`. Both triangle sides count.
    #[must_use]
    pub fn first_hit(&self, origin: DVec3, direction: DVec3, max_m: f64) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = direction.recip();
        let mut best: Option<Hit> = None;
        let mut limit = max_m;
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if slab_entry(node, origin, inv, limit).is_none() {
                continue;
            }
            if node.count > 0 {
                let start = node.start as usize;
                for &tri in &self.order[start..start + node.count as usize] {
                    if let Some(t) = intersect(&self.corners[tri as usize], origin, direction) {
                        if t > 0.0 && t <= limit {
                            limit = t;
                            best = Some(Hit {
                                distance_m: t,
                                triangle: tri,
                            });
                        }
                    }
                }
            } else if top + 2 <= stack.len() {
                let left = stack[top] + 1;
                let right = node.right;
                let dl = slab_entry(&self.nodes[left as usize], origin, inv, limit);
                let dr = slab_entry(&self.nodes[right as usize], origin, inv, limit);
                // Push the farther first so the nearer is visited first.
                match (dl, dr) {
                    (Some(a), Some(b)) if a <= b => {
                        stack[top] = right;
                        stack[top + 1] = left;
                        top += 2;
                    }
                    (Some(_), Some(_)) => {
                        stack[top] = left;
                        stack[top + 1] = right;
                        top += 2;
                    }
                    (Some(_), None) => {
                        stack[top] = left;
                        top += 1;
                    }
                    (None, Some(_)) => {
                        stack[top] = right;
                        top += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        best
    }
}

fn build_node(
    nodes: &mut Vec<Node>,
    order: &mut [u32],
    offset: usize,
    corners: &[[DVec3; 3]],
    centroids: &[DVec3],
) -> u32 {
    let (mut min, mut max) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &t in order.iter() {
        for p in corners[t as usize] {
            min = min.min(p);
            max = max.max(p);
        }
    }
    let index = nodes.len() as u32;
    nodes.push(Node {
        min,
        max,
        start: offset as u32,
        count: order.len() as u32,
        right: 0,
    });
    if order.len() <= LEAF_SIZE {
        return index;
    }
    let extent = max - min;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
    });
    let (left, right) = order.split_at_mut(mid);
    build_node(nodes, left, offset, corners, centroids);
    let right_index = build_node(nodes, right, offset + mid, corners, centroids);
    let node = &mut nodes[index as usize];
    node.count = 0;
    node.right = right_index;
    index
}

/// Entry distance of the segment `[0, limit]` into the node's box, or `None` if it misses.
fn slab_entry(node: &Node, origin: DVec3, inv: DVec3, limit: f64) -> Option<f64> {
    let t1 = (node.min - origin) * inv;
    let t2 = (node.max - origin) * inv;
    let near = t1.min(t2).max_element().max(0.0);
    let far = t1.max(t2).min_element().min(limit);
    (near <= far).then_some(near)
}

/// Edge neighbours of each triangle. Only edges shared by exactly two triangles link: at a
/// non-manifold edge of a triangle soup (OpenSim's tibia) the walk stops and the hierarchy
/// answers, so the nearest hit is never skipped.
fn neighbours(mesh: &TriMesh) -> Vec<[u32; 3]> {
    let mut edges = std::collections::HashMap::with_capacity(3 * mesh.len());
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            edges
                .entry((a.min(b), a.max(b)))
                .or_insert_with(Vec::new)
                .push((t as u32, e));
        }
    }
    let mut out = vec![[u32::MAX; 3]; mesh.len()];
    for list in edges.values() {
        if let [(t0, e0), (t1, e1)] = list[..] {
            out[t0 as usize][e0] = t1;
            out[t1 as usize][e1] = t0;
        }
    }
    out
}

/// Moller-Trumbore ray-triangle intersection (both sides); the ray parameter or `None`.
fn intersect(tri: &[DVec3; 3], origin: DVec3, direction: DVec3) -> Option<f64> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-30 {
        return None;
    }
    let inv_det = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) * inv_det)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stancelab_core::geometry::primitives::flat_plate;

    #[test]
    fn matches_brute_force_on_a_plate() {
        // A 20 mm plate of 800 triangles, lifted to z = 3 mm; vertical rays from below hit at 3 mm.
        let mut plate = flat_plate(0.02, 20);
        for p in &mut plate.positions {
            p.z = 0.003 + 0.001 * p.x;
        }
        let bvh = Bvh::build(&plate);
        for k in 0..50 {
            let x = -0.009 + 0.018 * f64::from(k) / 49.0;
            let origin = DVec3::new(x, 0.3 * x, 0.0);
            let hit = bvh
                .first_hit(origin, DVec3::Z, 0.01)
                .expect("inside the plate");
            let brute = (0..plate.len())
                .filter_map(|i| intersect(&plate.corners(i), origin, DVec3::Z))
                .fold(f64::INFINITY, f64::min);
            // Same floating-point operations: identical to rounding.
            assert!((hit.distance_m - brute).abs() < 1e-15);
            assert!((hit.distance_m - (0.003 + 0.001 * x)).abs() < 1e-12);
        }
        assert!(
            bvh.first_hit(DVec3::ZERO, DVec3::Z, 0.002).is_none(),
            "beyond max"
        );
        assert!(bvh
            .first_hit(DVec3::new(0.05, 0.0, 0.0), DVec3::Z, 1.0)
            .is_none());
    }
}
