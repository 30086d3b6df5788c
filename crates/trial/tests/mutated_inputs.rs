//! Every reader of user bytes, on small valid files with bytes changed, inserted, deleted,
//! spliced in from elsewhere or cut off, either accepts a value that passes its own validation
//! or refuses with an error whose message is one printable line of at most 1000 characters; it never panics. Proptest shrinks a failure to
//! the fewest mutations (`PROPTEST_CASES=5000 cargo test --release --test mutated_inputs`
//! searches harder). Without `PROPTEST_CASES`, 4096 cases.

mod common;

use common::{fixture, real_data, synthetic_grid, FSCAN_LEFT, PEDAR};
use proptest::prelude::*;
use proptest::sample::Index;
use stancelab_trial::{
    read_any, read_bundle, read_image_csv, read_loads_csv, write_bundle, write_pressure_csv,
    PedarSensorMap, PitchMm, ReadOptions, Trial,
};

/// Which reader a seed is for.
#[derive(Clone, Copy, Debug)]
enum Reader {
    /// [`read_any`] with this file name (its extension picks the kinetics readers).
    Any(&'static str),
    Loads,
    Image,
    SensorMap,
}

/// A small valid file and its reader.
struct Seed {
    reader: Reader,
    bytes: Vec<u8>,
}

/// The lines of `text` from the first through `count`, line ends kept.
fn first_lines(text: &str, count: usize) -> String {
    text.split_inclusive('\n').take(count).collect()
}

/// The F-Scan movie cut to its first two frames, its header's frame count set to match.
fn two_frame_fscan() -> Vec<u8> {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let third = text.find("Frame 3\r\n").expect("frame 3");
    let cut = text[..third].replacen("END_FRAME 205", "END_FRAME 2", 1);
    format!("{cut}@@\r\n").into_bytes()
}

/// The pedar export cut to its first three frames (0.06 s at 50 Hz).
fn three_frame_pedar() -> Vec<u8> {
    let text = String::from_utf8(real_data(PEDAR)).expect("ASCII");
    first_lines(&text, 13)
        .replacen("total time [secs]:  22.280", "total time [secs]:  0.060", 1)
        .into_bytes()
}

/// The OpenSim ground reaction table cut to its first 40 rows.
fn forty_row_grf() -> Vec<u8> {
    let text = String::from_utf8(real_data(
        "opensim_gait/gait2354_subject01/subject01_walk1_grf.mot",
    ))
    .expect("ASCII");
    let header = text.find("time\t").expect("column names");
    let rows = first_lines(&text[header..], 41);
    format!("{}{rows}", &text[..header])
        .replacen("nRows=1501", "nRows=40", 1)
        .into_bytes()
}

/// The OpenSim marker file cut to its first 10 frames (NumFrames and OrigNumFrames set to 10).
fn ten_frame_trc() -> Vec<u8> {
    let text = String::from_utf8(real_data(
        "opensim_gait/gait2354_subject01/subject01_walk1.trc",
    ))
    .expect("ASCII");
    let mut lines: Vec<String> = text
        .split_inclusive('\n')
        .take(16)
        .map(str::to_owned)
        .collect();
    let mut counts: Vec<String> = lines[2].split('\t').map(str::to_owned).collect();
    counts[2] = "10".to_owned();
    counts[7] = "10\r\n".to_owned();
    lines[2] = counts.join("\t");
    lines.concat().into_bytes()
}

fn seeds() -> Vec<Seed> {
    let grid = synthetic_grid(4, 3, 4, &[0, 11]);
    let bundle = write_bundle(&Trial {
        pressure: vec![synthetic_grid(3, 2, 3, &[5])],
        ..Trial::default()
    })
    .expect("valid trial");
    let any = |name: &'static str, bytes: Vec<u8>| Seed {
        reader: Reader::Any(name),
        bytes,
    };
    let table = |reader: Reader, text: &str| Seed {
        reader,
        bytes: text.as_bytes().to_vec(),
    };
    vec![
        any(
            "grid.csv",
            write_pressure_csv(&grid).expect("valid grid").into_bytes(),
        ),
        any("grid.stlb", bundle),
        any("f32.npy", fixture("numpy_f32_c.npy")),
        any("f64.npy", fixture("numpy_f64_fortran.npy")),
        any("i16.npy", fixture("numpy_i16_bigendian.npy")),
        any("walk.asf", two_frame_fscan()),
        any("walk.asc", three_frame_pedar()),
        any("grf.mot", forty_row_grf()),
        any("walk.trc", ten_frame_trc()),
        table(
            Reader::Loads,
            "t,fz,cop_x,cop_y,mtp_deg\n0,0,0,0,0\n0.01,250.5,0.02,-0.01,5\n0.02,700,0.08,0,12\n",
        ),
        table(Reader::Image, "0,1.5,,3\n4,NaN,6,7.25\n0,0,0,1e2\n"),
        table(
            Reader::SensorMap,
            "sensor,x_mm,y_mm,area_mm2,foot\n1,12.5,240,190,left\n2,-12.5,40,210,left\n\
             1,-12.5,240,190,right\n2,12.5,40,210,right\n",
        ),
    ]
}

