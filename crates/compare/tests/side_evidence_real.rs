//! Which foot, from the arch, the toe box and the hallux together, on the real footprints of
//! shared/data/real (SOURCES.md): the Tekscan F-Scan insoles FrasP01L.asf (left) and FrasP01R.asf
//! (right), five complete stances each, and the MUN104 mean peak-pressure templates MUN104L.csv and
//! MUN104R.csv (an EMED plate at 5 mm: no outline, so the toe box abstains). The pedar example has no
//! sensor positions (a sensor list, not a grid) and its columns name the foot, so it has no cue to read.
//!
//! Each test prints the readings; `cargo test -p stancelab-compare --test side_evidence_real --
//! --nocapture` shows them.

mod common;

use glam::DVec2;
use stancelab_compare::{
    arch_cue, detect_stances, hallux_cue, register_from_footprint, side_evidence, toe_box_cue,
    MapSeries, SideCueKind, SideEvidence, StanceInterval, StanceThresholds,
};
use stancelab_core::geometry::Side;
use stancelab_core::raster::SensorGrid;
use stancelab_trial::{import_pressure, ImportOptions};

/// As tests/stance_real.rs: in-shoe insoles read up to 40 N in swing.
const INSOLE: StanceThresholds = StanceThresholds {
    on_n: 50.0,
    off_n: 40.0,
    min_duration_s: 0.2,
};

/// The insole's maps and its complete stances.
fn insole(name: &str) -> (MapSeries, Vec<StanceInterval>) {
    let bytes = common::real_data(&format!("tekscan_fscan_footpress/{name}"));
    let trial = import_pressure(&bytes, name, &ImportOptions::default()).expect("import");
    let recording = &trial.pressure[0];
    assert_eq!(
        recording.foot, None,
        "{name}: the file does not say which foot"
    );
    let maps = MapSeries::from_measured(recording).expect("grid");
    let total = recording.total_force_series_n().expect("forces");
    let stances = detect_stances(&total, maps.rate_hz, maps.start_time_s, &INSOLE)
        .expect("stances")
        .into_iter()
        .filter(|s| s.complete)
        .collect();
    (maps, stances)
}

/// A MUN104 template as a one-frame series on a 5 mm plate (63 lines of 27 integers, presumably
/// kPa: SOURCES.md), row 0 as stored (core's `tests/sole_footprint_mun104.rs` reads it the same way).
fn template(name: &str) -> MapSeries {
    let text = String::from_utf8(common::real_data(&format!("mun104_emed_template/{name}")))
        .expect("text");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse::<f64>().expect("number") * 1e3)
                .collect()
        })
        .collect();
    let grid = SensorGrid::aligned(rows.len(), rows[0].len(), 0.005, 0.005, DVec2::ZERO);
    MapSeries::from_grid(&grid, 1.0, 0.0, rows.concat()).expect("template")
}

/// The one frame of a template as a stance.
const WHOLE: StanceInterval = StanceInterval {
    first: 0,
    end: 1,
    start_s: 0.0,
    end_s: 0.0,
    complete: true,
};

/// The recording seen in a mirror: every row's columns reversed, pressures and sensor outline.
fn mirrored(maps: &MapSeries) -> MapSeries {
    let mut out = maps.clone();
    for row in out.sensor_mask.chunks_mut(maps.cols) {
        row.reverse();
    }
    for row in out.frames_pa.chunks_mut(maps.cols) {
        row.reverse();
    }
    out
}

fn print(label: &str, e: &SideEvidence) {
    let cues: Vec<String> = e
        .cues
        .iter()
        .map(|c| {
            format!(
                "{} {:+.1} mm (margin {}) {}",
                c.cue.name(),
                c.offset_m.map_or(f64::NAN, |v| v * 1e3),
                c.margin().map_or("-".to_owned(), |m| format!("{m:.1}")),
                c.reading()
            )
        })
        .collect();
    eprintln!("{label}: {:?} | {}", e.side, cues.join(" | "));
}

fn other(side: Side) -> Side {
    match side {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    }
}

/// The named foot on every stance, each of the three cues voting for it.
#[test]
fn each_insole_is_the_foot_its_file_names_by_every_cue() {
    for (name, side) in [("FrasP01L.asf", Side::Left), ("FrasP01R.asf", Side::Right)] {
        let (maps, stances) = insole(name);
        assert_eq!(stances.len(), 5, "{name}: SOURCES.md's five stances");
        for s in &stances {
            let e = side_evidence(&maps, s).expect("evidence");
            print(&format!("{name} {}..{}", s.first, s.end), &e);
            assert_eq!((e.side, e.decided, e.agreed), (side, true, true), "{e:?}");
            for c in &e.cues {
                assert_eq!(c.vote, Some(side), "{name} {}..{}: {c:?}", s.first, s.end);
            }
        }
    }
}

