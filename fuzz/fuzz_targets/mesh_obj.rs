//! A Wavefront OBJ surface mesh, read as the CLI and the page read one named `.obj`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::mesh::read_every_way;

fuzz_target!(|bytes: &[u8]| {
    read_every_way(bytes, Some("mesh.obj"));
});
