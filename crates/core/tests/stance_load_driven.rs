//! Load-driven stance on the parametric sole: the solver must reproduce the measured vertical
//! force and centre of pressure, recover known kinematics, and stay continuous.

use glam::{DQuat, DVec2, DVec3};
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::{ContactElements, Segment, Side, SoleMesh, SoleParams};
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw, RegionalModuli,
};
use stancelab_core::solve::{
    simulate_load_driven, simulate_pose_driven, LoadDrivenOptions, LoadFrame, PerElement,
    StanceFrame, TiltPivot,
};
use stancelab_core::Pose;

fn sole(side: Side) -> SoleMesh {
    SoleMesh::generate(&SoleParams::new(side, 0.27, 0.10)).unwrap()
}

fn dem(elements: &ContactElements, c: f64) -> ContactModel {
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m: 4e7,
        dissipation_s_per_m: c,
    });
    ContactModel::new(law, Friction::None, elements, &ElementProperties::default()).unwrap()
}

#[test]
fn walking_stance_tracks_measured_force_and_cop() {
    let sole = sole(Side::Right);
    let elements = ContactElements::from_sole(&sole).unwrap();
    let hinge = sole.hinge();
    let stance = WalkingStance::default();
    let frames = stance.load_frames(&sole);
    for c in [0.0, 0.5] {
        let model = dem(&elements, c);
        let result = simulate_load_driven(
            &model,
            &elements,
            Some(&hinge),
            &frames,
            &LoadDrivenOptions::default(),
            PerElement::Drop,
        )
        .unwrap();
        let mut worst_force = 0.0f64;
        let mut worst_cop = 0.0f64;
        for (f, s) in frames.iter().zip(&result.frames) {
            // Force to 1e-6 of the load (the solver's tolerance) above the low-load limit,
            // where the centre of pressure is also matched to 1e-6 m.
            if f.vertical_force_n >= LoadDrivenOptions::default().low_load_n {
                worst_force =
                    worst_force.max((s.force_n.z - f.vertical_force_n).abs() / f.vertical_force_n);
                let cop = s.cop_m.unwrap().truncate();
                worst_cop = worst_cop.max((cop - f.cop_m).length());
            } else if f.vertical_force_n > 0.0 {
                assert!((s.force_n.z - f.vertical_force_n).abs() < 1e-6 * 20.0);
            } else {
                assert_eq!(s.force_n.z, 0.0);
            }
        }
        assert!(
            worst_force < 1e-5,
            "c={c}: worst relative force error {worst_force}"
        );
        assert!(worst_cop < 1e-5, "c={c}: worst cop error {worst_cop} m");
        // Continuity: the solved foot moves smoothly (no frame-to-frame jumps over 5 mm).
        for w in result.kinematics.windows(2) {
            let jump = (w[1].foot.position_m - w[0].foot.position_m).length();
            assert!(jump < 5e-3, "jump of {jump} m at t = {}", w[1].t_s);
        }
    }
}

