//! A surface mesh of unknown format: `read_mesh` detects it from the bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::mesh::read_every_way;

fuzz_target!(|bytes: &[u8]| {
    read_every_way(bytes, None);
});
