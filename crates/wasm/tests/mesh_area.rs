//! `mesh_area` against closed-form areas, natively and as wasm (same bodies on both targets).

mod support;

use stancelab_core::MeshError;
use stancelab_wasm::{mesh_area_m2, FlatMeshError};

/// Unit square in the z = 0 plane, m, as two counter-clockwise triangles.
const SQUARE_M: [f64; 12] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
const SQUARE_TRIANGLES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// Unit cube corners, m: bit 0 = x, bit 1 = y, bit 2 = z.
fn cube_corners_m() -> Vec<f64> {
    (0..8u32)
        .flat_map(|i| [i & 1, (i >> 1) & 1, (i >> 2) & 1].map(f64::from))
        .collect()
}

/// The six faces of the unit cube, two outward-facing triangles each.
const CUBE_TRIANGLES: [u32; 36] = [
    0, 2, 1, 1, 2, 3, // z = 0
    4, 5, 6, 5, 7, 6, // z = 1
    0, 1, 4, 1, 5, 4, // y = 0
    2, 6, 3, 3, 6, 7, // y = 1
    0, 4, 2, 2, 4, 6, // x = 0
    1, 3, 5, 3, 7, 5, // x = 1
];

both_targets_test!(
    fn unit_square_has_unit_area() {
        // 0.5 + 0.5 from exact products of 0 and 1: exact in IEEE 754 on every target.
        assert_eq!(mesh_area_m2(&SQUARE_M, &SQUARE_TRIANGLES), Ok(1.0));
    }
);

both_targets_test!(
    fn right_triangle_3_4_5_has_area_6() {
        let positions_m = [0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 4.0, 0.0];
        // |(3,0,0) x (0,4,0)| / 2 = 6, all intermediate values are small integers: exact.
        assert_eq!(mesh_area_m2(&positions_m, &[0, 1, 2]), Ok(6.0));
    }
);

both_targets_test!(
    fn unit_cube_has_area_6_and_scales_with_the_square_of_length() {
        let corners_m = cube_corners_m();
        assert_eq!(mesh_area_m2(&corners_m, &CUBE_TRIANGLES), Ok(6.0));
        // The same cube in millimetres given as metres * 1e-3: area * 1e-6. Each triangle
        // area carries a few ulps of rounding from the scaled products; 1e-12 relative is
        // far above that and far below any real mistake.
        let corners_mm_as_m: Vec<f64> = corners_m.iter().map(|x| x * 1e-3).collect();
        let area_m2 = mesh_area_m2(&corners_mm_as_m, &CUBE_TRIANGLES).unwrap();
        assert!(
            (area_m2 - 6e-6).abs() <= 1e-12 * 6e-6,
            "scaled cube area {area_m2:e} m2, expected 6e-6"
        );
    }
);

both_targets_test!(
    fn rotated_square_keeps_its_area() {
        // Rotate the unit square by 30 degrees about x, then 45 degrees about z: area is
        // invariant. sin/cos and the cross product round at ~1e-16; 1e-14 absolute is
        // 100 ulps of 1.0, and the same tolerance must hold on wasm32.
        let (s30, c30) = libm::sincos(30f64.to_radians());
        let (s45, c45) = libm::sincos(45f64.to_radians());
        let rotated_m: Vec<f64> = SQUARE_M
            .chunks_exact(3)
            .flat_map(|p| {
                let (x, y, z) = (p[0], c30 * p[1] - s30 * p[2], s30 * p[1] + c30 * p[2]);
                [c45 * x - s45 * y, s45 * x + c45 * y, z]
            })
            .collect();
        let area_m2 = mesh_area_m2(&rotated_m, &SQUARE_TRIANGLES).unwrap();
        assert!((area_m2 - 1.0).abs() <= 1e-14, "rotated area {area_m2}");
    }
);

both_targets_test!(
    fn arrays_that_are_not_triples_are_refused_with_their_length() {
        assert_eq!(
            mesh_area_m2(&SQUARE_M[..11], &SQUARE_TRIANGLES),
            Err(FlatMeshError::PositionsNotTriples { len: 11 })
        );
        assert_eq!(
            mesh_area_m2(&SQUARE_M, &SQUARE_TRIANGLES[..5]),
            Err(FlatMeshError::TrianglesNotTriples { len: 5 })
        );
    }
);

both_targets_test!(
    fn invalid_meshes_are_refused_with_the_core_error() {
        assert_eq!(
            mesh_area_m2(&[], &[]),
            Err(FlatMeshError::Mesh(MeshError::Empty))
        );
        assert_eq!(
            mesh_area_m2(&SQUARE_M, &[0, 1, 9]),
            Err(FlatMeshError::Mesh(MeshError::IndexOutOfRange {
                triangle: 0,
                index: 9,
                vertices: 4
            }))
        );
        let mut with_nan = SQUARE_M;
        with_nan[4] = f64::NAN;
        assert!(matches!(
            mesh_area_m2(&with_nan, &SQUARE_TRIANGLES),
            Err(FlatMeshError::Mesh(MeshError::NonFiniteVertex {
                vertex: 1,
                ..
            }))
        ));
    }
);