#[test]
fn load_driven_recovers_pose_driven_kinematics() {
    // Truth: a pose-driven stance on the sole. Its force and centre of pressure are then given
    // to the load-driven solver with the orientation perturbed; it must find the truth's
    // height, pitch and roll again (the three are determined by force and CoP).
    let sole = sole(Side::Left);
    let elements = ContactElements::from_sole(&sole).unwrap();
    let k = RegionalModuli::default()
        .element_stiffness(&sole.region, &sole.tissue_thickness_m)
        .unwrap();
    let props = ElementProperties {
        stiffness_pa_per_m: Some(k),
        ..ElementProperties::default()
    };
    // The per-element stiffness replaces the law's uniform k.
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m: 1e7,
        dissipation_s_per_m: 0.0,
    });
    let model = ContactModel::new(law, Friction::None, &elements, &props).unwrap();
    let truth: Vec<StanceFrame> = (0..40)
        .map(|i| {
            let s = i as f64 / 39.0;
            let pitch = 0.012 * (s - 0.5);
            let roll = 0.01 * (2.0 * s - 1.0);
            StanceFrame {
                t_s: 0.01 * i as f64,
                foot: Pose::at_rest(
                    DVec3::new(0.0, 0.0, -0.003 - 0.002 * s),
                    // Pitch about the lab y axis after roll about x: the solver's tilt family
                    // with the heading kept (composing the other way round adds a yaw of
                    // roll x pitch, which a heading-preserving solve cannot reach).
                    DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll),
                ),
                ..StanceFrame::default()
            }
        })
        .collect();
    let measured = simulate_pose_driven(&model, &elements, None, &truth, PerElement::Drop).unwrap();
    let frames: Vec<LoadFrame> = truth
        .iter()
        .zip(&measured.frames)
        .map(|(t, m)| LoadFrame {
            t_s: t.t_s,
            vertical_force_n: m.force_n.z,
            cop_m: m.cop_m.map_or(DVec2::ZERO, |c| c.truncate()),
            start: Pose::at_rest(
                DVec3::new(t.foot.position_m.x, t.foot.position_m.y, 0.05),
                DQuat::IDENTITY,
            ),
            mtp_angle_rad: None,
        })
        .collect();
    let least = measured
        .frames
        .iter()
        .map(|m| m.force_n.z)
        .fold(f64::INFINITY, f64::min);
    assert!(least > 200.0, "least load {least} N");
    // The markers give the truth's horizontal position exactly: turning about the foot origin
    // keeps it (the centre-of-pressure pivot would move the origin by the tilt correction
    // times its height, 1e-3 rad off here).
    let options = LoadDrivenOptions {
        tilt_pivot: TiltPivot::FootOrigin,
        ..LoadDrivenOptions::default()
    };
    let solved =
        simulate_load_driven(&model, &elements, None, &frames, &options, PerElement::Drop).unwrap();
    for (f, s) in frames.iter().zip(&solved.frames) {
        let cop = s.cop_m.unwrap().truncate();
        assert!(
            (s.force_n.z - f.vertical_force_n).abs() < 1e-5 * f.vertical_force_n,
            "force {} vs {}",
            s.force_n.z,
            f.vertical_force_n
        );
        assert!((cop - f.cop_m).length() < 1e-5, "cop {cop} vs {}", f.cop_m);
    }
    for (t, s) in truth.iter().zip(&solved.kinematics) {
        // Orientation to 1e-5 rad and the heel height to 1e-6 m: the solver's force and CoP
        // tolerances (1e-6) map to these through the contact stiffness.
        let angle = t.foot.orientation.angle_between(s.foot.orientation);
        assert!(angle < 1e-5, "t={}: orientation off by {angle} rad", t.t_s);
        let dz = (t.foot.position_m.z - s.foot.position_m.z).abs();
        assert!(dz < 1e-6, "t={}: height off by {dz} m", t.t_s);
    }
}

#[test]
fn zero_and_tiny_loads_are_handled_without_jumps() {
    let sole = sole(Side::Right);
    let elements = ContactElements::from_sole(&sole).unwrap();
    let model = dem(&elements, 0.3);
    let start = Pose::at_rest(DVec3::new(0.0, 0.0, 0.02), DQuat::IDENTITY);
    let loads = [0.0, 0.0, 0.5, 3.0, 15.0, 60.0, 200.0, 60.0, 2.0, 0.0];
    let frames: Vec<LoadFrame> = loads
        .iter()
        .enumerate()
        .map(|(i, &f)| LoadFrame {
            t_s: 0.01 * i as f64,
            vertical_force_n: f,
            cop_m: DVec2::new(0.06, 0.0),
            start,
            mtp_angle_rad: None,
        })
        .collect();
    let r = simulate_load_driven(
        &model,
        &elements,
        None,
        &frames,
        &LoadDrivenOptions::default(),
        PerElement::Keep,
    )
    .unwrap();
    for (f, s) in frames.iter().zip(&r.frames) {
        assert!((s.force_n.z - f.vertical_force_n).abs() < 1e-4 * f.vertical_force_n.max(1.0));
    }
    for w in r.kinematics.windows(2) {
        assert!((w[1].foot.position_m - w[0].foot.position_m).length() < 5e-3);
    }
    // Negative and non-finite loads are errors naming the frame.
    let mut bad = frames.clone();
    bad[4].vertical_force_n = -3.0;
    assert!(simulate_load_driven(
        &model,
        &elements,
        None,
        &bad,
        &LoadDrivenOptions::default(),
        PerElement::Drop
    )
    .is_err());
    bad[4].vertical_force_n = f64::NAN;
    let err = simulate_load_driven(
        &model,
        &elements,
        None,
        &bad,
        &LoadDrivenOptions::default(),
        PerElement::Drop,
    )
    .unwrap_err();
    assert!(err.to_string().contains("frame 4"), "{err}");
}

