//! A stancelab bundle (.stlb): preamble, JSON header, arrays (crates/trial/BUNDLE.md).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::read_bundle;

fuzz_target!(|bytes: &[u8]| {
    check("bundle", read_bundle(bytes), trial::valid);
});
