//! Every mesh error path, with the message a user sees.

mod support;

use stancelab_core::MeshError;
use stancelab_meshio::{
    read_mesh, read_mesh_with, write_stl_binary, MeshIoErrorKind, ReadOptions, SourceElement, Units,
};
use support::octahedron;

fn err(bytes: &[u8], name: &str) -> (MeshIoErrorKind, String) {
    let e = read_mesh(bytes, Some(name), Units::Metres).unwrap_err();
    assert_eq!(e.file, name);
    (e.kind.clone(), e.to_string())
}

/// Minimal VTP with the given Piece body.
fn vtp(root_attrs: &str, piece: &str) -> Vec<u8> {
    format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" {root_attrs}>\n<PolyData>\n<Piece NumberOfPoints=\"3\">\n{piece}\n</Piece>\n</PolyData>\n</VTKFile>\n"
    )
    .into_bytes()
}

const POINTS: &str = r#"<Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 0.1 0 0 0 0.1 0</DataArray></Points>"#;

#[test]
fn empty_and_unknown_files() {
    assert_eq!(err(b"", "a.stl").1, "a.stl: the file is empty");
    let e = read_mesh(b"hello world\n", None, Units::Auto).unwrap_err();
    assert_eq!(e.file, "<mesh>");
    assert_eq!(e.kind, MeshIoErrorKind::UnknownFormat);
    assert!(e
        .to_string()
        .contains("give an .stl (binary or ASCII), .obj, .vtp or legacy .vtk"));
}

#[test]
fn truncated_binary_stl() {
    let mut bytes = write_stl_binary(&octahedron(0.05));
    bytes.truncate(84 + 50 * 5 + 7);
    let (kind, msg) = err(&bytes, "t.stl");
    assert_eq!(
        kind,
        MeshIoErrorKind::StlLength {
            facets: 8,
            expected_bytes: 484,
            actual_bytes: 341
        }
    );
    assert!(
        msg.contains("says 8 facets, which needs 484 bytes, but the file has 341"),
        "{msg}"
    );
    let (kind, _) = err(&[0u8; 40], "short.stl");
    assert!(matches!(
        kind,
        MeshIoErrorKind::StlLength {
            actual_bytes: 40,
            ..
        }
    ));
}

#[test]
fn ascii_stl_syntax_errors_name_the_line() {
    let (_, msg) = err(b"solid x\nvertex 0 0 0\n", "a.stl");
    assert_eq!(
        msg,
        "a.stl: line 2: expected solid, facet or endsolid, found \"vertex\""
    );
    let (_, msg) = err(
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
        "b.stl",
    );
    assert_eq!(
        msg,
        "b.stl: line 2: the file ends inside this facet (no endfacet); it is truncated"
    );
    let (_, msg) = err(
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n",
        "c.stl",
    );
    assert_eq!(
        msg,
        "c.stl: line 4: \"zero\" is not a number (y coordinate)"
    );
    let (kind, _) = err(
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n",
        "d.stl",
    );
    assert_eq!(
        kind,
        MeshIoErrorKind::TooFewCorners {
            element: SourceElement::Facet(0),
            corners: 2
        }
    );
}

#[test]
fn obj_errors_name_the_line() {
    let (_, msg) = err(b"v 0 0 0\nv 1 0 0\nv 0 1\n", "a.obj");
    assert_eq!(
        msg,
        "a.obj: line 3: expected three coordinates x y z, found 2 value(s)"
    );
    let (_, msg) = err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "b.obj");
    assert_eq!(
        msg,
        "b.obj: the OBJ face on line 4 refers to vertex 4 but the file has 3 vertices"
    );
    let (kind, _) = err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "c.obj");
    assert!(matches!(
        kind,
        MeshIoErrorKind::VertexIndex { index: 0, .. }
    ));
    let (kind, _) = err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", "c.obj");
    assert!(matches!(
        kind,
        MeshIoErrorKind::VertexIndex { index: -4, .. }
    ));
    let (_, msg) = err(b"v 0 0 0\nv 1 0 0\nf 1 2\n", "d.obj");
    assert_eq!(
        msg,
        "d.obj: the OBJ face on line 3 has 2 corners; a face needs at least 3"
    );
    let (_, msg) = err(b"v 0 0 0\nf 1 a 2\n", "e.obj");
    assert_eq!(
        msg,
        "e.obj: line 2: \"a\" is not a number (face vertex index)"
    );
}

