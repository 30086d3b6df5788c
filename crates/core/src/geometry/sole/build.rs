//! Triangulates the right-foot sole: a Delaunay plantar patch inside the outline, cut along
//! the MTP line, and a rounded edge that wraps up the sides.

use std::collections::HashSet;

use delaunator::Point;
use glam::{DVec2, DVec3};

use super::outline::{
    contains, dense_outline, resample, ring_distance, segment_distance, split_at_line,
};
use super::relief::Anatomy;
use super::Segment;

/// Lattice points closer than this many local edge lengths to the outline or the cut are
/// dropped, so that outline and cut edges are Gabriel edges and so appear in the Delaunay
/// triangulation.
const CLEARANCE_EDGES: f64 = 0.6;
/// Rings of the rounded edge per local edge length of arc: the edge is the most curved part of
/// the sole and is meshed finer across (curvature-graded, as a CT-derived sole surface is).
const RINGS_PER_EDGE: f64 = 3.4;

/// The right-foot sole before mirroring and attribute assignment.
pub(super) struct Surface {
    /// Vertex positions, m; the lowest is at z = 0.
    pub positions: Vec<DVec3>,
    /// Triangles, counter-clockwise seen from outside (normals down on the plantar patch).
    pub triangles: Vec<[u32; 3]>,
    /// Segment of each triangle.
    pub segment: Vec<Segment>,
    /// True for triangles of the rounded edge, false for the plantar patch.
    pub rounded_edge: Vec<bool>,
    /// The dense outline the sole was cut from (plan, m), counter-clockwise from above.
    pub outline: Vec<DVec2>,
    /// How far the surface was moved back along x to put its rearmost point at x = 0, m:
    /// anatomy-frame x = surface x + this.
    pub x_shift_m: f64,
}

