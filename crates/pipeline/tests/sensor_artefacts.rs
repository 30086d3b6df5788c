//! Straight one-cell-wide lines of loaded cells, which a sensor trace lights and a foot cannot
//! press, are masked out before the footprint is read: on the real Tekscan insoles of
//! shared/data/real (SOURCES.md: one subject's left and right foot, FrasP01L.asf and
//! FrasP01R.asf), the right insole's lines from the toes to its tip made its foot read 50 mm
//! longer than the left.

use stancelab_pipeline::{prepare, PrepareOptions, PreparedTrial};
use stancelab_trial::{import_pressure, Trial};

fn insole(name: &str) -> Trial {
    let bytes =
        stancelab_testdata::shared_bytes(&format!("data/real/tekscan_fscan_footpress/{name}"));
    import_pressure(&bytes, name, &Default::default()).expect("import")
}

fn artefact_note(p: &PreparedTrial) -> Option<&String> {
    p.notes().iter().find(|n| n.contains("sensor artefacts"))
}

#[test]
fn the_right_insoles_trace_lines_are_masked_and_both_feet_read_one_length() {
    let left = prepare(&insole("FrasP01L.asf"), &PrepareOptions::default()).expect("left");
    let right = prepare(&insole("FrasP01R.asf"), &PrepareOptions::default()).expect("right");
    assert!(artefact_note(&left).is_none(), "{:?}", left.notes());
    let note = artefact_note(&right).expect("the right insole's lines");
    eprintln!("{note}");
    assert!(note.contains("column 15 rows 0-11"), "{note}");
    // The masked cells are no sensor and carry no load in any frame.
    let m = right.measured();
    let masked: Vec<usize> = (0..m.cells())
        .filter(|&c| !m.sensor_mask[c] && insole("FrasP01R.asf").pressure[0].mask[c])
        .collect();
    assert!((25..=40).contains(&masked.len()), "{} cells", masked.len());
    for f in 0..m.frame_count() {
        let frame = m.frame(f).unwrap();
        assert!(masked.iter().all(|&c| frame[c] == 0.0), "frame {f}");
    }
    // One subject's two feet: the lengths read agree to 5 % (they were 240 and 291 mm).
    let (l, r) = (left.dims().length_m, right.dims().length_m);
    eprintln!(
        "foot length read: left {:.1} mm, right {:.1} mm",
        l * 1e3,
        r * 1e3
    );
    assert!((r / l - 1.0).abs() < 0.05, "left {l} m, right {r} m");
}