#[test]
fn validation_errors_are_wrapped_with_the_file_and_element() {
    let (kind, msg) = err(b"v 0 0 0\nv 0.1 0 0\n", "novertex.obj");
    assert_eq!(
        kind,
        MeshIoErrorKind::Invalid {
            source: MeshError::Empty,
            element: None
        }
    );
    assert!(msg.starts_with("novertex.obj: the mesh is empty"), "{msg}");
    let (kind, msg) = err(b"v 0 0 0\nv 0.1 0 0\nv 0 NaN 0\nf 1 2 3\n", "nan.obj");
    assert!(matches!(
        kind,
        MeshIoErrorKind::Invalid {
            source: MeshError::NonFiniteVertex { vertex: 2, .. },
            ..
        }
    ));
    assert!(
        msg.starts_with("nan.obj: vertex 2 has a non-finite position"),
        "{msg}"
    );
    // Three triangles on one edge: non-manifold.
    let fan = b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 -0.1 0\nv 0 0 0.1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    let (kind, msg) = err(fan, "fan.obj");
    assert!(matches!(
        kind,
        MeshIoErrorKind::Invalid {
            source: MeshError::NonManifoldEdge {
                vertices: [0, 1],
                triangles: 3
            },
            ..
        }
    ));
    assert!(
        msg.starts_with("fan.obj: edge between vertices [0, 1] is shared by 3 triangles"),
        "{msg}"
    );
}

#[test]
fn degenerate_triangles_are_named_or_dropped() {
    // Face on line 6 is collinear (zero area); line 7 repeats a vertex.
    let obj = b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.2 0 0\nf 1 2 3\nf 1 2 4\nf 3 3 1\n";
    let (kind, msg) = err(obj, "deg.obj");
    assert_eq!(
        kind,
        MeshIoErrorKind::Degenerate {
            triangle: 1,
            element: SourceElement::FaceOnLine(6),
            area_m2: 0.0
        }
    );
    assert_eq!(msg, "deg.obj: triangle 1 (from the OBJ face on line 6) is degenerate (area 0e0 m2); remove it from the file or drop degenerate triangles on import");
    let options = ReadOptions {
        name: Some("deg.obj"),
        units: Units::Metres,
        drop_degenerate: true,
        allow_non_manifold: false,
    };
    let m = read_mesh_with(obj, &options).unwrap();
    assert_eq!(m.dropped_degenerate, 2);
    assert_eq!(m.mesh.triangles, vec![[0, 1, 2]]);
    // Dropping everything leaves an empty mesh, which validate refuses.
    let all_bad = b"v 0 0 0\nv 0.1 0 0\nv 0.2 0 0\nf 1 2 3\n";
    let e = read_mesh_with(all_bad, &options).unwrap_err();
    assert_eq!(
        e.kind,
        MeshIoErrorKind::Invalid {
            source: MeshError::Empty,
            element: None
        }
    );
}

#[test]
fn vtp_structure_errors() {
    let polys = |conn: &str, offs: &str| {
        format!(
            r#"{POINTS}<Polys><DataArray type="Int32" Name="connectivity" format="ascii">{conn}</DataArray><DataArray type="Int32" Name="offsets" format="ascii">{offs}</DataArray></Polys>"#
        )
    };
    let ok = vtp("", &polys("0 1 2", "3"));
    assert_eq!(
        read_mesh(&ok, Some("ok.vtp"), Units::Metres)
            .unwrap()
            .mesh
            .len(),
        1
    );

    let (kind, msg) = err(&vtp("", &polys("0 1 3", "3")), "a.vtp");
    assert_eq!(
        kind,
        MeshIoErrorKind::VertexIndex {
            element: SourceElement::Cell(0),
            index: 3,
            vertices: 3
        }
    );
    assert_eq!(
        msg,
        "a.vtp: VTK cell 0 (counted from 0) refers to vertex 3 but the file has 3 vertices"
    );
    let (_, msg) = err(&vtp("", &polys("0 1 2", "4")), "b.vtp");
    assert!(msg.contains("offsets entry 4 of cell 0 is not between the previous (0) and the connectivity length (3)"), "{msg}");
    let only_conn = format!(
        r#"{POINTS}<Polys><DataArray type="Int32" Name="connectivity" format="ascii">0 1 2</DataArray></Polys>"#
    );
    let (_, msg) = err(&vtp("", &only_conn), "c.vtp");
    assert_eq!(
        msg,
        "c.vtp: VTK: piece 0 Polys needs both connectivity and offsets arrays"
    );
    let (_, msg) = err(&vtp("", &polys("0 1 2.5", "3")), "d.vtp");
    assert_eq!(msg, "d.vtp: VTK: connectivity: 2.5 is not an integer index");
    let two_points = POINTS.replace(" 0 0.1 0<", "<");
    let (_, msg) = err(&vtp("", &two_points), "e.vtp");
    assert_eq!(
        msg,
        "e.vtp: VTK: piece 0 says NumberOfPoints=\"3\" but its Points hold 2"
    );
    let bad_type = POINTS.replace("Float32", "Float128");
    let (_, msg) = err(&vtp("", &bad_type), "f.vtp");
    assert_eq!(
        msg,
        "f.vtp: VTK: piece 0 DataArray \"Points\": unknown type \"Float128\""
    );
    let bad_value = POINTS.replace("0.1 0 0", "0.1 x 0");
    let (_, msg) = err(&vtp("", &bad_value), "g.vtp");
    assert_eq!(
        msg,
        "g.vtp: VTK: piece 0 DataArray \"Points\": value 4 (\"x\") is not a number"
    );
}

