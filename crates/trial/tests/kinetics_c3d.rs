//! The c3d.org sample files (shared/data/real/c3d_org_samples, see SOURCES.md): an integer AMASS file with
//! two TYPE-2 plates and a float Qualisys file with two TYPE-3 (Kistler) plates.

use stancelab_trial::kinetics::{read_c3d, C3dTrial, ForcePlate, KineticsError, UNLOADED_BELOW_N};

fn real(name: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/c3d_org_samples/{name}"))
}

fn amass() -> C3dTrial {
    read_c3d(&real("Eb015pi.c3d"), "Eb015pi.c3d").expect("reads")
}

fn qualisys() -> C3dTrial {
    read_c3d(&real("Walking_Hybrid_1_1.c3d"), "Walking_Hybrid_1_1.c3d").expect("reads")
}

/// True when `p` lies inside the quadrilateral `corners` seen from above (a convex polygon: all edge cross
/// products share one sign).
fn inside_from_above(p: [f64; 3], corners: &[[f64; 3]; 4]) -> bool {
    let side =
        |a: [f64; 3], b: [f64; 3]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let s: Vec<f64> = (0..4)
        .map(|k| side(corners[k], corners[(k + 1) % 4]))
        .collect();
    s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0)
}

/// Every sample with more than 50 N vertical has its centre of pressure inside the plate (seen from above)
/// and on its surface (within 2 mm of the corners' mean height); returns how many were checked.
fn check_cop_on_plate(plate: &ForcePlate) -> usize {
    let corners = plate.corners_m.expect("C3D plates have corners");
    let surface_z = corners.iter().map(|c| c[2]).sum::<f64>() / 4.0;
    let mut checked = 0;
    for (f, c) in plate.force_n.iter().zip(&plate.cop_m) {
        if f[2] > 50.0 {
            assert!(
                inside_from_above(*c, &corners),
                "{}: {c:?} outside {corners:?}",
                plate.name
            );
            assert!((c[2] - surface_z).abs() < 2e-3, "{}: {c:?}", plate.name);
            checked += 1;
        } else if f[2] < UNLOADED_BELOW_N {
            assert!(c[0].is_nan());
        }
    }
    checked
}

#[test]
fn amass_integer_file_counts_and_rates() {
    let t = amass();
    assert_eq!(t.markers.marker_count(), 26);
    assert_eq!(t.markers.frame_count(), 450);
    assert_eq!(t.markers.rate_hz, 50.0);
    assert_eq!(&t.markers.names[..3], &["RFT1", "RFT2", "RFT3"]);
    assert_eq!(t.analog.labels.len(), 16);
    assert_eq!(t.analog.rate_hz, 200.0);
    assert_eq!(
        t.analog.sample_count(),
        1800,
        "4 analog samples per 50 Hz frame over 450 frames"
    );
    assert_eq!(t.analog.labels[2], "FZ1");
    assert_eq!(t.analog.units[3], "ntmm");
    // Points with a negative residual word are gaps.
    let gaps = t
        .markers
        .positions_m
        .iter()
        .filter(|p| p[0].is_nan())
        .count();
    assert!(gaps > 0 && gaps < 450 * 26 / 10, "{gaps}");
    assert_eq!(t.force_plates.len(), 2);
    for p in &t.force_plates {
        assert_eq!(p.rate_hz, 200.0);
        assert_eq!(p.len(), 1800);
    }
}

/// Peak of minus an analog channel (the plates' scaled Fz channels read negative under load).
fn raw_peak(t: &C3dTrial, label: &str) -> f64 {
    let k = t
        .analog
        .labels
        .iter()
        .position(|l| l == label)
        .expect("label");
    t.analog
        .channel(k)
        .iter()
        .map(|v| -v)
        .fold(f64::MIN, f64::max)
}