/// Why the triangulation failed; reaching this is a bug in the generator, not in the input.
#[derive(Debug)]
pub(super) struct BuildFailure(pub &'static str);

/// The rim of the sole: outline samples (the toes arc from one MTP cut crossing, then the foot
/// arc from the other) and, per sample, the outward normal, the rounded edge's radius and
/// height, and the inner point where the plantar patch ends.
struct Rim {
    /// Outline samples (plan, m).
    outer: Vec<DVec2>,
    /// Samples `0..toes_columns` belong to the toes.
    toes_columns: usize,
    /// Outward unit normal (plan) at each sample.
    normals: Vec<DVec2>,
    /// Rounded-edge radius (plan), m.
    radii: Vec<f64>,
    /// Rounded-edge height, m.
    heights: Vec<f64>,
    /// The plantar patch's boundary: each sample moved inwards by its radius.
    inner: Vec<DVec2>,
}

/// The plantar patch: its points (inner ring first, then the cut, then the lattice), the
/// chain of point indices along the MTP cut, and the cut's ends.
struct Plantar {
    /// Points (plan, m).
    points: Vec<DVec2>,
    /// Indices of the points along the cut, from one rim crossing to the other.
    cut_chain: Vec<u32>,
    /// The cut's ends on the inner ring.
    cut: (DVec2, DVec2),
}

/// Vertices and triangles as they are assembled, before the final shift to the origin.
struct Parts {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    segment: Vec<Segment>,
    rounded_edge: Vec<bool>,
}

/// Builds the right-foot sole for `anatomy` with base edge length `edge_m`.
pub(super) fn build(anatomy: &Anatomy, edge_m: f64) -> Result<Surface, BuildFailure> {
    let outline = dense_outline(anatomy.length_m, anatomy.width_m);
    let rim = rim(anatomy, &outline, edge_m)?;
    let plantar = plantar_points(anatomy, &rim, edge_m);
    let triangles = plantar_triangles(&plantar, &rim.inner)?;
    let segment = plantar_segments(anatomy, &plantar, &triangles);
    let mut parts = Parts {
        rounded_edge: vec![false; triangles.len()],
        positions: plantar
            .points
            .iter()
            .map(|p| p.extend(anatomy.relief_m(*p)))
            .collect(),
        triangles,
        segment,
    };
    add_rounded_edge(&rim, plantar.points.len(), edge_m, &mut parts);
    // The lowest point at z = 0 and the rearmost at x = 0 exactly (outline samples lie on the
    // dense outline, so within a fraction of a millimetre of its rearmost point already).
    let Parts {
        mut positions,
        triangles,
        segment,
        rounded_edge,
    } = parts;
    let lowest = positions.iter().fold(f64::INFINITY, |m, p| m.min(p.z));
    let rearmost = positions.iter().fold(f64::INFINITY, |m, p| m.min(p.x));
    for p in &mut positions {
        p.z -= lowest;
        p.x -= rearmost;
    }
    let outline = outline
        .iter()
        .map(|p| DVec2::new(p.x - rearmost, p.y))
        .collect();
    Ok(Surface {
        positions,
        triangles,
        segment,
        rounded_edge,
        outline,
        x_shift_m: rearmost,
    })
}

/// Samples the outline (graded by the anatomy's spacing) split at the MTP cut, with the
/// rounded edge's shape at each sample.
fn rim(anatomy: &Anatomy, outline: &[DVec2], edge_m: f64) -> Result<Rim, BuildFailure> {
    let spacing = |p: DVec2| anatomy.spacing_m(p, edge_m);
    let [toes_arc, foot_arc] = split_at_line(outline, anatomy.cut[0], anatomy.cut[1]).ok_or(
        BuildFailure("the MTP cut line does not cross the outline twice"),
    )?;
    let mut outer = resample(&toes_arc, spacing);
    let toes_columns = outer.len();
    outer.extend(resample(&foot_arc, spacing));
    let n = outer.len();
    let normals: Vec<DVec2> = (0..n)
        .map(|i| {
            let t = outer[(i + 1) % n] - outer[(i + n - 1) % n];
            DVec2::new(t.y, -t.x).normalize()
        })
        .collect();
    let radii: Vec<f64> = outer.iter().map(|p| anatomy.rim_radius_m(*p)).collect();
    let heights: Vec<f64> = outer.iter().map(|p| anatomy.rim_height_m(*p)).collect();
    let inner: Vec<DVec2> = (0..n).map(|i| outer[i] - normals[i] * radii[i]).collect();
    for i in 0..n {
        let j = (i + 1) % n;
        if (inner[j] - inner[i]).dot(outer[j] - outer[i]) <= 0.0 {
            return Err(BuildFailure(
                "the rounded edge folds over: rim radius exceeds the outline curvature radius",
            ));
        }
    }
    Ok(Rim {
        outer,
        toes_columns,
        normals,
        radii,
        heights,
        inner,
    })
}

/// Plantar points: the inner ring, the cut, then a hexagonal lattice graded by the anatomy's
/// spacing, kept clear of the ring and the cut.
fn plantar_points(anatomy: &Anatomy, rim: &Rim, edge_m: f64) -> Plantar {
    let spacing = |p: DVec2| anatomy.spacing_m(p, edge_m);
    let inner = &rim.inner;
    let (cut_a, cut_b) = (inner[0], inner[rim.toes_columns]);
    let mut points: Vec<DVec2> = inner.clone();
    let cut_points = resample(&[cut_a, cut_b], spacing);
    let cut_first = points.len();
    points.extend(cut_points.iter().skip(1));
    let cut_chain: Vec<u32> = std::iter::once(0)
        .chain((cut_first..points.len()).map(|i| i as u32))
        .chain(std::iter::once(rim.toes_columns as u32))
        .collect();
    let (lo, hi) = inner.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let mut x = lo.x;
    let mut row = 0usize;
    while x < hi.x {
        let mut y = lo.y
            + if row % 2 == 1 {
                0.5 * spacing(DVec2::new(x, lo.y))
            } else {
                0.0
            };
        while y < hi.y {
            let p = DVec2::new(x, y);
            let h = spacing(p);
            if contains(inner, p)
                && ring_distance(inner, p) >= CLEARANCE_EDGES * h
                && segment_distance(p, cut_a, cut_b) >= CLEARANCE_EDGES * h
            {
                points.push(p);
            }
            y += h;
        }
        x += spacing(DVec2::new(x, 0.0)) * 0.75f64.sqrt();
        row += 1;
    }
    Plantar {
        points,
        cut_chain,
        cut: (cut_a, cut_b),
    }
}

/// The Delaunay triangles of the plantar points inside the inner ring, facing down; checks that
/// every ring and cut edge is an edge of the triangulation.
fn plantar_triangles(plantar: &Plantar, inner: &[DVec2]) -> Result<Vec<[u32; 3]>, BuildFailure> {
    let plan = &plantar.points;
    let n = inner.len();
    let points: Vec<Point> = plan.iter().map(|p| Point { x: p.x, y: p.y }).collect();
    let delaunay = delaunator::triangulate(&points);
    let mut triangles = Vec::with_capacity(delaunay.len() + 2 * n * 8);
    for t in delaunay.triangles.chunks_exact(3) {
        let (a, b, c) = (plan[t[0]], plan[t[1]], plan[t[2]]);
        if contains(inner, (a + b + c) / 3.0) {
            // The sole faces down: clockwise seen from above.
            if (b - a).perp_dot(c - a) > 0.0 {
                triangles.push([t[0] as u32, t[2] as u32, t[1] as u32]);
            } else {
                triangles.push([t[0] as u32, t[1] as u32, t[2] as u32]);
            }
        }
    }
    let edges: HashSet<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    let has_edge = |a: u32, b: u32| edges.contains(&(a.min(b), a.max(b)));
    if !(0..n).all(|i| has_edge(i as u32, ((i + 1) % n) as u32)) {
        return Err(BuildFailure(
            "an outline edge is missing from the plantar triangulation",
        ));
    }
    if !plantar.cut_chain.windows(2).all(|w| has_edge(w[0], w[1])) {
        return Err(BuildFailure(
            "an MTP cut edge is missing from the plantar triangulation",
        ));
    }
    Ok(triangles)
}

/// The segment of each plantar triangle: toes on the toe pads' side of the cut.
fn plantar_segments(anatomy: &Anatomy, plantar: &Plantar, triangles: &[[u32; 3]]) -> Vec<Segment> {
    let plan = &plantar.points;
    let (cut_a, cut_b) = plantar.cut;
    let cut_normal = (cut_b - cut_a).perp();
    let toes_sign = (anatomy.pads[0] - cut_a).dot(cut_normal).signum();
    triangles
        .iter()
        .map(|t| {
            let c = (plan[t[0] as usize] + plan[t[1] as usize] + plan[t[2] as usize]) / 3.0;
            if (c - cut_a).dot(cut_normal) * toes_sign > 0.0 {
                Segment::Toes
            } else {
                Segment::Foot
            }
        })
        .collect()
}

/// Rounded edge: rings on a quarter ellipse from the plantar ring (vertices `0..n` of `parts`)
/// out to the outline and up, meshed `RINGS_PER_EDGE` rings per edge length of arc; appends its
/// vertices after the `plantar_len` plantar points and its triangles, facing outwards.
fn add_rounded_edge(rim: &Rim, plantar_len: usize, edge_m: f64, parts: &mut Parts) {
    let Rim {
        normals,
        radii,
        heights,
        inner,
        toes_columns,
        ..
    } = rim;
    let n = rim.outer.len();
    // Ramanujan's approximation of the quarter-ellipse arc.
    let arc = radii
        .iter()
        .zip(heights)
        .map(|(a, b)| {
            std::f64::consts::FRAC_PI_4 * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt())
        })
        .fold(0.0f64, f64::max);
    let rings = ((arc / edge_m) * RINGS_PER_EDGE).ceil().max(2.0) as usize;
    let ring_vertex = |k: usize, i: usize| -> u32 {
        if k == 0 {
            i as u32
        } else {
            (plantar_len + (k - 1) * n + i) as u32
        }
    };
    // Ring k of column i sits at ellipse angle thetas[i][k], spaced evenly in arc length.
    let thetas: Vec<Vec<f64>> = (0..n)
        .map(|i| even_arc_angles(radii[i], heights[i], rings))
        .collect();
    let positions = &mut parts.positions;
    let ring_point = |k: usize, i: usize| {
        let theta = thetas[i][k];
        let xy = inner[i] + normals[i] * radii[i] * libm::sin(theta);
        xy.extend(positions[i].z + heights[i] * (1.0 - libm::cos(theta)))
    };
    let ring: Vec<DVec3> = (1..=rings)
        .flat_map(|k| (0..n).map(move |i| (k, i)))
        .map(|(k, i)| ring_point(k, i))
        .collect();
    positions.extend(ring);
    for k in 0..rings {
        for i in 0..n {
            let theta_mid = 0.5 * (thetas[i][k] + thetas[i][k + 1]);
            let j = (i + 1) % n;
            let [a, b, c, d] = [
                ring_vertex(k, i),
                ring_vertex(k, j),
                ring_vertex(k + 1, j),
                ring_vertex(k + 1, i),
            ];
            // Outward normal of the ellipse (x = a sin t, z = b (1 - cos t)): (b sin t, -a cos t).
            let (a_mid, b_mid) = (0.5 * (radii[i] + radii[j]), 0.5 * (heights[i] + heights[j]));
            let outward = (normals[i] + normals[j]).normalize() * (b_mid * libm::sin(theta_mid));
            let outward = outward.extend(-a_mid * libm::cos(theta_mid));
            let p = |v: u32| parts.positions[v as usize];
            // Split along the shorter diagonal.
            let quad = if p(a).distance(p(c)) <= p(b).distance(p(d)) {
                [[a, b, c], [a, c, d]]
            } else {
                [[a, b, d], [b, c, d]]
            };
            let seg = if i < *toes_columns {
                Segment::Toes
            } else {
                Segment::Foot
            };
            for mut t in quad {
                let normal = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
                if normal.dot(outward) < 0.0 {
                    t.swap(1, 2);
                }
                parts.triangles.push(t);
                parts.segment.push(seg);
                parts.rounded_edge.push(true);
            }
        }
    }
}

