//! The personal outline: a synthetic foot whose plan is not the parametric sole's (a narrower
//! heel, a wider forefoot set further medial), diagnosed on the generic sole and on the
//! personal one ([`SoleShape`]).

mod suite;

use stancelab_core::geometry::{OutlineWarp, Side};
use stancelab_diagnose::{DiagnoseOptions, SoleShape};

/// The hidden outline of a foot of `length_m` on `side`: the metatarsal heads 6 mm further
/// back (the toes as long), the heel 10 % narrower, the forefoot 10 % wider and 4 mm further
/// medial, the midfoot and toes as the parametric sole's.
fn hidden_outline(side: Side, length_m: f64) -> OutlineWarp {
    let medial = if side == Side::Right { 1.0 } else { -1.0 };
    let at = [0.05, 0.15, 0.25, 0.40, 0.55, 0.68, 0.78, 0.90, 1.00];
    let scale = [0.9, 0.9, 0.9, 1.0, 1.0, 1.1, 1.1, 1.0, 1.0];
    let shift_mm = [0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 4.0, 0.0, 0.0];
    OutlineWarp {
        along_from_m: vec![0.0, 0.70 * length_m, length_m],
        along_to_m: vec![0.0, 0.70 * length_m - 0.006, length_m],
        stations_m: at.iter().map(|u| u * length_m).collect(),
        shift_m: shift_mm.iter().map(|s| medial * s * 1e-3).collect(),
        scale: scale.to_vec(),
    }
}

fn options(sole: SoleShape) -> DiagnoseOptions {
    DiagnoseOptions {
        sole,
        ..DiagnoseOptions::default()
    }
}

/// On a foot of another plan the personal outline is kept, lowers the held-out error against
/// the generic sole (7.11 -> 4.53 kPa when this was written, truth 0.91), narrows the heel
/// against the forefoot as the hidden plan does, and no effect is named; the generic sole fits
/// none.
#[test]
fn a_personal_outline_fits_a_foot_of_another_plan() {
    let subject = suite::SUBJECTS[0];
    let case = suite::Case {
        subject,
        noise_pa: suite::NOISE_PA[0],
        hidden: vec![],
    };
    let warp = hidden_outline(subject.side, subject.length_m);
    let generic =
        suite::run_with_shape(&case, &options(SoleShape::Generic), None, Some(&warp)).unwrap();
    assert!(generic.diagnosis.outline.is_none());
    let personal =
        suite::run_with_shape(&case, &options(SoleShape::Personalised), None, Some(&warp)).unwrap();
    let d = &personal.diagnosis;
    let fit = d.outline.as_ref().expect("an outline fit");
    let base = d.base.rmse_held_out_kpa;
    let outline = fit.calibration.rmse_held_out_kpa;
    eprintln!(
        "held-out RMSE: generic {base:.2} kPa, personal outline {outline:.2}, truth {:.2}; stretch {:?} -> {:?}; scales {:?}; shifts {:?}; notes {:?}",
        personal.truth_rmse_kpa, fit.warp.along_from_m, fit.warp.along_to_m, fit.warp.scale, fit.warp.shift_m, fit.notes
    );
    assert!(
        fit.kept,
        "the outline was not kept: {outline} vs {base} kPa"
    );
    assert!(outline < base, "{outline} vs {base}");
    let l = subject.length_m;
    let (_, heel) = fit.warp.at(0.12 * l);
    let (_, fore) = fit.warp.at(0.72 * l);
    assert!(heel < fore, "heel scale {heel} against forefoot {fore}");
    let (from, to) = (&fit.warp.along_from_m, &fit.warp.along_to_m);
    assert_eq!(from.len(), 3, "a stretch with three knots");
    // The stretch is measured and bounded, but it does not recover the hidden 6 mm: the
    // marker registration places the generic sole's heads near the foot's heads, so the
    // footprints' landmarks differ by well under a millimetre (0.1 mm when this was written).
    assert!(from.iter().zip(to).all(|(a, b)| (a - b).abs() <= 0.015));
    assert!(
        d.steps.is_empty(),
        "named {:?} on a foot with no hidden effect",
        d.steps.iter().map(|s| s.effect).collect::<Vec<_>>()
    );
    assert!(fit.warp.validate().is_ok());
    assert_eq!(d.final_model.outline.as_ref(), Some(&fit.warp));
}

/// A partial footprint: the plate ends under the metatarsal heads (no sensor beyond 80 % of the
/// foot's length). The outline keeps the generic sole where the footprint reaches the edge of
/// the sensor area, says so in a note, and does not stretch the foot (its toe line is not seen).
#[test]
fn a_footprint_cut_by_the_plate_edge_keeps_the_generic_outline_there() {
    use stancelab_diagnose::outline::fit_outline;
    use stancelab_diagnose::{calibrate, Forward, Objective};
    use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions};
    use stancelab_synth::{synthesize, TruthModel};

    let (mut trial, _) = synthesize(&TruthModel::healthy_default(), 5).unwrap();
    let whole = prepare(&trial, &PrepareOptions::default()).unwrap();
    let (frame, length) = (*whole.frame(), whole.dims().length_m);
    let maps = whole.measured();
    let cut: Vec<usize> = (0..maps.cells())
        .filter(|&c| frame.to_foot(maps.cell_centre_m(c)).x > 0.8 * length)
        .collect();
    let rec = &mut trial.pressure[0];
    let cells = rec.cells();
    for &c in &cut {
        rec.mask[c] = false;
        for f in 0..rec.frame_count() {
            rec.frames_pa[f * cells + c] = 0.0;
        }
    }
    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    let model = ModelConfig::default();
    let current = calibrate(&prepared, &model, &[], &Default::default()).unwrap();
    let forward = Forward::new(&prepared);
    let objective = Objective::new(&prepared)
        .unwrap()
        .with_estimated_noise(&forward, &current.model)
        .unwrap();
    let fit = fit_outline(&forward, &objective, &current, &Default::default())
        .unwrap()
        .expect("an outline of the part on the plate");
    eprintln!(
        "generic bands {:?}; notes {:?}",
        fit.generic_bands, fit.notes
    );
    let at_edge: Vec<_> = fit
        .generic_bands
        .iter()
        .filter(|b| b.reason == "sensor_edge")
        .collect();
    assert!(
        !at_edge.is_empty(),
        "no band at the sensor edge: {:?}",
        fit.generic_bands
    );
    // The cut is at the front of the footprint: every band at the edge is in its front half.
    assert!(at_edge.iter().all(|b| b.from >= 0.5), "{at_edge:?}");
    assert!(
        fit.notes
            .iter()
            .any(|n| n.contains("edge of the sensor area")),
        "{:?}",
        fit.notes
    );
    assert!(
        fit.warp.along_from_m.is_empty(),
        "stretched without a toe line"
    );
    assert!(
        fit.notes
            .iter()
            .any(|n| n.starts_with("outline not stretched")),
        "{:?}",
        fit.notes
    );
    assert!(fit.warp.validate().is_ok());
}
