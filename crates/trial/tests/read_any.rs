//! `read_any`: the one reader of a file's bytes, its options and the kinetics it adds.

use stancelab_trial::{
    add_kinetics, read_any, FileKind, KineticsParts, PitchMm, PressureFormat, ReadError,
    ReadOptions, Trial,
};

const CSV: &str =
    "# rows: 1\n# cols: 2\n# pitch_mm: 5\n# rate_hz: 100\n# units: kPa\n0,100,300\n0.01,0,0\n";

#[test]
fn a_pressure_file_reads_with_its_format_name() {
    let (trial, kind) = read_any(CSV.as_bytes(), "two.csv", &ReadOptions::default()).unwrap();
    assert_eq!(kind, FileKind::Pressure(PressureFormat::StancelabCsv));
    assert_eq!(kind.name(), "stancelab_csv");
    assert_eq!(trial.pressure[0].frame_count(), 2);
}

#[test]
fn an_unknown_file_lists_every_supported_format() {
    let err = read_any(b"hello", "notes.txt", &ReadOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "notes.txt: unknown format; supported: .asf (Tekscan), .asc (pedar), .npy, .csv (stancelab), .stlb, .mot/.sto (OpenSim GRF), .trc, .c3d"
    );
}

#[test]
fn numpy_options_are_checked_by_name() {
    let half = ReadOptions {
        pitch_mm: Some(PitchMm::Square(5.0)),
        ..ReadOptions::default()
    };
    let err = half.npy("maps.npy").unwrap_err();
    assert!(
        err.to_string().contains("needs both pitch_mm and rate_hz"),
        "{err}"
    );
    let negative = ReadOptions {
        rate_hz: Some(-1.0),
        ..half.clone()
    };
    assert!(matches!(
        negative.npy("maps.npy"),
        Err(ReadError::Options { .. })
    ));
    let good = ReadOptions {
        pitch_mm: Some(PitchMm::RowCol([5.0, 7.0])),
        rate_hz: Some(100.0),
        units: Some("kPa".to_owned()),
        ..ReadOptions::default()
    };
    let npy = good.npy("maps.npy").unwrap().unwrap();
    assert!((npy.row_pitch_m - 0.005).abs() < 1e-15 && (npy.col_pitch_m - 0.007).abs() < 1e-15);
    assert_eq!(ReadOptions::default().npy("maps.npy").unwrap(), None);
}

#[test]
fn adding_a_file_without_the_parts_asked_for_is_an_error_and_changes_nothing() {
    let (trial, _) = read_any(CSV.as_bytes(), "two.csv", &ReadOptions::default()).unwrap();
    let err = add_kinetics(
        &trial,
        Trial::default(),
        "empty.trc",
        KineticsParts::Markers,
    )
    .unwrap_err();
    assert_eq!(err.to_string(), "empty.trc: holds no markers");
    let err = add_kinetics(&trial, Trial::default(), "e.mot", KineticsParts::Both).unwrap_err();
    assert_eq!(
        err.to_string(),
        "e.mot: holds no force plate or markers to add"
    );
}
