//! Test fixtures: the real OpenSim bones, small closed meshes, and writers for VTK files in every
//! encoding the reader supports (so each decoder is checked against the ASCII reading).
#![allow(dead_code)] // each test crate uses part of this module

use base64::Engine;
use glam::DVec3;
use stancelab_core::geometry::TriMesh;

/// Bytes of one of the OpenSim bone files in shared/data/real/opensim_gait/geometry.
pub fn geometry(name: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/opensim_gait/geometry/{name}"))
}

/// A file written by VTK itself (committed in tests/data/vtk_peer).
pub fn peer(name: &str) -> Vec<u8> {
    stancelab_testdata::repo_bytes(&format!("crates/meshio/tests/data/vtk_peer/{name}"))
}

/// A closed octahedron of half-diagonal `r` (outward winding), 6 vertices and 8 triangles.
pub fn octahedron(r: f64) -> TriMesh {
    let positions = vec![
        DVec3::new(r, 0.0, 0.0),
        DVec3::new(-r, 0.0, 0.0),
        DVec3::new(0.0, r, 0.0),
        DVec3::new(0.0, -r, 0.0),
        DVec3::new(0.0, 0.0, r),
        DVec3::new(0.0, 0.0, -r),
    ];
    let triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    TriMesh::new(positions, triangles)
}

/// Deterministic xorshift64* generator (no extra dependency needed).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// How the test VTP writer encodes arrays.
#[derive(Clone, Copy, Debug)]
pub enum Encoding {
    Ascii,
    Binary,
    AppendedRaw,
    AppendedBase64,
}

#[derive(Clone, Copy, Debug)]
pub struct VtpStyle {
    pub encoding: Encoding,
    pub zlib: bool,
    pub header64: bool,
    pub big_endian: bool,
}

fn word(x: u64, style: VtpStyle) -> Vec<u8> {
    match (style.header64, style.big_endian) {
        (true, false) => x.to_le_bytes().to_vec(),
        (true, true) => x.to_be_bytes().to_vec(),
        (false, false) => (x as u32).to_le_bytes().to_vec(),
        (false, true) => (x as u32).to_be_bytes().to_vec(),
    }
}

/// VTK binary block: header then data, optionally zlib-compressed in 1000-byte blocks so that
/// several blocks and a short last block occur. Returns (header, body) separately because VTK
/// base64-encodes them separately when compressed.
fn block(data: &[u8], style: VtpStyle) -> (Vec<u8>, Vec<u8>) {
    if !style.zlib {
        return (word(data.len() as u64, style), data.to_vec());
    }
    let block_size = 1000;
    let chunks: Vec<&[u8]> = data.chunks(block_size).collect();
    let compressed: Vec<Vec<u8>> = chunks
        .iter()
        .map(|c| miniz_oxide::deflate::compress_to_vec_zlib(c, 6))
        .collect();
    let last = data.len() % block_size;
    let mut header = word(chunks.len() as u64, style);
    header.extend(word(block_size as u64, style));
    header.extend(word(last as u64, style));
    for c in &compressed {
        header.extend(word(c.len() as u64, style));
    }
    (header, compressed.concat())
}