#[test]
fn vtp_unsupported_and_malformed() {
    let (kind, msg) = err(
        &vtp("compressor=\"vtkLZ4DataCompressor\"", POINTS),
        "lz4.vtp",
    );
    assert!(matches!(kind, MeshIoErrorKind::Unsupported(_)));
    assert!(msg.contains("compressor vtkLZ4DataCompressor; resave the file uncompressed or with vtkZLibDataCompressor"), "{msg}");
    let grid = b"<?xml version=\"1.0\"?><VTKFile type=\"UnstructuredGrid\"></VTKFile>";
    let (_, msg) = err(grid, "grid.vtp");
    assert!(
        msg.contains("VTK XML type \"UnstructuredGrid\"; only PolyData"),
        "{msg}"
    );
    let (kind, _) = err(
        b"<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"><PolyData></Piece>",
        "x.vtp",
    );
    assert!(matches!(kind, MeshIoErrorKind::Xml { .. }), "{kind:?}");
    let (_, msg) = err(b"<?xml version=\"1.0\"?>\n", "none.vtp");
    assert_eq!(msg, "none.vtp: VTK: no VTKFile element found");
}

#[test]
fn hostile_binary_headers_are_refused_not_allocated() {
    use base64::Engine;
    let e = base64::engine::general_purpose::STANDARD;
    // Uncompressed header claiming 1 GiB of points.
    let text = e.encode([(1u32 << 30).to_le_bytes().as_slice(), &[0u8; 12]].concat());
    let piece = format!(
        r#"<Points><DataArray type="Float32" NumberOfComponents="3" format="binary">{text}</DataArray></Points>"#
    );
    let (kind, msg) = err(&vtp("", &piece), "big.vtp");
    assert_eq!(
        kind,
        MeshIoErrorKind::TooLarge {
            what: "a VTK array's decoded size in bytes",
            count: 1 << 30,
            limit: 256 << 20
        }
    );
    assert!(msg.contains("more than the limit of 268435456"), "{msg}");
    // zlib header claiming 2^31 blocks.
    let header: Vec<u8> = [1u32 << 31, 1000, 0]
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .collect();
    let piece = format!(
        r#"<Points><DataArray type="Float32" NumberOfComponents="3" format="binary">{}</DataArray></Points>"#,
        e.encode(header)
    );
    let (_, msg) = err(
        &vtp("compressor=\"vtkZLibDataCompressor\"", &piece),
        "blocks.vtp",
    );
    assert!(
        msg.contains("header claims 2147483648 compressed blocks in 12 bytes"),
        "{msg}"
    );
}

#[test]
fn legacy_vtk_errors() {
    let head = "# vtk DataFile Version 3.0\nfoot\n";
    let (kind, _) = err(
        format!("{head}BINARY\nDATASET POLYDATA\n").as_bytes(),
        "a.vtk",
    );
    assert!(matches!(kind, MeshIoErrorKind::Unsupported(_)));
    let (_, msg) = err(
        format!("{head}ASCII\nDATASET STRUCTURED_GRID\n").as_bytes(),
        "b.vtk",
    );
    assert!(msg.contains("only DATASET POLYDATA"), "{msg}");
    let (_, msg) = err(
        format!("{head}ASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0\n").as_bytes(),
        "c.vtk",
    );
    assert_eq!(
        msg,
        "c.vtk: line 6: the file ends where a point coordinate was expected; it is truncated"
    );
    let (_, msg) = err(format!("{head}ASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 0.1 0 0 0 0.1 0\nPOLYGONS 1 4\n4 0 1 2\n").as_bytes(), "d.vtk");
    assert_eq!(
        msg,
        "d.vtk: line 8: cell size 4 overruns the declared list size 4"
    );
    let (_, msg) = err(format!("{head}ASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 0.1 0 0 0 0.1 0\nPOLYGONS 1 4\n3 0 1 5\n").as_bytes(), "e.vtk");
    assert_eq!(
        msg,
        "e.vtk: VTK cell 0 (counted from 0) refers to vertex 5 but the file has 3 vertices"
    );
    let (_, msg) = err(
        format!("{head}ASCII\nDATASET POLYDATA\nSPHERES 3\n").as_bytes(),
        "f.vtk",
    );
    assert!(msg.starts_with("f.vtk: line 5: expected POINTS"), "{msg}");
}
