//! A trial that does not say which foot is prepared as the foot the majority of its footprint's
//! cues read (the arch, the insole's toe box, the hallux), with a note naming what each read; on
//! the real Tekscan insoles of shared/data/real (SOURCES.md: FrasP01L.asf is the left foot,
//! FrasP01R.asf the right).

use stancelab_compare::SideCueKind;
use stancelab_core::geometry::Side;
use stancelab_pipeline::{prepare, PrepareOptions, PreparedTrial};
use stancelab_trial::{import_pressure, Trial};

fn insole(name: &str) -> Trial {
    let bytes =
        stancelab_testdata::shared_bytes(&format!("data/real/tekscan_fscan_footpress/{name}"));
    let trial = import_pressure(&bytes, name, &Default::default()).expect("import");
    assert!(trial.subject.is_none() && trial.pressure[0].foot.is_none());
    trial
}

/// Reverses every row of the first recording's frames, and of its outline when `outline`.
fn mirror(trial: &mut Trial, outline: bool) {
    let rec = &mut trial.pressure[0];
    for row in rec.frames_pa.chunks_mut(rec.cols) {
        row.reverse();
    }
    if outline {
        for row in rec.mask.chunks_mut(rec.cols) {
            row.reverse();
        }
    } else {
        // Load that the mirror moved outside the outline is lost, as off an insole.
        let cells = rec.rows * rec.cols;
        for (i, p) in rec.frames_pa.iter_mut().enumerate() {
            if !rec.mask[i % cells] {
                *p = 0.0;
            }
        }
    }
}

/// The note about the side, when there is one.
fn side_note(p: &PreparedTrial) -> Option<&String> {
    p.notes()
        .iter()
        .find(|n| n.starts_with("the trial does not say which foot"))
}

#[test]
fn an_unnamed_side_comes_from_all_the_footprints_cues() {
    for (name, side) in [("FrasP01L.asf", Side::Left), ("FrasP01R.asf", Side::Right)] {
        let p = prepare(&insole(name), &PrepareOptions::default()).expect("prepare");
        assert_eq!(p.side(), side, "{name}");
        assert_eq!(p.sole().params.side, side, "{name}");
        let evidence = p.side_evidence().expect("read from the footprint");
        assert_eq!(
            (evidence.side, evidence.agreed),
            (side, true),
            "{evidence:?}"
        );
        let note = side_note(&p).expect("a note on the side");
        eprintln!("{name}: {note}");
        assert!(note.contains(&evidence.summary()), "{note}");
        for cue in &evidence.cues {
            assert_eq!(cue.vote, Some(side), "{name}: {cue:?}");
            assert!(note.contains(cue.cue.name()), "{note} lacks {:?}", cue.cue);
        }
    }
}

#[test]
fn a_declared_side_is_kept_and_no_cue_is_read() {
    let mut trial = insole("FrasP01R.asf");
    // The recording says left; its cues read right (the test above), and the declaration wins.
    trial.pressure[0].foot = Some(Side::Left);
    let p = prepare(&trial, &PrepareOptions::default()).expect("prepare");
    assert_eq!(p.side(), Side::Left);
    assert_eq!(p.side_evidence(), None);
    assert_eq!(side_note(&p), None, "{:?}", p.notes());
}

#[test]
fn a_mirrored_insole_is_prepared_as_the_other_foot() {
    for (name, side) in [("FrasP01L.asf", Side::Right), ("FrasP01R.asf", Side::Left)] {
        let mut trial = insole(name);
        mirror(&mut trial, true);
        let p = prepare(&trial, &PrepareOptions::default()).expect("prepare");
        assert_eq!(p.side(), side, "{name} mirrored");
        assert_eq!(p.sole().params.side, side, "{name} mirrored");
        assert!(p.side_evidence().expect("evidence").agreed, "{name}");
    }
}

/// A left insole carrying a right foot's pressures: the toe box reads left, the arch and the
/// hallux right; the trial is prepared as a right foot and the note names the toe box.
#[test]
fn a_disagreeing_cue_is_named_in_the_notes() {
    let mut trial = insole("FrasP01L.asf");
    mirror(&mut trial, false);
    let p = prepare(&trial, &PrepareOptions::default()).expect("prepare");
    assert_eq!(p.side(), Side::Right);
    let evidence = p.side_evidence().expect("evidence");
    assert!(evidence.decided && !evidence.agreed, "{evidence:?}");
    let vote = |k| evidence.cue(k).and_then(|c| c.vote);
    assert_eq!(vote(SideCueKind::ToeBox), Some(Side::Left));
    let note = side_note(&p).expect("a note on the side");
    eprintln!("{note}");
    assert!(
        note.contains("right foot, from the arch and the hallux; the toe box reads left"),
        "{note}"
    );
}

/// A side given in the options wins over the footprint's cues; the note says what the cues read
/// and whether they agree, and the sole is that foot's.
#[test]
fn a_side_given_overrides_the_cues_and_the_note_says_whether_they_agree() {
    for (given, agree) in [(Side::Left, "they disagree"), (Side::Right, "they agree")] {
        let options = PrepareOptions {
            side: Some(given),
            ..PrepareOptions::default()
        };
        let p = prepare(&insole("FrasP01R.asf"), &options).expect("prepare");
        assert_eq!(p.side(), given);
        assert_eq!(p.sole().params.side, given);
        let note = p
            .notes()
            .iter()
            .find(|n| n.contains("as set; the footprint's cues"))
            .expect("a note on the side");
        assert!(note.ends_with(&format!("({agree})")), "{note}");
        assert!(side_note(&p).is_none(), "{:?}", p.notes());
    }
}
