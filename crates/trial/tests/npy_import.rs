//! NumPy `.npy` import: arrays written by numpy (tests/fixtures/make_npy_fixtures.py) and by the test itself.

mod common;

use common::fixture;
use stancelab_trial::{
    import_pressure, AnteriorDirection, ImportOptions, MeasuredPressure, NpyOptions, PressureUnit,
    SensorLayout, TrialError,
};

fn options(units: PressureUnit) -> ImportOptions {
    ImportOptions {
        npy: Some(NpyOptions {
            row_pitch_m: 0.005,
            col_pitch_m: 0.005,
            sensor_area_m2: None,
            rate_hz: 100.0,
            units,
            anterior: AnteriorDirection::PlusY,
        }),
        ..ImportOptions::default()
    }
}

fn import(bytes: &[u8], name: &str, units: PressureUnit) -> Result<MeasuredPressure, TrialError> {
    let trial = import_pressure(bytes, name, &options(units))?;
    Ok(trial
        .pressure
        .into_iter()
        .next()
        .unwrap_or_else(|| unreachable!("one recording")))
}

/// A version 1.0 `.npy` as `numpy.save` lays it out: magic, version, u16 header length, dict padded to 64 bytes.
fn npy(descr: &str, fortran: bool, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let shape_text = match shape {
        [single] => format!("({single},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let fortran = if fortran { "True" } else { "False" };
    let mut dict =
        format!("{{'descr': '{descr}', 'fortran_order': {fortran}, 'shape': {shape_text}, }}");
    while (10 + dict.len() + 1) % 64 != 0 {
        dict.push(' ');
    }
    dict.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.extend_from_slice(data);
    out
}

/// value(frame, row, col) of make_npy_fixtures.py, kPa.
fn value(frame: usize, row: usize, col: usize) -> f64 {
    100.0 * frame as f64 + 10.0 * row as f64 + col as f64 + 0.5
}

#[test]
fn numpy_fortran_f64_with_a_nan_cell_reads_in_c_order_with_a_mask() {
    let recording = import(
        &fixture("numpy_f64_fortran.npy"),
        "f.npy",
        PressureUnit::KPa,
    )
    .expect("valid");
    assert_eq!(
        (recording.frame_count(), recording.rows, recording.cols),
        (4, 3, 5)
    );
    assert_eq!(recording.masked_cell_count(), 1);
    assert!(!recording.mask[5 + 2], "row 1, col 2 is NaN in every frame");
    for frame in 0..4 {
        for row in 0..3 {
            for col in 0..5 {
                let got = recording.frame(frame).expect("frame")[row * 5 + col];
                let want = if (row, col) == (1, 2) {
                    0.0
                } else {
                    (value(frame, row, col) * 1e3) as f32
                };
                assert_eq!(got, want, "frame {frame} row {row} col {col}");
            }
        }
    }
    let SensorLayout::Grid { sensor_area_m2, .. } = recording.layout else {
        panic!("grid")
    };
    assert_eq!(
        sensor_area_m2,
        0.005 * 0.005,
        "area defaults to the pitch product"
    );
}

#[test]
fn numpy_big_endian_int16_and_c_order_f32_agree_with_the_formula() {
    let integers = import(
        &fixture("numpy_i16_bigendian.npy"),
        "i.npy",
        PressureUnit::Pa,
    )
    .expect("valid");
    let floats = import(&fixture("numpy_f32_c.npy"), "c.npy", PressureUnit::Pa).expect("valid");
    for frame in 0..4 {
        for cell in 0..15 {
            let (row, col) = (cell / 5, cell % 5);
            assert_eq!(
                integers.frame(frame).expect("frame")[cell],
                (value(frame, row, col) - 0.5) as f32
            );
            assert_eq!(
                floats.frame(frame).expect("frame")[cell],
                value(frame, row, col) as f32
            );
        }
    }
}

/// Encodes one value as a dtype's bytes.
type Encoder = fn(u64) -> Vec<u8>;

#[test]
fn every_integer_and_float_dtype_decodes() {
    // One frame of 2 x 2 with values 1, 2, 3, 120, which every dtype holds exactly (i8 tops out at 127).
    let values = [1_u64, 2, 3, 120];
    let cases: [(&str, Encoder); 10] = [
        ("|u1", |v| vec![v as u8]),
        ("|i1", |v| vec![v as i8 as u8]),
        ("<u2", |v| (v as u16).to_le_bytes().to_vec()),
        ("<i2", |v| (v as i16).to_le_bytes().to_vec()),
        (">u4", |v| (v as u32).to_be_bytes().to_vec()),
        ("<i4", |v| (v as i32).to_le_bytes().to_vec()),
        ("<u8", |v| v.to_le_bytes().to_vec()),
        (">i8", |v| (v as i64).to_be_bytes().to_vec()),
        ("<f4", |v| (v as f32).to_le_bytes().to_vec()),
        (">f8", |v| (v as f64).to_be_bytes().to_vec()),
    ];
    for (descr, encode) in cases {
        let data: Vec<u8> = values.iter().flat_map(|&v| encode(v)).collect();
        let recording = import(
            &npy(descr, false, &[2, 2], &data),
            "one.npy",
            PressureUnit::Pa,
        )
        .expect(descr);
        assert_eq!(recording.frames_pa, [1.0, 2.0, 3.0, 120.0], "{descr}");
    }
    let negative = import(
        &npy("<i2", false, &[1, 2], &(-5_i16).to_le_bytes().repeat(2)),
        "n.npy",
        PressureUnit::Pa,
    );
    // Sign-extended to -5 (not 65531), then refused: a plate reads no suction.
    let message = negative.expect_err("negative pressure").to_string();
    assert!(
        message.contains("holds -5 Pa") && message.contains(">= 0"),
        "{message}"
    );
}

#[test]
fn shape_and_data_length_are_checked() {
    let data = vec![0_u8; 2 * 3 * 4 * 4];
    assert!(import(
        &npy("<f4", false, &[2, 3, 4], &data),
        "ok.npy",
        PressureUnit::Pa
    )
    .is_ok());
    let short = import(
        &npy("<f4", false, &[2, 3, 4], &data[..data.len() - 1]),
        "s.npy",
        PressureUnit::Pa,
    );
    assert!(
        matches!(short, Err(TrialError::Truncated { .. })),
        "{short:?}"
    );
    let long = import(
        &npy("<f4", false, &[2, 3, 4], &[data.as_slice(), &[0]].concat()),
        "l.npy",
        PressureUnit::Pa,
    );
    assert!(
        matches!(long, Err(TrialError::Malformed { .. })),
        "{long:?}"
    );
    let one_d = import(
        &npy("<f4", false, &[24], &data[..96]),
        "1d.npy",
        PressureUnit::Pa,
    );
    assert!(one_d
        .expect_err("1-D")
        .to_string()
        .contains("is not (frames, rows, cols)"));
    let complex = import(
        &npy("<c8", false, &[1, 1], &[0; 8]),
        "c.npy",
        PressureUnit::Pa,
    );
    assert!(
        matches!(complex, Err(TrialError::UnsupportedDtype { .. })),
        "{complex:?}"
    );
    let missing = import_pressure(
        &npy("<f4", false, &[1, 1], &[0; 4]),
        "m.npy",
        &ImportOptions::default(),
    );
    assert!(
        matches!(missing, Err(TrialError::MissingOption { .. })),
        "{missing:?}"
    );
}

#[test]
fn a_header_claiming_a_billion_frames_is_refused_before_allocating() {
    let error = import(
        &npy("<f4", false, &[1_000_000_000, 64, 48], &[0; 64]),
        "huge.npy",
        PressureUnit::Pa,
    );
    assert!(
        matches!(
            error,
            Err(TrialError::TooLarge {
                frames: 1_000_000_000,
                cells: 3072,
                ..
            })
        ),
        "{error:?}"
    );
}

#[test]
fn nan_in_only_some_frames_is_an_error() {
    let mut data: Vec<u8> = [1.0_f32, 2.0, 3.0, 4.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    data[12..16].copy_from_slice(&f32::NAN.to_le_bytes()); // frame 2, cell 1
    let error = import(
        &npy("<f4", false, &[2, 1, 2], &data),
        "nan.npy",
        PressureUnit::Pa,
    );
    assert!(
        matches!(
            error,
            Err(TrialError::MaskChanged {
                frame: 2,
                cell: 1,
                ..
            })
        ),
        "{error:?}"
    );
}
