//! An OpenSim .trc marker file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::kinetics::read_trc;
use stancelab_trial::Trial;

fuzz_target!(|bytes: &[u8]| {
    let read = read_trc(bytes, "walk.trc").map(|markers| Trial {
        markers: Some(markers),
        ..Trial::default()
    });
    check("trc", read, trial::valid);
});