/// The plate templates have no outline: the toe box abstains, the arch and the hallux read the
/// template's foot.
#[test]
fn each_mun104_template_is_its_foot_by_the_arch_and_the_hallux() {
    for (name, side) in [("MUN104L.csv", Side::Left), ("MUN104R.csv", Side::Right)] {
        let maps = template(name);
        assert_eq!((maps.rows, maps.cols), (63, 27), "{name}");
        let e = side_evidence(&maps, &WHOLE).expect("evidence");
        print(name, &e);
        assert_eq!((e.side, e.agreed), (side, true), "{e:?}");
        let vote = |k| e.cue(k).and_then(|c| c.vote);
        assert_eq!(vote(SideCueKind::Arch), Some(side), "{name}");
        assert_eq!(vote(SideCueKind::Hallux), Some(side), "{name}");
        let toe_box = e.cue(SideCueKind::ToeBox).expect("read");
        assert_eq!(toe_box.offset_m, None, "{name}: a plate has no outline");
    }
}

/// A mirrored recording is the other foot: every cue's offset changes sign (the same size, to
/// rounding: the mirror maps cell centres onto cell centres) and the side flips.
#[test]
fn a_mirrored_recording_reads_the_other_foot() {
    let mut recordings: Vec<(String, MapSeries, StanceInterval)> = Vec::new();
    for name in ["FrasP01L.asf", "FrasP01R.asf"] {
        let (maps, stances) = insole(name);
        recordings.push((name.to_owned(), maps, stances[0]));
    }
    for name in ["MUN104L.csv", "MUN104R.csv"] {
        recordings.push((name.to_owned(), template(name), WHOLE));
    }
    for (name, maps, stance) in &recordings {
        let e = side_evidence(maps, stance).expect("evidence");
        let m = side_evidence(&mirrored(maps), stance).expect("mirrored evidence");
        print(&format!("{name} mirrored"), &m);
        assert!(e.decided, "{name}: {e:?}");
        assert_eq!(m.side, other(e.side), "{name}");
        for (a, b) in e.cues.iter().zip(&m.cues) {
            assert_eq!(a.cue, b.cue);
            assert_eq!(b.vote, a.vote.map(other), "{name} {:?}", a.cue);
            match (a.offset_m, b.offset_m) {
                // 1e-9 m: a nanometre, far below the 0.5 mm the thresholds start at.
                (Some(x), Some(y)) => assert!((x + y).abs() < 1e-9, "{name} {x} vs {y}"),
                (x, y) => assert_eq!(x, y, "{name} {:?}", a.cue),
            }
        }
    }
}

/// Removes the midfoot contact (a high arch): every frame's load between 30 and 60 % of the
/// footprint's length. Core's bare arch then reads a left foot whatever the foot (the band is empty,
/// its offset 0); the arch cue abstains and the toe box and the hallux still give the named foot.
#[test]
fn an_insole_without_midfoot_contact_keeps_its_foot() {
    for (name, side) in [("FrasP01L.asf", Side::Left), ("FrasP01R.asf", Side::Right)] {
        let (maps, stances) = insole(name);
        for s in &stances {
            let reg = register_from_footprint(&maps, s, None).expect("registration");
            let mut high = maps.clone();
            let cells = maps.cells();
            for c in 0..cells {
                let t = reg.frame.to_foot(maps.cell_centre_m(c)).x / reg.dims.length_m;
                if (0.3..=0.6).contains(&t) {
                    for f in 0..maps.frame_count() {
                        high.frames_pa[f * cells + c] = 0.0;
                    }
                }
            }
            let bare = register_from_footprint(&high, s, None).expect("registration");
            assert_eq!(
                bare.frame.side,
                Side::Left,
                "{name}: the bare arch's reading"
            );
            let arch = arch_cue(&high, &bare);
            assert_eq!((arch.offset_m, arch.vote), (None, None), "{name}: {arch:?}");
            let e = side_evidence(&high, s).expect("evidence");
            print(
                &format!("{name} {}..{} without midfoot", s.first, s.end),
                &e,
            );
            assert_eq!((e.side, e.agreed), (side, true), "{e:?}");
            assert_eq!(toe_box_cue(&high, &bare.frame).vote, Some(side), "{name}");
            assert_eq!(hallux_cue(&high, &bare).vote, Some(side), "{name}");
        }
    }
}

/// A left insole carrying a right foot's pressures (its pressures mirrored, its outline kept): the
/// arch and the hallux read right, the toe box left; the majority is right and the summary names
/// the toe box as the cue that disagrees.
#[test]
fn disagreeing_cues_are_outvoted_and_named() {
    let (maps, stances) = insole("FrasP01L.asf");
    let mut swapped = mirrored(&maps);
    swapped.sensor_mask.clone_from(&maps.sensor_mask);
    for (p, &sensor) in swapped
        .frames_pa
        .iter_mut()
        .zip(maps.sensor_mask.iter().cycle())
    {
        if !sensor {
            *p = 0.0;
        }
    }
    for s in &stances {
        let e = side_evidence(&swapped, s).expect("evidence");
        print(
            &format!("FrasP01L.asf {}..{} pressures mirrored", s.first, s.end),
            &e,
        );
        assert_eq!((e.side, e.decided, e.agreed), (Side::Right, true, false));
        let vote = |k| e.cue(k).and_then(|c| c.vote);
        assert_eq!(vote(SideCueKind::ToeBox), Some(Side::Left));
        let summary = e.summary();
        assert!(
            summary.starts_with("right foot, from the arch and the hallux; the toe box reads left"),
            "{summary}"
        );
    }
}