fn b64(bytes: &[u8]) -> String {
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// Writes pieces (each a mesh with triangles as polys) as a VTP file.
pub fn write_vtp(pieces: &[&TriMesh], style: VtpStyle) -> Vec<u8> {
    let mut appended: Vec<u8> = Vec::new();
    let mut array = |name: &str, ty: &str, comps: usize, raw: Vec<u8>, ascii: String| -> String {
        let open = format!(r#"<DataArray type="{ty}" Name="{name}" NumberOfComponents="{comps}""#);
        let (header, body) = block(&raw, style);
        match style.encoding {
            Encoding::Ascii => format!("{open} format=\"ascii\">\n{ascii}\n</DataArray>\n"),
            Encoding::Binary => {
                let text = if style.zlib {
                    format!("{}{}", b64(&header), b64(&body))
                } else {
                    b64(&[header, body].concat())
                };
                format!("{open} format=\"binary\">\n  {text}\n</DataArray>\n")
            }
            Encoding::AppendedRaw | Encoding::AppendedBase64 => {
                let offset = appended.len();
                if matches!(style.encoding, Encoding::AppendedRaw) {
                    appended.extend(&header);
                    appended.extend(&body);
                } else if style.zlib {
                    appended.extend(b64(&header).bytes());
                    appended.extend(b64(&body).bytes());
                } else {
                    appended.extend(b64(&[header, body].concat()).bytes());
                }
                format!("{open} format=\"appended\" offset=\"{offset}\"/>\n")
            }
        }
    };
    let f64_bytes = |xs: &[f64]| -> Vec<u8> {
        xs.iter()
            .flat_map(|x| {
                if style.big_endian {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                }
            })
            .collect()
    };
    let i32_bytes = |xs: &[i32]| -> Vec<u8> {
        xs.iter()
            .flat_map(|x| {
                if style.big_endian {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                }
            })
            .collect()
    };
    let mut body = String::new();
    for mesh in pieces {
        let xyz: Vec<f64> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let conn: Vec<i32> = mesh.triangles.iter().flatten().map(|&v| v as i32).collect();
        let offs: Vec<i32> = (1..=mesh.triangles.len() as i32).map(|k| 3 * k).collect();
        let join = |v: Vec<String>| v.join(" ");
        body.push_str(&format!(
            "<Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n<PointData Normals=\"n\"><DataArray type=\"Float32\" Name=\"n\" format=\"ascii\">1 2 3</DataArray></PointData>\n<Points>\n",
            mesh.positions.len(),
            mesh.triangles.len()
        ));
        body.push_str(&array(
            "Points",
            "Float64",
            3,
            f64_bytes(&xyz),
            join(xyz.iter().map(|x| format!("{x:?}")).collect()),
        ));
        body.push_str("</Points>\n<Polys>\n");
        body.push_str(&array(
            "connectivity",
            "Int32",
            1,
            i32_bytes(&conn),
            join(conn.iter().map(i32::to_string).collect()),
        ));
        body.push_str(&array(
            "offsets",
            "Int32",
            1,
            i32_bytes(&offs),
            join(offs.iter().map(i32::to_string).collect()),
        ));
        body.push_str("</Polys>\n</Piece>\n");
    }
    let mut out = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" header_type=\"{}\"{}>\n<PolyData>\n{body}</PolyData>\n",
        if style.big_endian { "BigEndian" } else { "LittleEndian" },
        if style.header64 { "UInt64" } else { "UInt32" },
        if style.zlib { " compressor=\"vtkZLibDataCompressor\"" } else { "" },
    )
    .into_bytes();
    if !appended.is_empty() {
        let enc = if matches!(style.encoding, Encoding::AppendedRaw) {
            "raw"
        } else {
            "base64"
        };
        out.extend(format!("<AppendedData encoding=\"{enc}\">\n  _").bytes());
        out.extend(&appended);
        out.extend(b"\n</AppendedData>\n");
    }
    out.extend(b"</VTKFile>\n");
    out
}

/// Writes a legacy ASCII VTK POLYDATA file, classic cell layout or the 5.x OFFSETS layout.
pub fn write_legacy_vtk(mesh: &TriMesh, title: &str, v5: bool) -> Vec<u8> {
    let mut s = format!(
        "# vtk DataFile Version {}\n{title}\nASCII\nDATASET POLYDATA\n",
        if v5 { "5.1" } else { "3.0" }
    );
    s.push_str(&format!("POINTS {} double\n", mesh.positions.len()));
    for p in &mesh.positions {
        s.push_str(&format!("{:?} {:?} {:?}\n", p.x, p.y, p.z));
    }
    let n = mesh.triangles.len();
    if v5 {
        s.push_str(&format!(
            "POLYGONS {} {}\nOFFSETS vtktypeint64\n",
            n + 1,
            3 * n
        ));
        for k in 0..=n {
            s.push_str(&format!("{} ", 3 * k));
        }
        s.push_str("\nCONNECTIVITY vtktypeint64\n");
        for t in &mesh.triangles {
            s.push_str(&format!("{} {} {}\n", t[0], t[1], t[2]));
        }
    } else {
        s.push_str(&format!("POLYGONS {n} {}\n", 4 * n));
        for t in &mesh.triangles {
            s.push_str(&format!("3 {} {} {}\n", t[0], t[1], t[2]));
        }
    }
    s.push_str(&format!(
        "POINT_DATA {}\nSCALARS s float 1\n",
        mesh.positions.len()
    ));
    s.into_bytes()
}