/// Angles `0 = t_0 < ... < t_rings = pi / 2` that split the quarter ellipse
/// `(a sin t, b (1 - cos t))` into arcs of equal length.
fn even_arc_angles(a: f64, b: f64, rings: usize) -> Vec<f64> {
    const SAMPLES: usize = 256;
    let angle = |s: usize| std::f64::consts::FRAC_PI_2 * s as f64 / SAMPLES as f64;
    let mut cum = vec![0.0; SAMPLES + 1];
    for s in 1..=SAMPLES {
        let (t0, t1) = (angle(s - 1), angle(s));
        let d = libm::hypot(
            a * (libm::sin(t1) - libm::sin(t0)),
            b * (libm::cos(t0) - libm::cos(t1)),
        );
        cum[s] = cum[s - 1] + d;
    }
    let total = cum[SAMPLES];
    let mut out = Vec::with_capacity(rings + 1);
    let mut s = 1;
    for k in 0..=rings {
        let target = total * k as f64 / rings as f64;
        while s < SAMPLES && cum[s] < target {
            s += 1;
        }
        let f = ((target - cum[s - 1]) / (cum[s] - cum[s - 1]).max(1e-300)).clamp(0.0, 1.0);
        out.push(angle(s - 1) + f * (angle(s) - angle(s - 1)));
    }
    out
}