/// Options that give `.npy` files the pitch and rate they do not store.
fn options_for(name: &str) -> ReadOptions {
    if name.ends_with(".npy") {
        ReadOptions {
            pitch_mm: Some(PitchMm::Square(5.0)),
            rate_hz: Some(100.0),
            ..ReadOptions::default()
        }
    } else {
        ReadOptions::default()
    }
}

/// The verdict of one read: `Ok` when the value passed its validation, `Err` with the error's
/// message when the reader refused. Panics when an accepted value is invalid.
fn read(reader: Reader, bytes: &[u8]) -> Result<(), String> {
    match reader {
        Reader::Any(name) => {
            let (trial, _) =
                read_any(bytes, name, &options_for(name)).map_err(|e| e.to_string())?;
            trial.validate().expect("an accepted trial validates");
            if !trial.pressure.is_empty() {
                let bundle = write_bundle(&trial).expect("an accepted trial writes as a bundle");
                read_bundle(&bundle).expect("the bundle of an accepted trial reads back");
            }
        }
        Reader::Loads => {
            let frames = read_loads_csv(bytes, "loads.csv").map_err(|e| e.to_string())?;
            for (frame, load) in frames.iter().enumerate() {
                assert!(load.t_s.is_finite(), "frame {frame}: t {}", load.t_s);
                load.start.validate(frame).expect("start poses validate");
            }
        }
        Reader::Image => {
            let image = read_image_csv(bytes, "image.csv").map_err(|e| e.to_string())?;
            assert_eq!(image.values.len(), image.rows * image.cols);
        }
        Reader::SensorMap => {
            let map = PedarSensorMap::from_csv(bytes, "map.csv").map_err(|e| e.to_string())?;
            for site in map.left.iter().chain(&map.right) {
                assert!(
                    [site.x_m, site.y_m, site.area_m2]
                        .iter()
                        .all(|v| v.is_finite()),
                    "{site:?}"
                );
            }
        }
    }
    Ok(())
}

/// One change to a file's bytes. Positions are drawn as [`Index`]es so that they fit any length;
/// `Head` positions fall in the first 256 bytes, where the headers are.
#[derive(Clone, Debug)]
enum Mutation {
    Set(Index, u8),
    Head(Index, u8),
    Insert(Index, u8),
    Delete(Index),
    /// Copies `len` bytes from `from` over the bytes at `to` (a repeated or shifted field).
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
        Mutation::Head(ref at, byte) => bytes[at.index(n.min(256))] = byte,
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

/// Bytes that matter to the text formats (digits, signs, separators, header markers) half the
/// time, any byte otherwise.
fn byte() -> impl Strategy<Value = u8> {
    prop_oneof![
        any::<u8>(),
        proptest::sample::select(b"0123456789-+.eE,;\t\r\n #:=@BNaIf_".to_vec()),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<Index>(), byte()).prop_map(|(at, b)| Mutation::Set(at, b)),
        3 => (any::<Index>(), byte()).prop_map(|(at, b)| Mutation::Head(at, b)),
        1 => (any::<Index>(), byte()).prop_map(|(at, b)| Mutation::Insert(at, b)),
        1 => any::<Index>().prop_map(Mutation::Delete),
        1 => (any::<Index>(), any::<Index>(), 1..64_usize)
            .prop_map(|(from, to, len)| Mutation::Splice { from, to, len }),
        1 => any::<Index>().prop_map(Mutation::Truncate),
    ]
}

#[test]
fn every_seed_is_accepted_as_it_is() {
    for seed in seeds() {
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
        let seeds = seeds_once();
        let seed = seed.get(seeds);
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

/// The seeds, built once for all cases (the real files are read and cut only once).
fn seeds_once() -> &'static [Seed] {
    static SEEDS: std::sync::OnceLock<Vec<Seed>> = std::sync::OnceLock::new();
    SEEDS.get_or_init(seeds)
}

/// A header value of 20,000 characters with control characters in it is quoted escaped and cut:
/// the message stays one short printable line.
#[test]
fn a_huge_hostile_header_value_is_quoted_short() {
    let value = format!("\u{1b}[31m{}\u{7}\r\n", "9".repeat(20_000));
    let file = format!("grf\nversion=1\nnRows={value}\nnColumns=2\nendheader\ntime\tx\n0\t1\n");
    let error = read_any(file.as_bytes(), "grf.mot", &ReadOptions::default()).expect_err("refused");
    let message = error.to_string();
    assert!(message.contains("must be a whole number"), "{message}");
    assert!(message.contains("\\u{1b}[31m"), "{message}");
    assert!(!message.chars().any(char::is_control), "{message:?}");
    assert!(
        message.chars().count() < 300,
        "{} characters",
        message.chars().count()
    );
}
