//! Any file the command line and the page open, through `read_any`: the format from the bytes,
//! else from each supported extension in turn (so the kinetics readers chosen by name run too).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::{read_any, PitchMm, ReadOptions};

const NAMES: [&str; 10] = [
    "recording",
    "r.asf",
    "r.asc",
    "r.csv",
    "r.npy",
    "r.stlb",
    "r.mot",
    "r.sto",
    "r.trc",
    "r.c3d",
];

fuzz_target!(|bytes: &[u8]| {
    let npy = ReadOptions {
        pitch_mm: Some(PitchMm::Square(5.0)),
        rate_hz: Some(100.0),
        ..ReadOptions::default()
    };
    for name in NAMES {
        let options = if name.ends_with(".npy") {
            &npy
        } else {
            &ReadOptions::default()
        };
        check(
            name,
            read_any(bytes, name, options).map(|(t, _)| t),
            trial::valid,
        );
    }
});
