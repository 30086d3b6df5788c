//! OpenSim gait2354 subject01 files (shared/data/real/opensim_gait, see SOURCES.md): ground reaction `.mot`,
//! inverse-kinematics `.mot`, marker `.trc` and the ExternalLoads `.xml`.

use stancelab_trial::kinetics::{
    grf_force_plates, read_external_loads, read_mot, read_trc, ForcePlate, KineticsError, Markers,
};

fn real(name: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/opensim_gait/gait2354_subject01/{name}"))
}

fn plates() -> Vec<ForcePlate> {
    let table = read_mot(&real("subject01_walk1_grf.mot"), "grf.mot").expect("grf .mot reads");
    grf_force_plates(&table, "grf.mot").expect("two plates")
}

#[test]
fn grf_mot_has_two_plates_at_600_hz_with_the_reported_peaks() {
    let plates = plates();
    assert_eq!(plates.len(), 2);
    assert_eq!(plates[0].name, "ground_force");
    assert_eq!(plates[1].name, "1_ground_force");
    for p in &plates {
        assert_eq!(p.len(), 1501, "nRows=1501");
        // 1500 intervals over 0..2.5 s: 600 Hz; the 4-decimal times end exactly at 2.5.
        assert!((p.rate_hz - 600.0).abs() < 1e-6, "{}", p.rate_hz);
        assert_eq!(p.t0_s, 0.0);
        assert!(p.corners_m.is_none());
    }
    // SOURCES.md: peak vertical 805 / 811 N (rounded to the newton, hence 0.5 N).
    assert!(
        (plates[0].peak_vertical_n() - 805.0).abs() < 0.5,
        "{}",
        plates[0].peak_vertical_n()
    );
    assert!(
        (plates[1].peak_vertical_n() - 811.0).abs() < 0.5,
        "{}",
        plates[1].peak_vertical_n()
    );
}

#[test]
fn grf_mot_maps_y_up_to_z_up_and_blanks_unloaded_samples() {
    let table = read_mot(&real("subject01_walk1_grf.mot"), "grf.mot").expect("reads");
    let vy = table.column("ground_force_vy").expect("column");
    let vz = table.column("ground_force_vz").expect("column");
    let pz = table.column("ground_force_pz").expect("column");
    let ty = table.column("ground_torque_y").expect("column");
    for (i, p) in plates()
        .iter()
        .take(1)
        .flat_map(|p| p.force_n.iter().enumerate())
    {
        // OpenSim (x, y, z) -> lab (x, -z, y): vertical is the file's y, lab y is minus the file's z.
        assert_eq!(p[2], vy[i]);
        assert_eq!(p[1], -vz[i]);
    }
    let p = &plates()[0];
    let mut loaded = 0;
    for i in 0..p.len() {
        if p.is_loaded(i) {
            loaded += 1;
            assert_eq!(p.cop_m[i][1], -pz[i]);
            assert_eq!(
                p.free_moment_nm[i], ty[i],
                "free moment is the vertical torque"
            );
            // The plate surface is at file y = -0.0075 m, so lab z = -0.0075 m.
            assert!((p.cop_m[i][2] + 0.0075).abs() < 1e-12);
        } else {
            assert!(p.cop_m[i].iter().all(|c| c.is_nan()) && p.free_moment_nm[i].is_nan());
        }
    }
    assert!(
        loaded > 900 && loaded < 1000,
        "about 1.6 s of 2.5 s loaded: {loaded}"
    );
}

/// Horizontal distance from `p` to the segment `a`-`b`.
fn distance_to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    ((a[0] + t * dx - p[0]).powi(2) + (a[1] + t * dy - p[1]).powi(2)).sqrt()
}

