//! A NumPy array of frames x rows x cols (its importer, whatever the bytes look like), with the
//! 5 mm pitch and 100 Hz the page asks the user for.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stancelab_fuzz::{check, trial};
use stancelab_trial::{
    import_pressure, AnteriorDirection, ImportOptions, NpyOptions, PressureFormat, PressureUnit,
};

fuzz_target!(|bytes: &[u8]| {
    let options = ImportOptions {
        format: Some(PressureFormat::Npy),
        npy: Some(NpyOptions {
            row_pitch_m: 0.005,
            col_pitch_m: 0.005,
            sensor_area_m2: None,
            rate_hz: 100.0,
            units: PressureUnit::KPa,
            anterior: AnteriorDirection::PlusY,
        }),
        ..ImportOptions::default()
    };
    check(
        "npy",
        import_pressure(bytes, "recording", &options),
        trial::valid,
    );
});
