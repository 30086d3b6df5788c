//! Remeshing of an articular region cut from a bone (seed 002, Methods: articular surfaces
//! "discretised into 7617 triangular contact elements (average triangle area: 0.15 mm2)").
//!
//! Flat subdivision: each facet is split into `n^2` congruent triangles, so the refined
//! surface is the bone's facets exactly (no smoothing, no shape added), with T-junctions
//! between facets of different `n`; spring beds are per triangle and need no shared edges.

use stancelab_core::geometry::TriMesh;

/// The triangles `keep` of `mesh` as a compact mesh (only their vertices).
pub(crate) fn submesh(mesh: &TriMesh, keep: &[usize]) -> TriMesh {
    let mut map = vec![u32::MAX; mesh.positions.len()];
    let mut positions = Vec::new();
    let mut triangles = Vec::with_capacity(keep.len());
    for &t in keep {
        let tri = mesh.triangles[t].map(|v| {
            let slot = &mut map[v as usize];
            if *slot == u32::MAX {
                *slot = positions.len() as u32;
                positions.push(mesh.positions[v as usize]);
            }
            *slot
        });
        triangles.push(tri);
    }
    TriMesh::new(positions, triangles)
}

/// Splits each triangle into `n^2` congruent ones, `n = round(sqrt(A / target))` (1 to 200);
/// `mesh` must be valid.
pub(crate) fn refine(mesh: &TriMesh, target_area_m2: f64) -> TriMesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for i in 0..mesh.len() {
        let [a, b, c] = mesh.corners(i);
        let n = ((mesh.triangle_area(i) / target_area_m2).sqrt().round() as usize).clamp(1, 200);
        let base = positions.len() as u32;
        // Row i holds n + 1 - i points: row i starts at sum_{r < i} (n + 1 - r).
        let row = |i: usize| (i * (2 * n + 3 - i)) / 2;
        for i in 0..=n {
            for j in 0..=(n - i) {
                positions
                    .push(a + (b - a) * (i as f64 / n as f64) + (c - a) * (j as f64 / n as f64));
            }
        }
        let at = |i: usize, j: usize| base + (row(i) + j) as u32;
        for i in 0..n {
            for j in 0..(n - i) {
                triangles.push([at(i, j), at(i + 1, j), at(i, j + 1)]);
                if j + 1 < n - i {
                    triangles.push([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    TriMesh::new(positions, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn refinement_splits_each_triangle_into_n_squared_of_equal_area() {
        // A 3 x 4 mm right triangle (6 mm2) at 0.15 mm2: n = round(sqrt(40)) = 6, 36 pieces.
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::new(0.003, 0.0, 0.0),
                DVec3::new(0.0, 0.004, 0.0),
            ],
            vec![[0, 1, 2]],
        );
        let fine = refine(&mesh, 0.15e-6);
        assert_eq!(fine.len(), 36);
        fine.validate().expect("valid");
        for i in 0..fine.len() {
            // Congruent pieces with the parent's orientation (+z), to rounding.
            assert!((fine.triangle_area(i) - 6e-6 / 36.0).abs() < 1e-18);
            assert!(fine.area_vector(i).z > 0.0);
        }
    }
}