#[test]
fn each_plate_pushes_on_the_foot_the_external_loads_file_names() {
    let loads = read_external_loads(&real("subject01_walk1_grf.xml"), "grf.xml").expect("xml");
    assert_eq!(loads.len(), 2);
    let markers = read_trc(&real("subject01_walk1.trc"), "walk1.trc").expect("trc");
    let feet = markers.foot_markers();
    for plate in plates() {
        let load = loads
            .iter()
            .find(|l| l.plate_name() == plate.name)
            .expect("a load per plate");
        let (own, other) = if load.is_right() {
            (feet.right, feet.left)
        } else {
            assert!(load.is_left());
            (feet.left, feet.right)
        };
        let segment = |f: stancelab_trial::kinetics::FootMarkers, frame: usize| {
            let heel = markers
                .position(frame, f.heel.expect("heel"))
                .expect("in range");
            let toe = markers
                .position(frame, f.toe.expect("toe"))
                .expect("in range");
            (heel, toe)
        };
        let mut checked = 0;
        for i in (0..plate.len()).step_by(10) {
            let frame = ((plate.time_s(i) - markers.t0_s) * markers.rate_hz).round() as usize;
            if plate.force_n[i][2] < 200.0 || frame >= markers.frame_count() {
                continue;
            }
            let (h, t) = segment(own, frame);
            let (oh, ot) = segment(other, frame);
            // Heel and toe-tip markers sit on the foot's midline; a centre of pressure under the sole lies
            // within 5 cm of that line (measured: at most 3.3 cm), and nearer to it than to the other foot's
            // (this is treadmill walking, so the feet pass each other about 15 cm apart).
            let own = distance_to_segment(plate.cop_m[i], h, t);
            let other = distance_to_segment(plate.cop_m[i], oh, ot);
            assert!(
                own < 0.05 && own < other,
                "{} sample {i}: {own} / {other} m",
                plate.name
            );
            checked += 1;
        }
        assert!(checked > 20, "{}: {checked} samples checked", plate.name);
    }
}

#[test]
fn ik_mot_keeps_degrees_and_converts_on_request() {
    let ik = read_mot(&real("subject01_walk1_ik.COMPUTED.mot"), "ik.mot").expect("reads");
    assert_eq!(ik.title, "Coordinates");
    assert!(ik.in_degrees);
    assert_eq!(ik.time_s.len(), 73);
    assert_eq!(ik.names.len(), 23);
    assert_eq!(ik.time_s[0], 0.4);
    let ankle = ik.column("ankle_angle_r").expect("ankle");
    assert_eq!(ankle[0], 2.56726654, "first value as written");
    let rad = ik.angle_rad("ankle_angle_r").expect("ankle");
    assert!((rad[0] - 2.56726654_f64.to_radians()).abs() < 1e-15);
    assert!(ik.column("mtp_angle_r").is_some() && ik.column("subtalar_angle_l").is_some());
    assert!(ik.column("no_such").is_none());
}

fn check_trc(markers: &Markers, count: usize, frames: usize) {
    assert_eq!(markers.marker_count(), count);
    assert_eq!(markers.frame_count(), frames);
    assert_eq!(markers.rate_hz, 60.0);
    assert_eq!(markers.positions_m.len(), count * frames);
    let feet = markers.foot_markers();
    for f in [feet.left, feet.right] {
        assert!(f.heel.is_some() && f.toe.is_some() && f.midfoot_superior.is_some());
        assert!(f.midfoot_lateral.is_some());
    }
    // z is up and in metres: heel markers never go below the floor or above 0.5 m, and at their lowest
    // (in stance) sit 3-12 cm above it (the marker's offset from the skin over the calcaneus).
    for heel in [feet.left.heel, feet.right.heel].into_iter().flatten() {
        let z: Vec<f64> = markers.trajectory(heel).iter().map(|p| p[2]).collect();
        assert!(z.iter().all(|&z| z > 0.0 && z < 0.5), "{z:?}");
        let lowest = z.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(lowest > 0.03 && lowest < 0.12, "{lowest}");
    }
}

