//! Nothing a user can send panics: random bytes, truncations and byte mutations of real and
//! written files in every format, read with every name hint (a deterministic seed, so a failure
//! reproduces). A panic here would reach JavaScript as an opaque "unreachable".

mod support;

use stancelab_meshio::{
    read_mesh, read_poses, write_obj, write_stl_ascii, write_stl_binary, Units,
};
use support::{geometry, peer, write_legacy_vtk, write_vtp, Encoding, Rng, VtpStyle};

const HINTS: [Option<&str>; 5] = [
    None,
    Some("a.stl"),
    Some("a.obj"),
    Some("a.vtp"),
    Some("a.vtk"),
];

/// Mutations per corpus file; `MESHIO_FUZZ_ROUNDS=5000 cargo test --release` searches harder.
fn rounds(default: usize) -> usize {
    std::env::var("MESHIO_FUZZ_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(default)
}

fn corpus() -> Vec<Vec<u8>> {
    let foot = geometry("r_foot.vtp");
    let talus = read_mesh(&geometry("r_talus.vtp"), None, Units::Metres)
        .unwrap()
        .mesh;
    let style = |encoding, zlib| VtpStyle {
        encoding,
        zlib,
        header64: false,
        big_endian: false,
    };
    vec![
        foot,
        geometry("r_talus.vtp"),
        write_stl_binary(&talus),
        write_stl_ascii(&talus, "talus"),
        write_obj(&talus),
        write_legacy_vtk(&talus, "talus", false),
        write_legacy_vtk(&talus, "talus", true),
        write_vtp(&[&talus], style(Encoding::Binary, true)),
        write_vtp(&[&talus], style(Encoding::AppendedRaw, true)),
        write_vtp(&[&talus], style(Encoding::AppendedBase64, false)),
        peer("talus_binary_zlib.vtp"),
        peer("talus_appended.vtp"),
        peer("talus_appended_base64_zlib.vtp"),
        peer("foot_legacy.vtk"),
    ]
}

/// Reads with every hint and unit choice; the result may be an error, never a panic.
fn read_all_ways(bytes: &[u8]) {
    for hint in HINTS {
        let _ = read_mesh(bytes, hint, Units::Auto);
    }
    let _ = read_mesh(bytes, None, Units::Millimetres);
    let _ = read_poses(bytes);
}

#[test]
fn the_corpus_reads_and_its_truncations_do_not_panic() {
    let mut rng = Rng(0x5eed_2026);
    for file in corpus() {
        // Every file of the corpus is itself valid (guards against a corpus of errors).
        if let Err(e) = read_mesh(&file, None, Units::Auto) {
            panic!("corpus file does not read: {e}");
        }
        for _ in 0..rounds(40) {
            let cut = rng.below(file.len() + 1);
            read_all_ways(&file[..cut]);
        }
    }
}

#[test]
fn mutated_files_do_not_panic() {
    let mut rng = Rng(0xdead_beef_1234);
    // Bytes that matter to the parsers: digits, signs, separators, XML and base64 characters.
    let alphabet = b"0123456789-+.eE \n\t/,<>=\"_#fvnaNIi\x00\xff";
    for file in corpus() {
        for _ in 0..rounds(60) {
            let mut bytes = file.clone();
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(bytes.len());
                match rng.below(3) {
                    0 => bytes[at] = alphabet[rng.below(alphabet.len())],
                    1 => {
                        bytes.remove(at);
                    }
                    _ => bytes.insert(at, alphabet[rng.below(alphabet.len())]),
                }
            }
            read_all_ways(&bytes);
        }
    }
}

#[test]
fn random_bytes_do_not_panic() {
    let mut rng = Rng(42);
    for round in 0..rounds(500) {
        let len = rng.below(600);
        let mut bytes: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        // Give some inputs a plausible start so the parsers get past their first check.
        let starts: [&[u8]; 6] = [
            b"solid x\n",
            b"<?xml version=\"1.0\"?><VTKFile type=\"PolyData\">",
            b"# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n",
            b"v 0 0 0\n",
            b"t,x,y,z,qw,qx,qy,qz\n",
            b"",
        ];
        let start = starts[round % starts.len()];
        bytes.splice(0..0, start.iter().copied());
        read_all_ways(&bytes);
    }
}
