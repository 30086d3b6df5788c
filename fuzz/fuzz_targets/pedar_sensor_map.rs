//! The pedar sensor map CSV (sensor positions and areas) a user supplies beside a pedar file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{accepted, check};
use stancelab_trial::PedarSensorMap;

fuzz_target!(|bytes: &[u8]| {
    check(
        "sensor map",
        PedarSensorMap::from_csv(bytes, "map.csv"),
        accepted,
    );
});