#[test]
fn walk_trc_has_41_markers_at_60_hz_converted_from_mm() {
    let m = read_trc(&real("subject01_walk1.trc"), "walk1.trc").expect("reads");
    check_trc(&m, 41, 151);
    assert_eq!(m.names[0], "R.ASIS");
    assert_eq!(m.names[15], "R.Heel");
    // Frame 1, R.ASIS: 617.247620 1055.275020 170.781980 mm, y up -> (x, -z, y) m.
    let asis = m.position(0, 0).expect("in range");
    assert!((asis[0] - 0.61724762).abs() < 1e-12);
    assert!((asis[1] + 0.17078198).abs() < 1e-12);
    assert!((asis[2] - 1.05527502).abs() < 1e-12);
}

#[test]
fn static_trc_reads() {
    let m = read_trc(&real("subject01_static.trc"), "static.trc").expect("reads");
    check_trc(&m, 49, 300);
}

#[test]
fn a_cut_short_mot_is_an_error_naming_nrows() {
    let bytes = real("subject01_walk1_grf.mot");
    let text = String::from_utf8(bytes).expect("utf8");
    let cut: String = text.lines().take(500).map(|l| format!("{l}\n")).collect();
    match read_mot(cut.as_bytes(), "grf.mot") {
        Err(KineticsError::Truncated { detail, .. }) => assert!(detail.contains("nRows=1501")),
        other => panic!("expected Truncated, got {other:?}"),
    }
    let no_header = text.replace("endheader", "header");
    assert!(matches!(
        read_mot(no_header.as_bytes(), "x"),
        Err(KineticsError::Missing { .. })
    ));
}

#[test]
fn a_trc_row_with_a_bad_number_names_its_line() {
    let text = String::from_utf8(real("subject01_walk1.trc")).expect("utf8");
    let bad = text.replacen("617.247620", "61x.2", 1);
    let err = read_trc(bad.as_bytes(), "walk1.trc").expect_err("bad number");
    assert!(err.to_string().contains("line 7"), "{err}");
    assert!(err.to_string().contains("R.ASIS"), "{err}");
}

#[test]
fn a_trc_header_claiming_a_billion_frames_is_an_error_not_an_allocation() {
    let text = String::from_utf8(real("subject01_walk1.trc")).expect("utf8");
    // Line 3 holds DataRate CameraRate NumFrames ...: `60.00\t60.00\t       151\t41\tmm...`.
    let huge = text.replacen("       151\t41", "1000000000\t41", 1);
    assert_ne!(huge, text, "the header value was replaced");
    match read_trc(huge.as_bytes(), "walk1.trc") {
        Err(KineticsError::Truncated { detail, .. }) => {
            assert!(
                detail.contains("1000000000") && detail.contains("151 rows"),
                "{detail}"
            )
        }
        other => panic!("expected Truncated, got {other:?}"),
    }
}

#[test]
fn a_trc_coordinate_beyond_the_range_of_numbers_is_refused() {
    let text = String::from_utf8(real("subject01_walk1.trc")).expect("utf8");
    // 617e247620 mm parses as infinity: an exponent typed over a digit, not a position.
    let bad = text.replacen("617.247620", "617e247620", 1);
    let err = read_trc(bad.as_bytes(), "walk1.trc").expect_err("infinite");
    assert_eq!(
        err.to_string(),
        "walk1.trc, line 7: `617e247620` is infinite (X of marker `R.ASIS`)"
    );
}

#[test]
fn a_ground_reaction_row_without_a_force_is_refused() {
    let text = String::from_utf8(real("subject01_walk1_grf.mot")).expect("utf8");
    // The first row's ground_force_vy (745.466 N vertical, y up) written as NaN.
    let bad = text.replacen("745.4661142", "NaN", 1);
    let table = read_mot(bad.as_bytes(), "grf.mot").expect("NaN is a number to the table");
    match grf_force_plates(&table, "grf.mot") {
        Err(KineticsError::Missing { what, .. }) => {
            assert_eq!(what, "the force of `ground_force` at sample 1 (t = 0 s)")
        }
        other => panic!("expected Missing, got {other:?}"),
    }
}