#[test]
fn left_and_right_feet_give_mirrored_loads() {
    // The left sole is the right one mirrored in y; the same stance mirrored must give the same
    // vertical force and a mirrored centre of pressure (to 1e-9).
    let (right, left) = (sole(Side::Right), sole(Side::Left));
    let er = ContactElements::from_sole(&right).unwrap();
    let el = ContactElements::from_sole(&left).unwrap();
    let (mr, ml) = (dem(&er, 0.2), dem(&el, 0.2));
    let frame = |roll: f64, vy: f64| StanceFrame {
        t_s: 0.0,
        foot: Pose {
            position_m: DVec3::new(0.0, 0.0, -0.003),
            orientation: DQuat::from_rotation_x(roll) * DQuat::from_rotation_y(-0.02),
            linear_velocity_m_s: DVec3::new(0.1, vy, -0.05),
            angular_velocity_rad_s: DVec3::new(0.0, 0.3, 0.0),
        },
        mtp_angle_rad: 0.2,
        mtp_rate_rad_s: 1.0,
    };
    let a = simulate_pose_driven(
        &mr,
        &er,
        Some(&right.hinge()),
        &[frame(0.04, 0.02)],
        PerElement::Drop,
    )
    .unwrap();
    let b = simulate_pose_driven(
        &ml,
        &el,
        Some(&left.hinge()),
        &[frame(-0.04, -0.02)],
        PerElement::Drop,
    )
    .unwrap();
    let (sa, sb) = (a.frames[0], b.frames[0]);
    assert!(sa.force_n.z > 100.0);
    assert!((sa.force_n.z - sb.force_n.z).abs() < 1e-9 * sa.force_n.z);
    let (ca, cb) = (sa.cop_m.unwrap(), sb.cop_m.unwrap());
    assert!((ca.x - cb.x).abs() < 1e-9 && (ca.y + cb.y).abs() < 1e-9);
    assert!((sa.contact_area_m2 - sb.contact_area_m2).abs() < 1e-12);
}

/// A centre of pressure the foot cannot reach (measured 3 cm beyond the toe tip of a flat foot
/// carrying 300 N): the vertical force is still matched to the solver's tolerance, the solved
/// centre of pressure moves towards the measured one, and the solved pose is a smooth function
/// of the stiffness. Before the least-squares fallback Newton stalled wherever its step search
/// first failed, and a 1e-7 change of ln k moved the foot by up to 1.4 mm on a synthetic push-off (a calibration's
/// finite differences then saw where the search gave up, not the model).
#[test]
fn unreachable_centre_of_pressure_matches_force_and_is_smooth() {
    let sole = sole(Side::Right);
    let elements = ContactElements::from_sole(&sole).unwrap();
    let frames: Vec<LoadFrame> = (0..3)
        .map(|k| LoadFrame {
            t_s: 0.01 * k as f64,
            vertical_force_n: 300.0,
            cop_m: DVec2::new(0.30, 0.0),
            start: Pose::at_rest(DVec3::new(0.0, 0.0, 0.01), DQuat::IDENTITY),
            mtp_angle_rad: None,
        })
        .collect();
    let solve = |k: f64| {
        let law = NormalLaw::Linear(LinearSpringDamper {
            stiffness_pa_per_m: k,
            dissipation_s_per_m: 0.0,
        });
        let model = ContactModel::new(
            law,
            Friction::None,
            &elements,
            &ElementProperties::default(),
        )
        .unwrap();
        simulate_load_driven(
            &model,
            &elements,
            None,
            &frames,
            &LoadDrivenOptions::default(),
            PerElement::Drop,
        )
        .unwrap()
    };
    let a = solve(4e7);
    // Steps of 1 % of k, a calibration's finite-difference step.
    let b = solve(4e7 * 1.01);
    let c = solve(4e7 * 1.01 * 1.01);
    let toe_x = sole
        .mesh
        .positions
        .iter()
        .map(|v| v.x)
        .fold(f64::NEG_INFINITY, f64::max);
    for k in 0..frames.len() {
        let s = &a.frames[k];
        assert!(
            (s.force_n.z - 300.0).abs() < 300.0 * 1e-6,
            "frame {k}: force {} N",
            s.force_n.z
        );
        let cop = s.cop_m.unwrap();
        // Pitched onto the toe tip: the centre of pressure is in its last 3 cm.
        assert!(
            cop.x > toe_x - 0.03 && cop.x <= toe_x + 1e-9,
            "frame {k}: cop x {} m, toe tip {toe_x} m",
            cop.x
        );
        // Smooth: equal steps of ln k move the pose by nearly equal amounts (second
        // difference far below the first).
        let (za, zb, zc) = (
            a.kinematics[k].foot.position_m.z,
            b.kinematics[k].foot.position_m.z,
            c.kinematics[k].foot.position_m.z,
        );
        let first = (zb - za).abs();
        let second = (zc - 2.0 * zb + za).abs();
        assert!(
            second <= 0.1 * first + 1e-12,
            "frame {k}: second difference {second} m against first {first} m"
        );
    }
}

