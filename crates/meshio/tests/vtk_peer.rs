//! Files written by VTK 9.7.2 itself (tests/data/vtk_peer, made by make_vtk_peer_files.py from
//! the OpenSim bones) read back as the same mesh as the original ASCII VTP.

mod support;

use stancelab_core::geometry::TriMesh;
use stancelab_meshio::{read_mesh, MeshFormat, MeshIoErrorKind, Units};
use support::{geometry, peer};

fn original(name: &str) -> TriMesh {
    read_mesh(&geometry(name), Some(name), Units::Metres)
        .unwrap()
        .mesh
}

/// Same triangles, and positions within `tol_m`.
fn assert_close(a: &TriMesh, b: &TriMesh, tol_m: f64, what: &str) {
    assert_eq!(a.triangles, b.triangles, "{what}");
    assert_eq!(a.positions.len(), b.positions.len(), "{what}");
    for (p, q) in a.positions.iter().zip(&b.positions) {
        assert!((*p - *q).abs().max_element() <= tol_m, "{what}: {p} vs {q}");
    }
}

// VTK stores points as Float32: the ASCII original parsed to f64 differs from its f32 by at most
// half an ulp of f32, i.e. 2^-24 relative, and the bones are within 0.2 m of the origin:
// 2^-24 x 0.2 m = 1.2e-8 m.
const F32_TOL_M: f64 = 1.2e-8;

#[test]
fn vtk_binary_appended_and_compressed_vtp_match_the_ascii_original() {
    let talus = original("r_talus.vtp");
    for name in [
        "talus_binary.vtp",
        "talus_binary_zlib.vtp",
        "talus_appended.vtp",
        "talus_appended_zlib_uint64.vtp",
        "talus_appended_base64_zlib.vtp",
    ] {
        let m = read_mesh(&peer(name), Some(name), Units::Auto).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.format, MeshFormat::Vtp);
        assert_close(&m.mesh, &talus, F32_TOL_M, name);
    }
    // r_foot, with its quads, through VTK's compressed appended writer.
    let m = read_mesh(
        &peer("foot_appended_zlib.vtp"),
        Some("foot.vtp"),
        Units::Auto,
    )
    .unwrap();
    assert_eq!(m.elements, 1455);
    assert_close(
        &m.mesh,
        &original("r_foot.vtp"),
        F32_TOL_M,
        "foot_appended_zlib.vtp",
    );
}

#[test]
fn vtk_lz4_is_reported_unsupported() {
    let err = read_mesh(&peer("talus_lz4.vtp"), Some("talus_lz4.vtp"), Units::Auto).unwrap_err();
    assert!(matches!(err.kind, MeshIoErrorKind::Unsupported(_)), "{err}");
    assert!(err.to_string().contains("vtkLZ4DataCompressor"), "{err}");
}

#[test]
fn vtk_legacy_obj_and_stl_writers_match_the_original() {
    let foot = original("r_foot.vtp");
    // Legacy ASCII (5.1 layout): VTK prints the f32 values with 6 significant digits, the same
    // digits as the original file, so positions agree to within the f64 parse: exact.
    let m = read_mesh(
        &peer("foot_legacy.vtk"),
        Some("foot_legacy.vtk"),
        Units::Auto,
    )
    .unwrap();
    assert_eq!(m.format, MeshFormat::VtkLegacy);
    assert_close(&m.mesh, &foot, 0.0, "foot_legacy.vtk");
    // OBJ: VTK prints the f32 values exactly (17 digits), so within f32 rounding.
    let m = read_mesh(&peer("foot.obj"), Some("foot.obj"), Units::Auto).unwrap();
    assert_close(&m.mesh, &foot, F32_TOL_M, "foot.obj");
    // STL: a triangle soup, welded back. Welding renumbers vertices in first-use order, so compare
    // the corners of each triangle.
    let talus = original("r_talus.vtp");
    for name in ["talus_binary.stl", "talus_ascii.stl"] {
        let m = read_mesh(&peer(name), Some(name), Units::Auto).unwrap();
        assert_eq!(m.mesh.len(), talus.len(), "{name}");
        assert_eq!(m.mesh.positions.len(), talus.positions.len(), "{name}");
        assert!(
            m.mesh.is_closed(),
            "{name}: welding must restore the closed talus"
        );
        for i in 0..talus.len() {
            for (p, q) in m.mesh.corners(i).iter().zip(talus.corners(i)) {
                assert!(
                    (*p - q).abs().max_element() <= F32_TOL_M,
                    "{name} triangle {i}"
                );
            }
        }
    }
}
