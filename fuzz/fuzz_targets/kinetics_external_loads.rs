//! An OpenSim ExternalLoads .xml (which force-plate columns act on which foot).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{accepted, check};
use stancelab_trial::kinetics::read_external_loads;

fuzz_target!(|bytes: &[u8]| {
    check(
        "external loads",
        read_external_loads(bytes, "grf.xml"),
        accepted,
    );
});