#[test]
fn amass_plates_match_the_reported_peaks_after_their_baseline() {
    let t = amass();
    // SOURCES.md: Fz max 839 / 836 N, without a baseline removed. Tolerance 1 N: 0.5 N rounding, plus the
    // plates' tilt (corner heights differ by 1.5 mm over 0.5 m, 0.003 rad) mixing up to 0.3 N of the
    // horizontal force into the lab vertical that the source's numbers may have used.
    for (plate, label, reported) in [(0, "FZ1", 839.0), (1, "FZ2", 836.0)] {
        let plate = &t.force_plates[plate];
        assert!(
            (raw_peak(&t, label) - reported).abs() < 1.0,
            "{}",
            raw_peak(&t, label)
        );
        // FORCE_PLATFORM:ZERO = 1..10: the mean of frames 1-10 (analog samples 0..40) is the baseline.
        let k = t
            .analog
            .labels
            .iter()
            .position(|l| l == label)
            .expect("label");
        let baseline = -t.analog.channel(k)[..40].iter().sum::<f64>() / 40.0;
        assert!(
            baseline > 15.0 && baseline < 40.0,
            "unloaded plate reads {baseline} N raw"
        );
        let peak = plate.peak_vertical_n();
        assert!(
            (peak + baseline - reported).abs() < 1.0,
            "{peak} + {baseline}"
        );
        // Unloaded (frames 1-10) the corrected plate reads about zero: within the 2.6 N noise seen there.
        for f in &plate.force_n[..40] {
            assert!(f[2].abs() < 5.0, "{f:?}");
        }
    }
}

#[test]
fn amass_centre_of_pressure_stays_on_the_plate_and_under_the_right_foot() {
    let t = amass();
    let right: Vec<usize> = ["RFT1", "RFT2", "RFT3"]
        .iter()
        .map(|n| t.markers.index_of(n).expect("marker"))
        .collect();
    for plate in &t.force_plates {
        assert!(check_cop_on_plate(plate) > 300, "{}", plate.name);
        // Both plates are struck by the right foot: at peak force the centre of pressure is within 12 cm
        // (a foot's half length) of the right foot markers' centroid.
        let (i, _) = plate
            .force_n
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[2].total_cmp(&b.1[2]))
            .expect("samples");
        let frame = ((plate.time_s(i) - t.markers.t0_s) * t.markers.rate_hz).round() as usize;
        let (mut cx, mut cy) = (0.0, 0.0);
        for &m in &right {
            let p = t.markers.position(frame, m).expect("in range");
            cx += p[0] / 3.0;
            cy += p[1] / 3.0;
        }
        let c = plate.cop_m[i];
        let d = ((c[0] - cx).powi(2) + (c[1] - cy).powi(2)).sqrt();
        assert!(d < 0.12, "{}: {d} m", plate.name);
    }
}

#[test]
fn qualisys_float_file_counts_rates_and_gaps() {
    let t = qualisys();
    assert_eq!(t.markers.marker_count(), 25);
    assert_eq!(t.markers.frame_count(), 672);
    assert_eq!(t.markers.rate_hz, 240.0);
    // The header's first frame is 290: time starts at 289 / 240 s.
    assert!((t.markers.t0_s - 289.0 / 240.0).abs() < 1e-12);
    let feet = t.markers.foot_markers();
    assert_eq!(feet.right.heel, t.markers.index_of("R_HEEL"));
    assert_eq!(
        feet.right.first_metatarsal_head,
        t.markers.index_of("R_MT_1")
    );
    assert_eq!(
        feet.left.fifth_metatarsal_head,
        t.markers.index_of("L_MT_5")
    );
    assert!(feet.left.heel.is_some());
    // Qualisys writes gaps as (0, 0, 0) with the fourth word 65535.0 (0xFFFF = -1): all must be NaN.
    assert!(t
        .markers
        .positions_m
        .iter()
        .all(|p| p[0].is_nan() || p != &[0.0; 3]));
    let gaps = t
        .markers
        .positions_m
        .iter()
        .filter(|p| p[0].is_nan())
        .count();
    assert_eq!(gaps, 3902);
    assert_eq!(t.analog.rate_hz, 240.0);
    assert_eq!(t.analog.sample_count(), 672);
}

