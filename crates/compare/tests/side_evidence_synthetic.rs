//! The simulated stance of core's default right sole (tests/common) reads a right foot from its
//! arch and its hallux, as the measured footprints do (tests/side_evidence_real.rs): the sole the
//! pipeline simulates for a side puts its toes' load on that side's medial edge.

mod common;

use stancelab_compare::{side_evidence, SideCueKind};
use stancelab_core::geometry::Side;

#[test]
fn the_default_right_sole_reads_right_by_its_arch_and_hallux() {
    // The stiffness the other synthetic tests use (identical_maps.rs, known_shift.rs).
    let setup = common::setup(4e7);
    let maps = &setup.synthetic.maps;
    let e = side_evidence(maps, &setup.stance).expect("evidence");
    eprintln!("{}", e.summary());
    assert_eq!((e.side, e.agreed), (Side::Right, true), "{e:?}");
    let vote = |k| e.cue(k).and_then(|c| c.vote);
    assert_eq!(vote(SideCueKind::Arch), Some(Side::Right));
    assert_eq!(vote(SideCueKind::Hallux), Some(Side::Right));
    // Every cell of the rasterised grid is a sensor: no outline.
    assert_eq!(e.cue(SideCueKind::ToeBox).and_then(|c| c.offset_m), None);
}
