//! Instants and footprint registration on the real in-shoe Tekscan F-Scan insoles (shared/data/real,
//! SOURCES.md: FrasP01R.asf and FrasP01L.asf, 31.25 Hz, row 0 at the toes).
//!
//! Regressions: MS fell one sample after LR when the insole's total force rose from heel
//! strike to push-off without a valley (right insole, stance 47..69: LR 52, MS 53); the heel-to-toe
//! direction was decided by the first and last frames' centres of pressure alone.

mod common;

use glam::DVec2;
use stancelab_compare::{
    area_force_series_n, detect_instants, detect_stances, register_from_footprint,
    side_from_outline, Area, InstantInputs, MapSeries, MidstanceMethod, RegionMasks,
    StanceInterval, StanceThresholds, Subarea, MIN_INSTANT_GAP_FRACTION,
};
use stancelab_core::geometry::Side;
use stancelab_trial::{import_pressure, ImportOptions};

/// As tests/stance_real.rs: in-shoe insoles read up to 40 N in swing.
const INSOLE: StanceThresholds = StanceThresholds {
    on_n: 50.0,
    off_n: 40.0,
    min_duration_s: 0.2,
};

fn insole(name: &str) -> (MapSeries, Vec<f64>, Vec<StanceInterval>) {
    let bytes = common::real_data(&format!("tekscan_fscan_footpress/{name}"));
    let trial = import_pressure(&bytes, name, &ImportOptions::default()).expect("import");
    let recording = &trial.pressure[0];
    let maps = MapSeries::from_measured(recording).expect("grid");
    let total = recording.total_force_series_n().expect("forces");
    let stances = detect_stances(&total, maps.rate_hz, maps.start_time_s, &INSOLE)
        .expect("stances")
        .into_iter()
        .filter(|s| s.complete)
        .collect();
    (maps, total, stances)
}

#[test]
fn insole_instants_are_ordered_and_apart() {
    for name in ["FrasP01R.asf", "FrasP01L.asf"] {
        let (maps, total, stances) = insole(name);
        assert_eq!(stances.len(), 5, "{name}: SOURCES.md's five stances");
        let mut midpoints = 0;
        for stance in &stances {
            // No side given: an insole hides the arch; the side only signs medial, not the axis.
            let reg = register_from_footprint(&maps, stance, None).expect("register");
            let masks =
                RegionMasks::build(&maps, &reg.frame, &reg.dims, &reg.landmarks).expect("masks");
            let area = |s| area_force_series_n(&maps, &masks, Area::Subarea(s)).expect("force");
            let (hind, fore) = (area(Subarea::Hindfoot), area(Subarea::Forefoot));
            let i = detect_instants(
                &InstantInputs {
                    total_force_n: &total,
                    hindfoot_force_n: Some(&hind),
                    forefoot_force_n: Some(&fore),
                    foot_marker_height_m: None,
                },
                stance,
            )
            .expect("instants in order");
            let len = stance.end - stance.first;
            let fraction = |k: usize| (k - stance.first) as f64 / len as f64;
            eprintln!(
                "{name} {}..{}: LR {} ({:.2}) MS {} ({:.2}, {:?}) PO {} ({:.2})",
                stance.first,
                stance.end,
                i.loading_response,
                fraction(i.loading_response),
                i.midstance,
                fraction(i.midstance),
                i.midstance_method,
                i.push_off,
                fraction(i.push_off)
            );
            // At least 10 % of stance (2 samples of these 21-25) between LR, MS and PO.
            let gap = ((MIN_INSTANT_GAP_FRACTION * len as f64).round() as usize).max(1);
            assert!(i.midstance >= i.loading_response + gap, "{name} {i:?}");
            assert!(i.push_off >= i.midstance + gap, "{name} {i:?}");
            // Walking: LR in the first 40 % of stance, MS in the middle 30-70 %, PO after 65 %.
            assert!(fraction(i.loading_response) <= 0.4, "{name} {i:?}");
            assert!((0.3..=0.7).contains(&fraction(i.midstance)), "{name} {i:?}");
            assert!(fraction(i.push_off) >= 0.65, "{name} {i:?}");
            if i.midstance_method == MidstanceMethod::LrPoMidpoint {
                midpoints += 1;
            }
        }
        eprintln!("{name}: {midpoints} of 5 stances without a force valley");
    }
}

