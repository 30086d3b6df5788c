//! A results document built from a simulated synthetic stance holds the simulation's numbers
//! in the documented layout and reads back.

mod fixture;

use fixture::{fixture, FRAMES};
use glam::{DQuat, DVec3};
use stancelab_results::{build_document, read_document, ReadError, ResultsError, FORMAT, VERSION};

#[test]
fn element_pressures_are_the_simulations_and_carry_its_vertical_force() {
    let fx = fixture();
    let doc = build_document(&fx.input(1000)).expect("document");
    let series = fx.result.elements.as_ref().expect("elements");
    // Stance samples 2..22 of the 24 frames at the same clock: 20 simulation frames inside.
    assert_eq!(doc.simulation.times_s.len(), FRAMES - 4);
    let mut loaded_frames = 0;
    for (i, &t) in doc.simulation.times_s.iter().enumerate() {
        let k = fx
            .result
            .t_s
            .iter()
            .position(|&x| x == t)
            .expect("an exported time is a simulated one");
        let exact = series.pressure_frame(k).expect("frame");
        let exported = &doc.simulation.pressure_pa[i];
        for (e, (&a, &b)) in exported.iter().zip(exact).enumerate() {
            // Rounded to whole pascals.
            assert!((a - b).abs() <= 0.5, "frame {i} element {e}: {a} vs {b}");
        }
        // Pressure x area summed is the vertical force: rounding adds at most 0.5 Pa per
        // element over the sole's ~0.03 m2, i.e. < 0.02 N, plus float rounding.
        let fz: f64 = exported
            .iter()
            .zip(&doc.sole.triangle_area_m2)
            .map(|(p, a)| p * a)
            .sum();
        let expected = doc.simulation.simulated.force_n[i][2];
        assert!(
            (fz - expected).abs() < 0.02 + 1e-9 * expected,
            "frame {i}: {fz} vs {expected}"
        );
        if expected > 1.0 {
            loaded_frames += 1;
        }
    }
    assert!(loaded_frames > 10, "the walking stance loads the sole");
}

#[test]
fn toes_pose_turns_shared_boundary_vertices_about_the_mtp_hinge() {
    let fx = fixture();
    let doc = build_document(&fx.input(1000)).expect("document");
    let sole = &doc.sole;
    let pos = |k: usize| {
        DVec3::new(
            sole.positions_m[3 * k],
            sole.positions_m[3 * k + 1],
            sole.positions_m[3 * k + 2],
        )
    };
    // Pairs of vertices (foot copy, toes copy) at the same foot-frame point.
    let mut pairs = Vec::new();
    for a in 0..sole.vertex_segment.len() {
        if sole.vertex_segment[a] != 0 {
            continue;
        }
        for b in 0..sole.vertex_segment.len() {
            if sole.vertex_segment[b] == 1 && pos(a) == pos(b) {
                pairs.push((a, b));
            }
        }
    }
    assert!(!pairs.is_empty());
    let poses = &doc.simulation.poses;
    let max_mtp = doc
        .simulation
        .mtp_angle_rad
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(
        max_mtp > 0.1,
        "the stance dorsiflexes the toes ({max_mtp} rad)"
    );
    let axis = fx.sole.mtp_axis_direction.normalize();
    let axis_point = fx.sole.mtp_axis_point;
    for i in 0..doc.simulation.times_s.len() {
        let lab = |track: &stancelab_results::SegmentTrack, p: DVec3| {
            let [w, x, y, z] = track.quaternion_wxyz[i];
            DQuat::from_xyzw(x, y, z, w) * p + DVec3::from_array(track.position_m[i])
        };
        let angle = doc.simulation.mtp_angle_rad[i];
        for &(a, b) in &pairs {
            let gap = (lab(&poses.foot, pos(a)) - lab(&poses.toes, pos(b))).length();
            // The toes pose is the foot pose turned about the MTP hinge: a point at distance r
            // from the axis moves by the chord 2 r sin(angle / 2); 1e-9 m is float rounding.
            let v = pos(a) - axis_point;
            let r = (v - axis * v.dot(axis)).length();
            let chord = 2.0 * r * libm::sin(0.5 * angle).abs();
            assert!(
                (gap - chord).abs() < 1e-9,
                "frame {i}: vertices {a}/{b} {gap} m apart, chord {chord}"
            );
        }
    }
}

#[test]
fn frames_are_thinned_evenly_keeping_the_first_and_last() {
    let fx = fixture();
    let all = build_document(&fx.input(1000))
        .expect("document")
        .simulation
        .times_s;
    let thin = build_document(&fx.input(5))
        .expect("document")
        .simulation
        .times_s;
    assert_eq!(thin.len(), 5);
    assert_eq!(thin.first(), all.first());
    assert_eq!(thin.last(), all.last());
    assert!(thin.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn maps_are_the_stance_frames_and_instants_point_into_them() {
    let fx = fixture();
    let doc = build_document(&fx.input(1000)).expect("document");
    let maps = &doc.maps;
    assert_eq!(maps.times_s.len(), FRAMES - 4);
    assert_eq!(maps.measured_pa[0].len(), 40 * 70);
    let f = 9; // measured sample 11
    let expected = fx.measured.frame(11).expect("frame");
    assert!(maps.measured_pa[f]
        .iter()
        .zip(expected)
        .all(|(a, b)| (a - b).abs() <= 0.5));
    let ms = doc.instants.iter().find(|i| i.name == "MS").expect("MS");
    assert_eq!(ms.map_frame, 9);
    assert_eq!(ms.t_s, fx.measured.time_s(11));
    // The simulation shares the measured clock here, so the nearest frame is the same time.
    assert!((doc.simulation.times_s[ms.simulation_frame] - ms.t_s).abs() < 1e-12);
}

#[test]
fn a_document_reads_back_equal() {
    let fx = fixture();
    let doc = build_document(&fx.input(6)).expect("document");
    let json = serde_json::to_string(&doc).expect("json");
    assert_eq!(read_document(&json).expect("reads"), doc);
    assert!(json.starts_with(&format!("{{\"format\":\"{FORMAT}\",\"version\":{VERSION}")));
}

#[test]
fn another_version_a_missing_field_or_a_short_array_is_refused_by_name() {
    let fx = fixture();
    let doc = build_document(&fx.input(6)).expect("document");
    let mut value = serde_json::to_value(&doc).expect("json");
    value["version"] = serde_json::json!(2);
    assert_eq!(
        read_document(&value.to_string()),
        Err(ReadError::Version { found: 2 })
    );

    let mut value = serde_json::to_value(&doc).expect("json");
    value.as_object_mut().expect("object").remove("sole");
    let err = read_document(&value.to_string())
        .expect_err("no sole")
        .to_string();
    assert!(err.contains("missing field `sole`"), "{err}");

    let mut value = serde_json::to_value(&doc).expect("json");
    value["simulation"]["pressure_pa"][3]
        .as_array_mut()
        .expect("array")
        .pop();
    let err = read_document(&value.to_string())
        .expect_err("short")
        .to_string();
    assert!(err.contains("simulation.pressure_pa[3]"), "{err}");
}

#[test]
fn a_simulation_without_element_series_or_maps_on_another_grid_is_refused() {
    let mut fx = fixture();
    let mut other = fx.simulated.clone();
    other.cols -= 1;
    fx.simulated = other;
    assert!(matches!(
        build_document(&fx.input(6)),
        Err(ResultsError::Grid { .. })
    ));
    let mut fx = fixture();
    fx.result.elements = None;
    assert_eq!(
        build_document(&fx.input(6)),
        Err(ResultsError::NoElementSeries)
    );
}
