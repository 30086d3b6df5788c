//! The import pipeline: detect the format, parse, weld (STL), decide units, check triangles.

use stancelab_core::geometry::TriMesh;
use stancelab_core::MeshError;

use crate::error::{MeshIoError, MeshIoErrorKind, SourceElement};
use crate::raw::RawMesh;
use crate::units::{decide, LengthUnit, Units, UnitsDecision};
use crate::{obj, stl, vtk_legacy, vtp, weld};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Binary STL (80-byte header, facet count, 50 bytes per facet).
    StlBinary,
    /// ASCII STL (`solid` ... `endsolid`).
    StlAscii,
    /// Wavefront OBJ.
    Obj,
    /// VTK XML PolyData.
    Vtp,
    /// Legacy VTK, ASCII POLYDATA.
    VtkLegacy,
}

/// How to read a mesh file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReadOptions<'a> {
    /// File name, for format detection by extension and for error messages.
    pub name: Option<&'a str>,
    /// The unit of the file's numbers.
    pub units: Units,
    /// Remove zero-area triangles instead of failing on the first one (default: fail).
    pub drop_degenerate: bool,
    /// Accept edges shared by more than two triangles (a triangle soup, such as OpenSim's
    /// `r_tibia.vtp`, used only as a ray-cast target); every other check still applies.
    pub allow_non_manifold: bool,
}

/// A mesh read from a file and checked with [`TriMesh::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMesh {
    /// The surface, positions in metres.
    pub mesh: TriMesh,
    /// The format it was read as.
    pub format: MeshFormat,
    /// The unit the file's numbers were taken to be in.
    pub unit: LengthUnit,
    /// How that unit was decided.
    pub units_decision: UnitsDecision,
    /// Largest bounding-box side, m.
    pub extent_m: f64,
    /// Facets, faces or cells read from the file (before triangulation and dropping).
    pub elements: usize,
    /// Duplicate vertices merged by exact-match welding (STL only; 0 otherwise).
    pub welded_vertices: usize,
    /// Degenerate triangles removed (only with [`ReadOptions::drop_degenerate`]).
    pub dropped_degenerate: usize,
}

/// Triangles whose area is not above this fraction of the mean triangle area are degenerate;
/// the same rule as [`TriMesh::validate`], so a mesh that passes here passes there.
const DEGENERATE_AREA_FRACTION: f64 = 1e-9;

fn extension(name: &str) -> Option<String> {
    let file = name.rsplit(['/', '\\']).next()?;
    let (_, ext) = file.rsplit_once('.')?;
    Some(ext.to_ascii_lowercase())
}

/// Detects the format from the name's extension, else from the content.
#[must_use]
pub fn detect_format(bytes: &[u8], name: Option<&str>) -> Option<MeshFormat> {
    let stl = || {
        if stl::looks_ascii(bytes) {
            MeshFormat::StlAscii
        } else {
            MeshFormat::StlBinary
        }
    };
    match name.and_then(extension).as_deref() {
        Some("stl") => return Some(stl()),
        Some("obj") => return Some(MeshFormat::Obj),
        Some("vtp") => return Some(MeshFormat::Vtp),
        Some("vtk") => return Some(MeshFormat::VtkLegacy),
        _ => {}
    }
    let start = bytes.trim_ascii_start();
    if vtk_legacy::looks_legacy(bytes) {
        Some(MeshFormat::VtkLegacy)
    } else if start.starts_with(b"<?xml") || start.starts_with(b"<VTKFile") {
        Some(MeshFormat::Vtp)
    } else if stl::looks_ascii(bytes) || stl::looks_binary(bytes) {
        Some(stl())
    } else if String::from_utf8_lossy(bytes)
        .lines()
        .any(|l| l.trim_start().starts_with("v ") || l.trim_start().starts_with("f "))
    {
        Some(MeshFormat::Obj)
    } else {
        None
    }
}

/// Reads a mesh from `bytes`; see [`read_mesh_with`]. Degenerate triangles are an error.
///
/// # Example
/// ```
/// use stancelab_meshio::{read_mesh, LengthUnit, Units, UnitsDecision};
/// // A 200 x 80 mm quad: 200 file units across, so millimetres.
/// let obj = b"v 0 0 0\nv 200 0 0\nv 200 80 0\nv 0 80 0\nf 1 2 3 4\n";
/// let m = read_mesh(obj, Some("plate.obj"), Units::Auto)?;
/// assert_eq!(m.unit, LengthUnit::Millimetres);
/// assert_eq!(m.units_decision, UnitsDecision::FromExtent { extent: 200.0 });
/// assert_eq!(m.mesh.len(), 2);
/// assert!((m.mesh.total_area() - 0.016).abs() < 1e-15); // m2
/// // The same file read as metres is a 200 m plate: refused, with the fix.
/// let err = read_mesh(obj, Some("plate.obj"), Units::Metres).unwrap_err();
/// assert!(err.to_string().contains("the mesh's units are probably millimetres (mm;"));
/// # Ok::<(), stancelab_meshio::MeshIoError>(())
/// ```
///
/// # Errors
/// See [`read_mesh_with`].
pub fn read_mesh(
    bytes: &[u8],
    name_hint: Option<&str>,
    units: Units,
) -> Result<ImportedMesh, MeshIoError> {
    read_mesh_with(
        bytes,
        &ReadOptions {
            name: name_hint,
            units,
            drop_degenerate: false,
            allow_non_manifold: false,
        },
    )
}

