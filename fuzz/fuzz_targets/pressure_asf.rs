//! A Tekscan F-Scan ASCII movie (.asf) (its importer, whatever the bytes
//! look like).
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::{import_pressure, ImportOptions, PressureFormat};

fuzz_target!(|bytes: &[u8]| {
    let options = ImportOptions {
        format: Some(PressureFormat::TekscanAsf),
        ..ImportOptions::default()
    };
    check(
        "asf",
        import_pressure(bytes, "recording", &options),
        trial::valid,
    );
});