/// A heel-raised foot (push-off: pitched 17 deg onto its forefoot, the toes turned back flat at
/// the MTP hinge) whose marker pose is 1 deg off in pitch. About the centre of pressure, the
/// solved pose differs from the marker pose by a turn about the horizontal axis through the
/// measured centre of pressure on the ground plus a vertical shift, so the sole point that the
/// markers put over the centre of pressure stays over it; about the foot origin, the origin's
/// horizontal position is kept exactly and that sole point moves by about the correction times
/// the origin's height (0.9 mm).
#[test]
fn tilts_turn_about_the_chosen_pivot() {
    let sole = sole(Side::Right);
    let elements = ContactElements::from_sole(&sole).unwrap();
    let model = dem(&elements, 0.0);
    let hinge = sole.hinge();
    let truth = Pose::at_rest(DVec3::new(0.0, 0.0, 0.0), DQuat::from_rotation_y(0.3));
    let truth_frames: Vec<StanceFrame> = (0..3)
        .map(|i| StanceFrame {
            t_s: 0.01 * i as f64,
            foot: Pose::at_rest(
                truth.position_m + DVec3::new(0.0, 0.0, -0.007 - 0.0005 * i as f64),
                truth.orientation,
            ),
            mtp_angle_rad: 0.3,
            ..StanceFrame::default()
        })
        .collect();
    // The heel origin of a foot turned 17 deg about it sits on the ground; lift it so that the
    // forefoot touches: the truth's lowest sole point 7-8 mm into the ground.
    let (toes_q, toes_t) = sole.toes_transform(0.3);
    let lowest = (0..sole.mesh.triangles.len())
        .map(|i| {
            let c = sole.mesh.centroid(i);
            let c = if sole.segment[i] == Segment::Toes {
                toes_q * c + toes_t
            } else {
                c
            };
            (truth.orientation * c).z
        })
        .fold(f64::INFINITY, f64::min);
    let truth_frames: Vec<StanceFrame> = truth_frames
        .into_iter()
        .map(|mut f| {
            f.foot.position_m.z -= lowest;
            f
        })
        .collect();
    let measured = simulate_pose_driven(
        &model,
        &elements,
        Some(&hinge),
        &truth_frames,
        PerElement::Drop,
    )
    .unwrap();
    let marker_error = DQuat::from_rotation_y(0.0175);
    let frames: Vec<LoadFrame> = truth_frames
        .iter()
        .zip(&measured.frames)
        .map(|(t, m)| LoadFrame {
            t_s: t.t_s,
            vertical_force_n: m.force_n.z,
            cop_m: m.cop_m.unwrap().truncate(),
            start: Pose::at_rest(t.foot.position_m, marker_error * t.foot.orientation),
            mtp_angle_rad: Some(0.3),
        })
        .collect();
    let least = frames
        .iter()
        .map(|f| f.vertical_force_n)
        .fold(f64::INFINITY, f64::min);
    assert!(least > 100.0, "least load {least} N");
    let solve = |tilt_pivot| {
        let options = LoadDrivenOptions {
            tilt_pivot,
            ..LoadDrivenOptions::default()
        };
        simulate_load_driven(
            &model,
            &elements,
            Some(&hinge),
            &frames,
            &options,
            PerElement::Drop,
        )
        .unwrap()
    };
    let about_cop = solve(TiltPivot::CentreOfPressure);
    let about_origin = solve(TiltPivot::FootOrigin);
    for (k, f) in frames.iter().enumerate() {
        // The sole point the markers put on the ground under the centre of pressure.
        let under = f.start.local_point(f.cop_m.extend(0.0));
        let at = |p: &Pose| p.transform_point(under);
        let kept = at(&about_cop.kinematics[k].foot).truncate() - f.cop_m;
        assert!(
            kept.length() < 1e-9,
            "frame {k}: moved {kept} m about the centre of pressure"
        );
        let origin = about_origin.kinematics[k].foot.position_m.truncate();
        let held = origin - f.start.position_m.truncate();
        assert!(held.length() < 1e-12, "frame {k}: origin moved {held} m");
        // The 1 deg correction times the origin's height (54 mm): about 0.9 mm.
        let height = f.start.position_m.z;
        let slid = (at(&about_origin.kinematics[k].foot).truncate() - f.cop_m).length();
        assert!(
            slid > 0.5 * 0.0175 * height,
            "frame {k}: about the origin the point moved only {slid} m"
        );
        for (name, result) in [
            ("centre of pressure", &about_cop),
            ("origin", &about_origin),
        ] {
            let s = &result.frames[k];
            assert!((s.force_n.z - f.vertical_force_n).abs() < 1e-5 * f.vertical_force_n);
            let cop = s.cop_m.unwrap().truncate();
            assert!(
                (cop - f.cop_m).length() < 1e-5,
                "about the {name}, frame {k}: cop {cop} vs {}",
                f.cop_m
            );
        }
    }
}
