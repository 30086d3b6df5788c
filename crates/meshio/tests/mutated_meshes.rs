//! Small valid meshes in every format (and a poses CSV), with bytes changed, inserted, deleted,
//! spliced or cut off: each read either gives a mesh that passes `TriMesh::validate` with a
//! finite extent (poses: one unit quaternion and finite numbers per frame) or an error with a
//! message. Proptest shrinks a failure to the fewest mutations; `no_panic.rs` covers larger
//! real files without the validity check.

mod support;

use proptest::prelude::*;
use proptest::sample::Index;
use stancelab_meshio::{
    read_mesh, read_poses, write_obj, write_stl_ascii, write_stl_binary, Units,
};
use support::{octahedron, write_legacy_vtk, write_vtp, Encoding, VtpStyle};

/// Which reader a seed is for, with the name hint the mesh reader is given.
#[derive(Clone, Copy, Debug)]
enum Reader {
    Mesh(Option<&'static str>),
    Poses,
}

struct Seed {
    reader: Reader,
    bytes: Vec<u8>,
}

fn seeds() -> Vec<Seed> {
    // 0.1 m across: read as metres when the unit is detected.
    let mesh = octahedron(0.05);
    let style = |encoding, zlib| VtpStyle {
        encoding,
        zlib,
        header64: false,
        big_endian: false,
    };
    let seed = |name, bytes| Seed {
        reader: Reader::Mesh(name),
        bytes,
    };
    vec![
        seed(Some("a.stl"), write_stl_binary(&mesh)),
        seed(None, write_stl_ascii(&mesh, "octahedron")),
        seed(Some("a.obj"), write_obj(&mesh)),
        seed(None, write_legacy_vtk(&mesh, "octahedron", false)),
        seed(Some("a.vtk"), write_legacy_vtk(&mesh, "octahedron", true)),
        seed(None, write_vtp(&[&mesh], style(Encoding::Ascii, false))),
        seed(
            Some("a.vtp"),
            write_vtp(&[&mesh], style(Encoding::Binary, true)),
        ),
        seed(
            None,
            write_vtp(&[&mesh], style(Encoding::AppendedRaw, false)),
        ),
        Seed {
            reader: Reader::Poses,
            bytes: b"t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n0,0,0,0.01,1,0,0,0,0,0,-0.5,0,0,0\n\
                     0.01,0,0,0.005,0.9999,0.0141,0,0,0,0,-0.5,0.1,0,0\n"
                .to_vec(),
        },
    ]
}

/// The seeds, built once for all cases.
fn seeds_once() -> &'static [Seed] {
    static SEEDS: std::sync::OnceLock<Vec<Seed>> = std::sync::OnceLock::new();
    SEEDS.get_or_init(seeds)
}

/// `Ok` when the reader accepted a valid value, `Err` with the message when it refused.
/// Panics when an accepted value is invalid.
fn read(reader: Reader, bytes: &[u8]) -> Result<(), String> {
    match reader {
        Reader::Mesh(name) => {
            let imported = read_mesh(bytes, name, Units::Auto).map_err(|e| e.to_string())?;
            imported
                .mesh
                .validate()
                .expect("an accepted mesh validates");
            assert!(
                imported.extent_m.is_finite() && imported.extent_m > 0.0,
                "extent {} m",
                imported.extent_m
            );
        }
        Reader::Poses => {
            let poses = read_poses(bytes).map_err(|e| e.to_string())?;
            assert_eq!(poses.t.len(), poses.poses.len());
            for row in &poses.poses {
                // Accepted quaternions are normalised: |q| = 1 to rounding.
                assert!((row.orientation.length() - 1.0).abs() < 1e-12, "{row:?}");
                assert!(row.t_s.is_finite() && row.position_m.is_finite(), "{row:?}");
            }
        }
    }
    Ok(())
}

/// One change to a file's bytes; positions as [`Index`]es so that they fit any length.
#[derive(Clone, Debug)]
enum Mutation {
    Set(Index, u8),
    Insert(Index, u8),
    Delete(Index),
    /// Copies `len` bytes from `from` over the bytes at `to`.
    Splice {
        from: Index,
        to: Index,
        len: usize,
    },
    Truncate(Index),
}

fn apply(bytes: &mut Vec<u8>, mutation: &Mutation) {
    let n = bytes.len();
    if n == 0 {
        return;
    }
    match *mutation {
        Mutation::Set(ref at, byte) => bytes[at.index(n)] = byte,
        Mutation::Insert(ref at, byte) => bytes.insert(at.index(n + 1), byte),
        Mutation::Delete(ref at) => {
            bytes.remove(at.index(n));
        }
        Mutation::Splice {
            ref from,
            ref to,
            len,
        } => {
            let (from, to) = (from.index(n), to.index(n));
            let len = len.min(n - from).min(n - to);
            bytes.copy_within(from..from + len, to);
        }
        Mutation::Truncate(ref at) => bytes.truncate(at.index(n)),
    }
}

/// Digits, signs, separators, XML and base64 characters half the time, any byte otherwise.
fn byte() -> impl Strategy<Value = u8> {
    prop_oneof![
        any::<u8>(),
        proptest::sample::select(b"0123456789-+.eE \n\t/,<>=\"_#fvnaNIi".to_vec()),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<Index>(), byte()).prop_map(|(at, b)| Mutation::Set(at, b)),
        1 => (any::<Index>(), byte()).prop_map(|(at, b)| Mutation::Insert(at, b)),
        1 => any::<Index>().prop_map(Mutation::Delete),
        1 => (any::<Index>(), any::<Index>(), 1..64_usize)
            .prop_map(|(from, to, len)| Mutation::Splice { from, to, len }),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ]
}

#[test]
fn every_seed_is_accepted_as_it_is() {
    for seed in seeds_once() {
        if let Err(message) = read(seed.reader, &seed.bytes) {
            panic!("{:?}: {message}", seed.reader);
        }
    }
}

/// 4096 cases (a second or two in a debug build), or `PROPTEST_CASES`.
fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|cases| cases.parse().ok())
        .unwrap_or(4096);
    ProptestConfig::with_cases(cases)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_files_are_accepted_valid_or_refused_with_a_message(
        seed in any::<Index>(),
        mutations in proptest::collection::vec(mutation(), 1..6),
    ) {
        let seed = seed.get(seeds_once());
        let mut bytes = seed.bytes.clone();
        for mutation in &mutations {
            apply(&mut bytes, mutation);
        }
        if let Err(message) = read(seed.reader, &bytes) {
            // One printable line a person can read: untrusted text is quoted escaped and cut.
            let problem = stancelab_testdata::message_problem(&message);
            prop_assert!(problem.is_none(), "{:?}: {}", seed.reader, problem.unwrap_or_default());
        }
    }
}
