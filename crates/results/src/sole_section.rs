//! The sole mesh split by segment: vertices on the MTP boundary, shared by foot and toe
//! triangles, are duplicated so each vertex moves with exactly one segment's pose.

use std::collections::HashMap;

use stancelab_core::geometry::{Segment, SoleMesh};

use crate::document::SoleSection;
use crate::error::ResultsError;

/// The segments in the order the document indexes them.
pub const SEGMENTS: [Segment; 2] = [Segment::Foot, Segment::Toes];

fn segment_index(segment: Segment) -> u8 {
    match segment {
        Segment::Foot => 0,
        Segment::Toes => 1,
    }
}

/// The sole section of `sole`: triangles keep their order (triangle `i` is element `i`);
/// vertices are renumbered per segment, a shared vertex once for each segment using it.
///
/// # Errors
/// [`ResultsError::Length`] when the segment list does not match the triangles,
/// [`ResultsError::Vertex`] for a triangle naming a missing vertex.
pub fn sole_section(sole: &SoleMesh) -> Result<SoleSection, ResultsError> {
    let mesh = &sole.mesh;
    let n = mesh.triangles.len();
    if sole.segment.len() != n {
        return Err(ResultsError::Length {
            what: "sole segment list".into(),
            found: sole.segment.len(),
            expected: n,
        });
    }
    let mut index: HashMap<(u32, u8), u32> = HashMap::new();
    let mut positions_m = Vec::with_capacity(mesh.positions.len() * 3);
    let mut vertex_segment = Vec::with_capacity(mesh.positions.len());
    let mut triangles = Vec::with_capacity(n * 3);
    let mut triangle_segment = Vec::with_capacity(n);
    let mut triangle_area_m2 = Vec::with_capacity(n);
    for (t, (tri, &segment)) in mesh.triangles.iter().zip(&sole.segment).enumerate() {
        let s = segment_index(segment);
        let mut corners = [glam::DVec3::ZERO; 3];
        for (corner, &v) in corners.iter_mut().zip(tri) {
            let Some(&p) = mesh.positions.get(v as usize) else {
                return Err(ResultsError::Vertex {
                    triangle: t,
                    vertex: v,
                    vertices: mesh.positions.len(),
                });
            };
            *corner = p;
            let next = u32::try_from(vertex_segment.len()).unwrap_or(u32::MAX);
            let k = *index.entry((v, s)).or_insert_with(|| {
                positions_m.extend_from_slice(&p.to_array());
                vertex_segment.push(s);
                next
            });
            triangles.push(k);
        }
        triangle_segment.push(s);
        let [a, b, c] = corners;
        triangle_area_m2.push(0.5 * (b - a).cross(c - a).length());
    }
    Ok(SoleSection {
        segments: SEGMENTS.to_vec(),
        positions_m,
        triangles,
        triangle_segment,
        vertex_segment,
        triangle_area_m2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use stancelab_core::geometry::{Side, SoleParams};

    fn sole() -> SoleMesh {
        SoleMesh::generate(&SoleParams::new(Side::Right, 0.26, 0.10)).expect("default sole")
    }

    #[test]
    fn every_triangle_uses_vertices_of_its_own_segment_at_the_original_positions() {
        let sole = sole();
        let section = sole_section(&sole).expect("section");
        assert_eq!(section.triangle_segment.len(), sole.mesh.triangles.len());
        for (t, tri) in sole.mesh.triangles.iter().enumerate() {
            let s = section.triangle_segment[t];
            assert_eq!(SEGMENTS[s as usize], sole.segment[t]);
            for (c, &v) in tri.iter().enumerate() {
                let k = section.triangles[3 * t + c] as usize;
                assert_eq!(section.vertex_segment[k], s, "triangle {t} corner {c}");
                let p = &section.positions_m[3 * k..3 * k + 3];
                // Copied, not recomputed: bit-exact.
                assert_eq!(p, sole.mesh.positions[v as usize].to_array());
            }
        }
    }

    #[test]
    fn only_vertices_on_the_mtp_boundary_are_duplicated() {
        let sole = sole();
        let section = sole_section(&sole).expect("section");
        // Vertices used by both segments in the original mesh.
        let mut used = vec![[false; 2]; sole.mesh.positions.len()];
        for (tri, &seg) in sole.mesh.triangles.iter().zip(&sole.segment) {
            for &v in tri {
                used[v as usize][segment_index(seg) as usize] = true;
            }
        }
        let shared = used.iter().filter(|u| u[0] && u[1]).count();
        let referenced = used.iter().filter(|u| u[0] || u[1]).count();
        assert!(shared > 0, "the parametric sole has a foot/toes boundary");
        assert_eq!(section.vertex_segment.len(), referenced + shared);
        assert_eq!(section.positions_m.len(), 3 * section.vertex_segment.len());
    }

    #[test]
    fn triangle_areas_are_the_mesh_triangle_areas() {
        let sole = sole();
        let section = sole_section(&sole).expect("section");
        for (t, &area) in section.triangle_area_m2.iter().enumerate() {
            // The same cross product of the same corners: equal to rounding.
            let expected = sole.mesh.triangle_area(t);
            assert!((area - expected).abs() <= 1e-12 * expected, "triangle {t}");
        }
    }
}
