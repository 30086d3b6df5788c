//! Unit detection from the extent, file declarations, and refusals of implausible units.

mod support;

use stancelab_core::geometry::TriMesh;
use stancelab_meshio::{
    read_mesh, write_obj, write_stl_binary, LengthUnit, MeshIoErrorKind, Units, UnitsDecision,
};
use support::{geometry, write_legacy_vtk};

fn r_foot() -> TriMesh {
    read_mesh(&geometry("r_foot.vtp"), Some("r_foot.vtp"), Units::Metres)
        .unwrap()
        .mesh
}

/// OBJ text of `mesh` without the writer's `# units: m` declaration.
fn undeclared_obj(mesh: &TriMesh) -> Vec<u8> {
    let text = String::from_utf8(write_obj(mesh)).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .into_bytes()
}

#[test]
fn the_same_mesh_in_mm_is_detected_as_mm_and_scaled_back() {
    let foot = r_foot();
    let mm = foot.scaled(1000.0);
    let m = read_mesh(&undeclared_obj(&mm), Some("foot_mm.obj"), Units::Auto).unwrap();
    assert_eq!(m.unit, LengthUnit::Millimetres);
    let UnitsDecision::FromExtent { extent } = m.units_decision else {
        panic!("{:?}", m.units_decision)
    };
    // r_foot is 0.193617 m long: 193.617 mm in file units.
    assert!((extent - 193.617).abs() < 1e-9, "{extent}");
    assert!((m.extent_m - 0.193617).abs() < 1e-12);
    // x * 1000 * 1e-3 is within one rounding of x: 2 ulp at 0.2 m is 6e-17 m.
    for (p, q) in m.mesh.positions.iter().zip(&foot.positions) {
        assert!((*p - *q).abs().max_element() < 1e-16, "{p} vs {q}");
    }
    // And in metres the same file is detected as metres.
    let m = read_mesh(&undeclared_obj(&foot), Some("foot_m.obj"), Units::Auto).unwrap();
    assert_eq!(m.unit, LengthUnit::Metres);
    assert_eq!(m.mesh, foot);
}

#[test]
fn explicit_metres_on_a_mm_mesh_is_an_error_naming_file_extent_and_fix() {
    let stl = write_stl_binary(&r_foot().scaled(1000.0));
    let err = read_mesh(&stl, Some("scans/foot_mm.stl"), Units::Metres).unwrap_err();
    let MeshIoErrorKind::UnitsImplausible { unit, extent_m, .. } = &err.kind else {
        panic!("{err}")
    };
    assert_eq!(*unit, LengthUnit::Metres);
    // f32 storage of 193.617: within 1e-4 of it.
    assert!((extent_m - 193.617).abs() < 1e-4);
    let msg = err.to_string();
    assert!(
        msg.starts_with("scans/foot_mm.stl: read as metres (as given) the mesh is 193.6"),
        "{msg}"
    );
    assert!(
        msg.contains("the mesh's units are probably millimetres (mm; it would then be 0.1936"),
        "{msg}"
    );
    // Given correctly, it reads.
    let m = read_mesh(&stl, Some("scans/foot_mm.stl"), Units::Millimetres).unwrap();
    assert_eq!(m.units_decision, UnitsDecision::Given);
    assert!((m.extent_m - 0.193617).abs() < 1e-7);
}

#[test]
fn explicit_mm_on_a_metres_mesh_is_an_error_suggesting_metres() {
    let err = read_mesh(
        &geometry("r_foot.vtp"),
        Some("r_foot.vtp"),
        Units::Millimetres,
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("read as millimetres (as given) the mesh is 0.000193617 m across"),
        "{msg}"
    );
    assert!(
        msg.contains(
            "the mesh's units are probably metres (m; it would then be 0.193617 m across)"
        ),
        "{msg}"
    );
}

#[test]
fn auto_refuses_an_extent_that_fits_neither_unit() {
    // A 2-unit object: 2 m is no foot, 2 mm is no foot either.
    let big = r_foot().scaled(2.0 / 0.193617);
    let err = read_mesh(&undeclared_obj(&big), Some("odd.obj"), Units::Auto).unwrap_err();
    let MeshIoErrorKind::UnitsUndetermined { extent } = err.kind else {
        panic!("{err}")
    };
    assert!((extent - 2.0).abs() < 1e-12);
    assert!(
        err.to_string()
            .ends_with("give the mesh's units (metres or millimetres)"),
        "{err}"
    );
    // Explicitly given, 2 m is within the plausible 1 mm - 3 m and is accepted.
    assert!(read_mesh(&undeclared_obj(&big), Some("odd.obj"), Units::Metres).is_ok());
}

#[test]
fn a_declared_unit_is_used_and_checked() {
    let mm = r_foot().scaled(1000.0);
    let declared = [b"# units: mm\n".as_slice(), &undeclared_obj(&mm)].concat();
    let m = read_mesh(&declared, Some("a.obj"), Units::Auto).unwrap();
    assert_eq!(
        (m.unit, m.units_decision),
        (LengthUnit::Millimetres, UnitsDecision::Declared)
    );
    // The caller's unit wins over the declaration (and here is wrong, so it is refused).
    let err = read_mesh(&declared, Some("a.obj"), Units::Metres).unwrap_err();
    assert!(
        matches!(err.kind, MeshIoErrorKind::UnitsImplausible { .. }),
        "{err}"
    );
    // A false declaration is refused too, saying it came from the file.
    let lying = [b"# Units = meters\n".as_slice(), &undeclared_obj(&mm)].concat();
    let err = read_mesh(&lying, Some("b.obj"), Units::Auto).unwrap_err();
    assert!(
        err.to_string()
            .contains("read as metres (as the file declares)"),
        "{err}"
    );
    // Legacy VTK declares in its title line.
    let vtk = write_legacy_vtk(&mm, "foot, units: mm", false);
    let m = read_mesh(&vtk, Some("c.vtk"), Units::Auto).unwrap();
    assert_eq!(
        (m.unit, m.units_decision),
        (LengthUnit::Millimetres, UnitsDecision::Declared)
    );
}