/// Reads a mesh from `bytes`: detects the format, parses it, welds STL corners, decides the
/// unit ([`crate::units::decide`]), scales to metres and validates.
///
/// # Errors
/// [`MeshIoError`] naming the file: unknown format, a syntax or number error with its line, a
/// structural VTK error, an implausible or undecidable unit, a degenerate triangle with the file
/// element it came from, or [`TriMesh::validate`]'s verdict.
pub fn read_mesh_with(
    bytes: &[u8],
    options: &ReadOptions<'_>,
) -> Result<ImportedMesh, MeshIoError> {
    let file = options.name.unwrap_or("<mesh>");
    import(bytes, options).map_err(|kind| kind.in_file(file))
}

fn parse(bytes: &[u8], format: MeshFormat) -> Result<RawMesh, MeshIoErrorKind> {
    let text = || String::from_utf8_lossy(bytes);
    match format {
        MeshFormat::StlBinary => stl::read_binary(bytes),
        MeshFormat::StlAscii => stl::read_ascii(&text()),
        MeshFormat::Obj => obj::read(&text()),
        MeshFormat::Vtp => vtp::read(bytes),
        MeshFormat::VtkLegacy => vtk_legacy::read(&text()),
    }
}

fn invalid(source: MeshError, sources: &[SourceElement]) -> MeshIoErrorKind {
    let element = match source {
        MeshError::DegenerateTriangle { triangle, .. }
        | MeshError::IndexOutOfRange { triangle, .. } => sources.get(triangle).copied(),
        _ => None,
    };
    MeshIoErrorKind::Invalid { source, element }
}

fn import(bytes: &[u8], options: &ReadOptions<'_>) -> Result<ImportedMesh, MeshIoErrorKind> {
    if bytes.is_empty() {
        return Err(MeshIoErrorKind::EmptyFile);
    }
    let format = detect_format(bytes, options.name).ok_or(MeshIoErrorKind::UnknownFormat)?;
    let mut raw = parse(bytes, format)?;
    let mut welded_vertices = 0;
    if matches!(format, MeshFormat::StlBinary | MeshFormat::StlAscii) {
        let (positions, removed) = weld::weld_exact(&raw.positions, &mut raw.triangles);
        raw.positions = positions;
        welded_vertices = removed;
    }
    let mut sources = std::mem::take(&mut raw.sources);
    let mut mesh = TriMesh::new(
        std::mem::take(&mut raw.positions),
        std::mem::take(&mut raw.triangles),
    );
    if mesh.is_empty() {
        return Err(invalid(MeshError::Empty, &sources));
    }
    if let Some((vertex, p)) = mesh
        .positions
        .iter()
        .enumerate()
        .find(|(_, p)| !p.is_finite())
    {
        let source = MeshError::NonFiniteVertex {
            vertex,
            position: p.to_array(),
        };
        return Err(invalid(source, &sources));
    }
    let extent = mesh
        .bounds()
        .map_or(0.0, |(lo, hi)| (hi - lo).max_element());
    let (unit, units_decision) = decide(options.units, raw.declared_unit, extent)?;
    if unit != LengthUnit::Metres {
        mesh = mesh.scaled(unit.metres_per_unit());
    }
    let dropped_degenerate = handle_degenerate(&mut mesh, &mut sources, options.drop_degenerate)?;
    match mesh.validate() {
        // The manifold check is validate()'s last: every other check has passed.
        Err(MeshError::NonManifoldEdge { .. }) if options.allow_non_manifold => {}
        other => other.map_err(|e| invalid(e, &sources))?,
    }
    Ok(ImportedMesh {
        extent_m: extent * unit.metres_per_unit(),
        mesh,
        format,
        unit,
        units_decision,
        elements: raw.elements,
        welded_vertices,
        dropped_degenerate,
    })
}

/// Finds degenerate triangles (repeated corner or area not above the threshold); errors on the
/// first, or removes them all when `drop` is set. Returns how many were removed.
fn handle_degenerate(
    mesh: &mut TriMesh,
    sources: &mut Vec<SourceElement>,
    drop: bool,
) -> Result<usize, MeshIoErrorKind> {
    let n = mesh.positions.len();
    let area = |t: &[u32; 3]| {
        let p = |k: usize| mesh.positions.get(t[k] as usize).copied();
        match (p(0), p(1), p(2)) {
            (Some(a), Some(b), Some(c)) => 0.5 * (b - a).cross(c - a).length(),
            _ => f64::NAN,
        }
    };
    // Out-of-range indices are left for validate() to report.
    let areas: Vec<f64> = mesh.triangles.iter().map(area).collect();
    let mean = areas.iter().filter(|a| a.is_finite()).sum::<f64>() / areas.len() as f64;
    let threshold = DEGENERATE_AREA_FRACTION * mean;
    let is_degenerate = |t: &[u32; 3], a: f64| {
        let in_range = t.iter().all(|&v| (v as usize) < n);
        in_range
            && (t[0] == t[1]
                || t[1] == t[2]
                || t[0] == t[2]
                || a.partial_cmp(&threshold) != Some(std::cmp::Ordering::Greater))
    };
    let mut keep = Vec::with_capacity(mesh.triangles.len());
    for (i, (t, &a)) in mesh.triangles.iter().zip(&areas).enumerate() {
        let degenerate = is_degenerate(t, a);
        if degenerate && !drop {
            return Err(MeshIoErrorKind::Degenerate {
                triangle: i,
                element: sources.get(i).copied().unwrap_or(SourceElement::Cell(i)),
                area_m2: a,
            });
        }
        keep.push(!degenerate);
    }
    let before = mesh.triangles.len();
    let mut flags = keep.iter();
    mesh.triangles
        .retain(|_| flags.next().copied().unwrap_or(true));
    let mut flags = keep.iter();
    sources.retain(|_| flags.next().copied().unwrap_or(true));
    Ok(before - mesh.triangles.len())
}
