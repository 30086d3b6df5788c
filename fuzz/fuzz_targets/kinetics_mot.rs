//! An OpenSim .mot/.sto table, and the force plates of its ground-reaction columns.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{accepted, check, trial};
use stancelab_trial::kinetics::{grf_force_plates, read_mot};
use stancelab_trial::Trial;

fuzz_target!(|bytes: &[u8]| {
    if let Some(table) = check("mot", read_mot(bytes, "grf.mot"), accepted) {
        let plates = grf_force_plates(&table, "grf.mot").map(|force_plates| Trial {
            force_plates,
            ..Trial::default()
        });
        check("mot plates", plates, trial::valid);
    }
});
