//! The roll-over parameters of the walking stance (heel-contact point, forefoot CoP, heel-off
//! timing) change the synthetic maps; in load-driven synthesis the heel-strike angle acts
//! through them (regression: before they existed a 10 or 25 degree heel strike gave the same
//! peaks to 1 kPa).

mod common;

use stancelab_core::gait::RollOver;
use stancelab_synth::{synthesize, SubareaPeaks, TruthModel};

fn peaks(model: &TruthModel) -> SubareaPeaks {
    synthesize(model, 3).unwrap().1.noiseless.peaks
}

fn with_roll_over(roll_over: RollOver) -> TruthModel {
    let mut model = common::ideal_model();
    model.walking.roll_over = roll_over;
    model
}

#[test]
fn heel_contact_point_sets_the_hindfoot_peak() {
    let base = peaks(&common::ideal_model());
    let back = peaks(&with_roll_over(RollOver {
        heel_contact_fraction: 0.03,
        ..RollOver::default()
    }));
    let forward = peaks(&with_roll_over(RollOver {
        heel_contact_fraction: 0.10,
        ..RollOver::default()
    }));
    // Measured on 150 frames: 264.7 and 202.9 kPa about 237.2; on these 66 frames at least
    // 5 % either way, and monotone.
    assert!(
        back.hindfoot_pa > 1.05 * base.hindfoot_pa,
        "{back:?} vs {base:?}"
    );
    assert!(
        forward.hindfoot_pa < 0.95 * base.hindfoot_pa,
        "{forward:?} vs {base:?}"
    );
    // Late stance is untouched by the heel contact: forefoot within 1 %.
    assert!((back.forefoot_pa / base.forefoot_pa - 1.0).abs() < 0.01);
}

#[test]
fn push_off_path_sets_the_forefoot_peak() {
    let base = peaks(&common::ideal_model());
    let early = peaks(&with_roll_over(RollOver {
        forefoot_fraction: 0.68,
        ..RollOver::default()
    }));
    // Measured on 150 frames: 318.6 vs 250.9 kPa. Here: at least 10 % higher.
    assert!(
        early.forefoot_pa > 1.10 * base.forefoot_pa,
        "{early:?} vs {base:?}"
    );
    // Early stance untouched: hindfoot to 1 %.
    assert!((early.hindfoot_pa / base.hindfoot_pa - 1.0).abs() < 0.01);
}

#[test]
fn bad_roll_over_is_refused_with_its_name() {
    let model = with_roll_over(RollOver {
        heel_off_fraction: 0.9,
        ..RollOver::default()
    });
    let err = synthesize(&model, 1).unwrap_err().to_string();
    assert!(err.contains("walking.roll_over.heel_off_fraction"), "{err}");
}