#[test]
fn qualisys_type3_plates_match_the_reported_peaks_and_cop_sits_under_the_stance_foot() {
    let t = qualisys();
    assert_eq!(t.force_plates.len(), 2);
    // SOURCES.md: Fz max 1029 / 976 N (rounded, hence 0.5 N).
    let peaks: Vec<f64> = t
        .force_plates
        .iter()
        .map(ForcePlate::peak_vertical_n)
        .collect();
    assert!((peaks[0] - 1029.0).abs() < 0.5, "{peaks:?}");
    assert!((peaks[1] - 976.0).abs() < 0.5, "{peaks:?}");
    let feet = t.markers.foot_markers();
    let centroid = |f: stancelab_trial::kinetics::FootMarkers, frame: usize| {
        let ids = [f.heel, f.first_metatarsal_head, f.fifth_metatarsal_head];
        let mut c = [0.0; 2];
        for id in ids {
            let p = t
                .markers
                .position(frame, id.expect("marker"))
                .expect("in range");
            c[0] += p[0] / 3.0;
            c[1] += p[1] / 3.0;
        }
        c
    };
    for plate in &t.force_plates {
        assert!(check_cop_on_plate(plate) > 100, "{}", plate.name);
        let (i, _) = plate
            .force_n
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[2].total_cmp(&b.1[2]))
            .expect("samples");
        let frame = ((plate.time_s(i) - t.markers.t0_s) * t.markers.rate_hz).round() as usize;
        let c = plate.cop_m[i];
        let d = |q: [f64; 2]| ((c[0] - q[0]).powi(2) + (c[1] - q[1]).powi(2)).sqrt();
        let (near, far) = {
            let (l, r) = (
                d(centroid(feet.left, frame)),
                d(centroid(feet.right, frame)),
            );
            (l.min(r), l.max(r))
        };
        // Under the stance foot (within 12 cm, half a foot length, of heel/MT1/MT5's centroid), and the
        // swing foot is far away (more than 40 cm): a mirrored or rotated CoP would fail one of these.
        assert!(near < 0.12 && far > 0.4, "{}: {near} / {far} m", plate.name);
    }
}

#[test]
fn a_header_claiming_more_frames_than_the_file_holds_is_an_error() {
    let mut bytes = real("Eb015pi.c3d");
    // Header word 5 (bytes 8-9): last frame, set to 65535.
    bytes[8] = 0xFF;
    bytes[9] = 0xFF;
    match read_c3d(&bytes, "big.c3d") {
        Err(KineticsError::Truncated { detail, .. }) => {
            assert!(detail.contains("65535 frames"), "{detail}")
        }
        other => panic!("expected Truncated, got {other:?}"),
    }
}

#[test]
fn not_a_c3d_file_is_an_error() {
    let err = read_c3d(&[0u8; 600], "x.c3d").expect_err("zeros");
    assert!(err.to_string().contains("not a C3D file"), "{err}");
    assert!(matches!(
        read_c3d(b"short", "x.c3d"),
        Err(KineticsError::Truncated { .. })
    ));
}

#[test]
fn a_float_c3d_whose_plate_channels_hold_nan_is_refused() {
    let mut bytes = real("Walking_Hybrid_1_1.c3d");
    // Header words (1-based, little-endian u16): 2 = points, 3 = analog words per frame,
    // 9 = first 512-byte block of the data. A float frame is 4 words per point, then the analog.
    let word = |k: usize| usize::from(u16::from_le_bytes([bytes[2 * k - 2], bytes[2 * k - 1]]));
    let (points, analog_words, data_block) = (word(2), word(3), word(9));
    let first_analog = (data_block - 1) * 512 + points * 16;
    for value in bytes[first_analog..first_analog + 4 * analog_words].chunks_exact_mut(4) {
        value.copy_from_slice(&f32::NAN.to_le_bytes());
    }
    match read_c3d(&bytes, "nan.c3d") {
        Err(KineticsError::BadC3d {
            location, detail, ..
        }) => {
            assert_eq!(location, "analog sample 1 of plate 1");
            assert!(detail.contains("not finite"), "{detail}");
        }
        other => panic!("expected BadC3d, got {other:?}"),
    }
}
