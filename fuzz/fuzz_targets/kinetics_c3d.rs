//! A C3D file: header, parameter section, 3D points and analog data, force plates of types 2 and 3.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::kinetics::read_c3d;
use stancelab_trial::Trial;

fuzz_target!(|bytes: &[u8]| {
    let read = read_c3d(bytes, "trial.c3d").map(|c3d| Trial {
        force_plates: c3d.force_plates,
        markers: Some(c3d.markers),
        ..Trial::default()
    });
    check("c3d", read, trial::valid);
});
