//! A Novel pedar ASCII export (.asc) (its importer, whatever the bytes
//! look like).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::{import_pressure, ImportOptions, PressureFormat};

fuzz_target!(|bytes: &[u8]| {
    let options = ImportOptions {
        format: Some(PressureFormat::PedarAsc),
        ..ImportOptions::default()
    };
    check(
        "pedar",
        import_pressure(bytes, "recording", &options),
        trial::valid,
    );
});
