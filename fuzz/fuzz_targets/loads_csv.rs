//! The loads CSV that drives a stance (time, vertical force, centre of pressure, start pose).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::check;
use stancelab_trial::read_loads_csv;

fuzz_target!(|bytes: &[u8]| {
    check("loads", read_loads_csv(bytes, "loads.csv"), |frames| {
        frames
            .iter()
            .enumerate()
            .try_for_each(|(frame, load)| load.start.validate(frame))
    });
});
