//! Bad input ends in a typed error that says what to fix, never a panic or a silent zero.

use glam::DVec3;
use stancelab_ankle::{
    default_stance, parse_curve_csv, AnkleConfig, AnkleError, AnkleModel, ParametricAnkle,
    StancePoint,
};

fn model() -> AnkleModel {
    AnkleModel::new(ParametricAnkle::default().build().expect("valid")).expect("valid")
}

#[test]
fn tibia_far_from_the_talus_is_no_overlap() {
    let mut g = ParametricAnkle::default().build().expect("valid");
    for p in &mut g.tibia.positions {
        p.x += 1.0;
    }
    let m = AnkleModel::new(g).expect("meshes are valid");
    let e = m
        .simulate(&default_stance(3), &AnkleConfig::default())
        .unwrap_err();
    assert_eq!(e, AnkleError::NoOverlap { point: 0 });
    assert!(e.to_string().contains("do not overlap"));
}

#[test]
fn threshold_below_the_thinnest_cartilage_leaves_no_springs() {
    let config = AnkleConfig {
        threshold_m: 0.001,
        ..AnkleConfig::default()
    };
    let e = model().simulate(&default_stance(3), &config).unwrap_err();
    match e {
        // Thinnest gap: 2.1 mm at the apex (minus nothing at rest).
        AnkleError::NoSprings {
            point: 0,
            shortest_mm,
            ..
        } => assert!((shortest_mm - 2.1).abs() < 0.01, "{shortest_mm}"),
        other => panic!("{other}"),
    }
}

#[test]
fn load_pulling_the_talus_down_is_refused() {
    let pull = StancePoint {
        stance_percent: 0.0,
        angle_rad: 0.0,
        force_n: DVec3::new(0.0, 0.0, -800.0),
    };
    let e = model()
        .simulate(&[pull], &AnkleConfig::default())
        .unwrap_err();
    assert!(
        matches!(e, AnkleError::JointDistracted { point: 0, .. }),
        "{e}"
    );
    // Without ligaments nothing holds the talus at all: still the same typed error.
    let mut g = ParametricAnkle::default().build().expect("valid");
    g.ligaments.clear();
    let e = AnkleModel::new(g)
        .expect("valid")
        .simulate(&[pull], &AnkleConfig::default())
        .unwrap_err();
    assert!(
        matches!(e, AnkleError::JointDistracted { point: 0, .. }),
        "{e}"
    );
}

#[test]
fn non_finite_and_out_of_range_settings_are_refused() {
    let m = model();
    for threshold_m in [f64::NAN, -1.0, 0.0, 1.0] {
        let config = AnkleConfig {
            threshold_m,
            ..AnkleConfig::default()
        };
        assert!(matches!(
            m.simulate(&default_stance(2), &config),
            Err(AnkleError::InvalidParameter { .. })
        ));
    }
    let bad = StancePoint {
        stance_percent: 0.0,
        angle_rad: f64::INFINITY,
        force_n: DVec3::Z,
    };
    assert!(matches!(
        m.simulate(&[bad], &AnkleConfig::default()),
        Err(AnkleError::InvalidParameter { .. })
    ));
    let shape = ParametricAnkle {
        arc_cells: 0,
        ..ParametricAnkle::default()
    };
    assert!(shape.build().is_err());
    assert!(parse_curve_csv(b"", "empty.csv").is_err());
    assert!(parse_curve_csv(&[0xff, 0xfe, 0x00], "binary.csv").is_err());
}
