//! A stancelab results document (JSON), as the viewers read one.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{accepted, check};
use stancelab_results::read_document;

fuzz_target!(|bytes: &[u8]| {
    if let Ok(json) = std::str::from_utf8(bytes) {
        check("results", read_document(json), accepted);
    }
});
