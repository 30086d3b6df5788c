//! A cell whose number parses but lies beyond the largest pressure a recording stores (f32,
//! about 3.4e38 Pa) is refused with its line, frame and cell, in every pressure format: stored
//! as infinity it would fail the recording's own validation later, far from the file.

mod common;

use common::{real_data, FSCAN_LEFT, PEDAR};
use stancelab_trial::{
    import_pressure, AnteriorDirection, ImportOptions, NpyOptions, PressureUnit, TrialError,
};

/// 1e39 kPa = 1e42 Pa: a finite f64, beyond f32's 3.4e38.
const HUGE: &str = "1e39";

fn refused(result: Result<stancelab_trial::Trial, TrialError>) -> (usize, usize, String) {
    match result {
        Err(TrialError::PressureOutOfRange {
            frame, cell, text, ..
        }) => (frame, cell, text),
        other => panic!("expected PressureOutOfRange, got {other:?}"),
    }
}

#[test]
fn an_fscan_cell_beyond_the_stored_range_is_refused() {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    // The first row of frame 1 is `B,B,B,B,B,B,B,B,B,0,...`: cell 9 is the first inside the outline.
    let first_frame = text.find("Frame 1\r\n").expect("frame 1") + "Frame 1\r\n".len();
    let cell = first_frame + text[first_frame..].find('0').expect("a measured cell");
    let bytes = format!("{}{HUGE}{}", &text[..cell], &text[cell + 1..]);
    let options = ImportOptions::default();
    let (frame, cell, found) = refused(import_pressure(bytes.as_bytes(), "huge.asf", &options));
    assert_eq!((frame, cell, found.as_str()), (1, 9, HUGE));
}

#[test]
fn a_stancelab_csv_cell_beyond_the_stored_range_is_refused() {
    let csv = format!(
        "# stancelab-pressure-csv: 1\n# rows: 1\n# cols: 2\n# pitch_mm: 5\n# rate_hz: 100\n\
         # units: kPa\n0,100,300\n0.01,0,{HUGE}\n"
    );
    let error = import_pressure(csv.as_bytes(), "huge.csv", &ImportOptions::default())
        .expect_err("1e42 Pa");
    assert_eq!(
        error.to_string(),
        "huge.csv, line 8, frame 2, cell 1: `1e39` is beyond the largest pressure a recording \
         stores (3.4e38 Pa); the number is corrupt, export the file again"
    );
}

#[test]
fn a_pedar_sensor_beyond_the_stored_range_is_refused() {
    let text = String::from_utf8(real_data(PEDAR)).expect("ASCII");
    // Sensor 3 of the first frame reads 15.000 kPa.
    let bytes = text.replacen(" 15.000", &format!(" {HUGE}"), 1);
    let options = ImportOptions::default();
    let (frame, sensor, found) = refused(import_pressure(bytes.as_bytes(), "huge.asc", &options));
    assert_eq!((frame, sensor, found.as_str()), (1, 3, HUGE));
}

/// A NumPy v1.0 file of little-endian f64 values, C order.
fn npy_f64(shape: [usize; 3], values: &[f64]) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}, {}), }}",
        shape[0], shape[1], shape[2]
    );
    // Magic (6) + version (2) + length (2) + header, padded with spaces to a multiple of 64 and ended by \n.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend(u16::try_from(header.len()).expect("short").to_le_bytes());
    bytes.extend(header.bytes());
    bytes.extend(values.iter().flat_map(|v| v.to_le_bytes()));
    bytes
}

#[test]
fn a_numpy_value_beyond_the_stored_range_is_refused() {
    let options = ImportOptions {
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
    let fine = npy_f64([2, 1, 2], &[1.0, 2.0, 3.0, 4.0]);
    assert!(import_pressure(&fine, "fine.npy", &options).is_ok());
    let huge = npy_f64([2, 1, 2], &[1.0, 2.0, 3.0, 1e39]);
    let (frame, cell, found) = refused(import_pressure(&huge, "huge.npy", &options));
    assert_eq!((frame, cell, found.as_str()), (2, 1, "1e39"));
}

/// A negative pressure is refused by the importer itself (not only by `read_any`), in every
/// text format: what `import_pressure` accepts passes `Trial::validate`.
#[test]
fn a_negative_pressure_is_refused_by_every_importer() {
    let csv = "# stancelab-pressure-csv: 1\n# rows: 1\n# cols: 2\n# pitch_mm: 5\n# rate_hz: 100\n\
               # units: kPa\n0,100,300\n0.01,-2.5,0\n";
    let fscan = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let first_frame = fscan.find("Frame 1\r\n").expect("frame 1") + "Frame 1\r\n".len();
    let cell = first_frame + fscan[first_frame..].find('0').expect("a measured cell");
    let fscan = format!("{}-36{}", &fscan[..cell], &fscan[cell + 1..]);
    let pedar = String::from_utf8(real_data(PEDAR))
        .expect("ASCII")
        .replacen(" 15.000", " -7.500", 1);
    for (bytes, name) in [
        (csv.to_owned(), "negative.csv"),
        (fscan, "negative.asf"),
        (pedar, "negative.asc"),
    ] {
        let error = import_pressure(bytes.as_bytes(), name, &ImportOptions::default())
            .expect_err("a negative pressure");
        let message = error.to_string();
        assert!(
            message.contains("pressures must be >= 0"),
            "{name}: {message}"
        );
        assert!(message.contains(name), "{name}: {message}");
    }
}