/// Centre of pressure of one frame over the sensor cells.
fn frame_cop(maps: &MapSeries, frame: usize) -> DVec2 {
    let (sum, moment) = maps
        .frame(frame)
        .expect("frame")
        .iter()
        .enumerate()
        .fold((0.0, DVec2::ZERO), |(s, m), (c, &p)| {
            (s + p, m + p * maps.cell_centre_m(c))
        });
    moment / sum
}

#[test]
fn insole_heel_to_toe_direction_survives_end_frame_artefacts() {
    for name in ["FrasP01R.asf", "FrasP01L.asf"] {
        let (maps, _, stances) = insole(name);
        for stance in &stances {
            let clean = register_from_footprint(&maps, stance, None).expect("register");
            // SOURCES.md: row 0 is at the toes, so heel to toe runs towards -y on both insoles.
            assert!(
                clean.frame.anterior.y < -0.9,
                "{name} {:?}",
                clean.frame.anterior
            );
            // Artefacts at the two end frames, the least loaded ones: twice the frame's load spread
            // over the ten loaded cells nearest the toes in the first frame and the ten nearest the
            // heel in the last (a folded insole edge, the shoe pressing the toes at heel strike).
            let along = |c: usize| clean.frame.to_foot(maps.cell_centre_m(c)).x;
            let mut cells: Vec<usize> = (0..maps.cells()).filter(|&c| clean.loaded[c]).collect();
            cells.sort_by(|&a, &b| along(a).total_cmp(&along(b)));
            let mut spoiled = maps.clone();
            let cells_per_frame = maps.cells();
            for (frame, picked) in [
                (stance.first, &cells[cells.len() - 10..]),
                (stance.end - 1, &cells[..10]),
            ] {
                let load_pa: f64 = maps.frame(frame).expect("frame").iter().sum();
                for &c in picked {
                    spoiled.frames_pa[frame * cells_per_frame + c] = 0.2 * load_pa;
                }
            }
            // The first-and-last-frame rule would reverse the axis here: the single-frame centre of
            // pressure now moves from the toes to the heel.
            let single = frame_cop(&spoiled, stance.end - 1) - frame_cop(&spoiled, stance.first);
            assert!(
                single.dot(clean.frame.anterior) < 0.0,
                "{name}: artefacts too weak"
            );
            let reg = register_from_footprint(&spoiled, stance, None).expect("register");
            assert!(
                reg.frame.anterior.dot(clean.frame.anterior) > 0.99,
                "{name} {}..{}: {:?} vs {:?}",
                stance.first,
                stance.end,
                reg.frame.anterior,
                clean.frame.anterior
            );
        }
    }
}

/// Which foot each insole is for, on every complete stance: from the outline (the toe box bulges
/// to the big toe) and, independently, from the footprint's arch; both give the files' own L and
/// R. Before the importer reversed each row (asf.rs: the export is a view from above) both read
/// the left insole as a right foot and the outline read the right insole as a left one.
#[test]
fn each_insole_is_the_foot_its_file_names() {
    for (name, side) in [("FrasP01L.asf", Side::Left), ("FrasP01R.asf", Side::Right)] {
        let (maps, _, stances) = insole(name);
        assert!(!stances.is_empty(), "{name}");
        for s in &stances {
            let r = register_from_footprint(&maps, s, None).expect("registration");
            assert_eq!(
                side_from_outline(&maps, &r.frame),
                Some(side),
                "{name} outline, stance {s:?}"
            );
            assert_eq!(r.frame.side, side, "{name} arch, stance {s:?}");
            // A plate has no outline: no answer from it.
            let mut plate = maps.clone();
            plate.sensor_mask.iter_mut().for_each(|m| *m = true);
            assert_eq!(side_from_outline(&plate, &r.frame), None);
        }
    }
}
