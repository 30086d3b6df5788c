//! The cohort reproduces seed 000 Table 1 foot sizes; the diabetic group is stiffer in the
//! forefoot and less dissipative; plausible bodies and walking.

mod common;

use stancelab_core::laws::NormalLaw;
use stancelab_synth::{generate_cohort, CohortMember, CohortOptions, TruthModel};
use stancelab_trial::SubjectGroup;

fn group<'a>(c: &'a [CohortMember], g: &SubjectGroup) -> Vec<&'a TruthModel> {
    c.iter()
        .map(|m| &m.model)
        .filter(|m| m.subject.group == *g)
        .collect()
}

/// Drawing only: the Table 1 peak calibration (tests/cohort_table1.rs) costs a minute.
fn drawn() -> CohortOptions {
    CohortOptions {
        calibration_iterations: 0,
        ..CohortOptions::default()
    }
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (mean, sd)
}

#[test]
fn foot_sizes_match_table_1() {
    let cohort = generate_cohort(&drawn(), 2024).unwrap();
    assert_eq!(cohort.len(), 20);
    let length = common::row("foot_length");
    let width = common::row("foot_width");
    for (g, col) in [
        (SubjectGroup::Healthy, 0),
        (SubjectGroup::DiabeticNeuropathic, 2),
    ] {
        let members = group(&cohort, &g);
        assert_eq!(members.len(), 10);
        for (row, get) in [
            (
                length,
                (|m: &TruthModel| m.foot.foot_length_m) as fn(&TruthModel) -> f64,
            ),
            (width, |m: &TruthModel| m.foot.foot_width_m),
        ] {
            let values: Vec<f64> = members.iter().map(|m| get(m) * 100.0).collect();
            let (mean, sd) = mean_sd(&values);
            let (table_mean, table_sd) = (row[col], row[col + 1]);
            // The brief's tolerance: the mean of ten draws within 2 SD / sqrt(10) ...
            assert!((mean - table_mean).abs() <= 2.0 * table_sd / 10f64.sqrt());
            // ... and, standardised within the group, the table's mean and SD to rounding.
            assert!(
                (mean - table_mean).abs() < 1e-9,
                "{g:?} mean {mean} vs {table_mean}"
            );
            assert!((sd - table_sd).abs() < 1e-9, "{g:?} sd {sd} vs {table_sd}");
        }
    }
}

#[test]
fn bodies_and_walking_are_plausible() {
    let cohort = generate_cohort(&drawn(), 7).unwrap();
    let mut bmi = Vec::new();
    for m in &cohort {
        let model = &m.model;
        let h = model.subject.height_m;
        // Foot length / 0.152 +- 5 % (2.5 SD of 2 %) for 24.6-32.6 cm feet.
        assert!((1.55..=2.25).contains(&h), "height {h}");
        bmi.push(model.walking.body_mass_kg / (h * h));
        assert!((0.60..=0.75).contains(&model.walking.duration_s));
        let hs = model.walking.heel_strike_angle_rad.to_degrees();
        assert!((8.0..=28.0).contains(&hs), "heel strike {hs} deg");
        assert!(model.walking.toe_off_angle_rad < 0.0);
        model.validate().unwrap();
    }
    let (mean, _) = mean_sd(&bmi);
    // BMI drawn 24.5 +- 2.5: the mean of 20 lies within 3 standard errors (1.7).
    assert!((mean - 24.5).abs() < 1.7, "mean BMI {mean}");
    let heel_strikes: Vec<f64> = cohort
        .iter()
        .map(|m| m.model.walking.heel_strike_angle_rad)
        .collect();
    assert!(
        mean_sd(&heel_strikes).1 > 0.5f64.to_radians(),
        "heel strike must vary"
    );
}

#[test]
fn diabetic_group_is_stiffer_in_the_forefoot_and_less_dissipative() {
    let cohort = generate_cohort(&drawn(), 99).unwrap();
    let forefoot_k = |m: &TruthModel| match m.law {
        NormalLaw::Linear(l) => (
            l.stiffness_pa_per_m * m.stiffness.multipliers.forefoot,
            l.dissipation_s_per_m,
        ),
        _ => panic!("cohort laws are linear"),
    };
    let hs: Vec<(f64, f64)> = group(&cohort, &SubjectGroup::Healthy)
        .into_iter()
        .map(forefoot_k)
        .collect();
    let dns: Vec<(f64, f64)> = group(&cohort, &SubjectGroup::DiabeticNeuropathic)
        .into_iter()
        .map(forefoot_k)
        .collect();
    for m in group(&cohort, &SubjectGroup::DiabeticNeuropathic) {
        let f = m.stiffness.multipliers.forefoot;
        assert!(
            (1.5..4.0).contains(&f),
            "forefoot factor {f}: +50 % to +300 %"
        );
        assert_eq!(m.stiffness.multipliers.heel, 1.0);
    }
    let mean = |v: &[(f64, f64)], i: usize| {
        v.iter()
            .map(|x| if i == 0 { x.0 } else { x.1 })
            .sum::<f64>()
            / v.len() as f64
    };
    // Drawn factors of at least 1.5 (mean 2.75) against a subject spread of 15 %: the group
    // means differ by far more than their spread.
    assert!(mean(&dns, 0) > 1.5 * mean(&hs, 0));
    assert!(mean(&dns, 1) < 0.9 * mean(&hs, 1));
}

#[test]
fn cohorts_are_seeded() {
    let a = generate_cohort(&drawn(), 1).unwrap();
    let b = generate_cohort(&drawn(), 1).unwrap();
    let c = generate_cohort(&drawn(), 2).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    let seeds: std::collections::HashSet<u64> = a.iter().map(|m| m.seed).collect();
    assert_eq!(seeds.len(), a.len(), "each trial its own noise seed");
}
