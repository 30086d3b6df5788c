//! The personal sole: a synthetic foot whose plantar relief is not the parametric sole's (a
//! higher arch, lower first head and hallux, higher lateral heads), diagnosed on the generic
//! sole and on the personal one ([`SoleShape`]).

mod suite;

use glam::DVec2;
use stancelab_core::geometry::{ReliefMap, Side};
use stancelab_diagnose::{DiagnoseOptions, Effect, SoleShape};

/// The hidden relief of a foot of `length_m` x `width_m` on `side`: Gaussian bumps (m) at
/// normalised `(x / length, y_medial / width)` with SD 5 % of the length.
fn hidden_relief(side: Side, length_m: f64, width_m: f64) -> ReliefMap {
    let bumps = [
        (0.45, 0.25, 0.004),
        (0.72, 0.27, -0.002),
        (0.90, 0.23, -0.002),
        (0.66, -0.40, 0.0015),
    ];
    let mut r = ReliefMap::covering(
        DVec2::new(0.0, -0.6 * width_m),
        DVec2::new(length_m, 0.6 * width_m),
        0.004,
    )
    .unwrap();
    let medial = if side == Side::Right { 1.0 } else { -1.0 };
    let sd = 0.05 * length_m;
    for i in 0..r.heights_m.len() {
        let p = r.node_m(i);
        r.heights_m[i] = bumps
            .iter()
            .map(|(u, v, h)| {
                let c = DVec2::new(u * length_m, medial * v * width_m);
                h * libm::exp(-(p - c).length_squared() / (2.0 * sd * sd))
            })
            .sum();
    }
    r
}

fn case(hidden: Vec<Effect>) -> (suite::Case, ReliefMap) {
    let subject = suite::SUBJECTS[0];
    let relief = hidden_relief(subject.side, subject.length_m, subject.width_m);
    let case = suite::Case {
        subject,
        noise_pa: suite::NOISE_PA[0],
        hidden,
    };
    (case, relief)
}

fn options(sole: SoleShape) -> DiagnoseOptions {
    DiagnoseOptions {
        sole,
        ..DiagnoseOptions::default()
    }
}

/// On the generic sole the foot's own relief leaves a misfit well above what the truth leaves.
/// The personal relief names nothing, closes at least 80 % of the gap to the truth over the
/// whole stance's held-out frames and from foot flat to heel rise (20-75 % of stance; 99 % and
/// 98 % when this was written: 1.62 -> 0.93 kPa against the truth's 0.92), and lowers the
/// fitted sole where the hidden relief does (first head and hallux, by 2 mm: -2.1 and -2.5 mm
/// fitted) against where it raises it (the lateral heads, 1.5 mm: 1.4 fitted).
#[test]
fn a_personal_relief_fits_a_foot_that_is_not_the_parametric_one() {
    let (case, relief) = case(vec![]);
    let generic =
        suite::run_with_relief(&case, &options(SoleShape::Generic), Some(&relief)).unwrap();
    let personal =
        suite::run_with_relief(&case, &options(SoleShape::Personalised), Some(&relief)).unwrap();
    let truth = personal.truth_rmse_kpa;
    let g = generic.diagnosis.base.rmse_held_out_kpa;
    let d = &personal.diagnosis;
    let p = d.personalised.as_ref().expect("a personal sole");
    let [mid_generic, mid_personal, mid_truth] = personal.mid_stance_rmse_kpa;
    let fitted = p.model.relief.as_ref().expect("a fitted relief");
    let s = case.subject;
    let medial = if s.side == Side::Right { 1.0 } else { -1.0 };
    let at = |u: f64, v: f64| fitted.height_m(DVec2::new(u * s.length_m, medial * v * s.width_m));
    let (head, hallux, lateral) = (at(0.72, 0.27), at(0.90, 0.23), at(0.66, -0.40));
    println!(
        "held-out RMSE kPa: generic {g:.2}, personal {:.2}, truth {truth:.2}; 20-75 % of stance: generic {mid_generic:.2}, personal {mid_personal:.2}, truth {mid_truth:.2}; fitted relief mm: first head {:.2}, hallux {:.2}, lateral heads {:.2}",
        p.rmse_held_out_kpa,
        head * 1e3,
        hallux * 1e3,
        lateral * 1e3
    );
    assert!(g > 1.5 * truth, "generic {g} vs truth {truth}");
    let closed = (g - p.rmse_held_out_kpa) / (g - truth);
    assert!(closed > 0.8, "held-out gap closed {closed}");
    assert!(
        mid_generic > 1.5 * mid_truth,
        "generic {mid_generic} vs truth {mid_truth}"
    );
    let closed = (mid_generic - mid_personal) / (mid_generic - mid_truth);
    assert!(closed > 0.8, "mid-stance gap closed {closed}");
    assert!(d.steps.is_empty(), "named {:?}", personal.named());
    assert!(
        lateral > head + 5e-4 && lateral > hallux + 5e-4,
        "head {head}, hallux {hallux}, lateral {lateral}"
    );
}

/// A hidden sensor blur on that foot is still named first on the personal sole: the static
/// relief does not take up a per-frame spread. (Named alone when this was written, final 1.07
/// against the truth's 1.05 kPa; an earlier relief fit left a residual that a spurious
/// thickness-stiffness took up after the blur.)
#[test]
fn an_effect_on_a_personal_foot_is_still_named() {
    let (case, relief) = case(vec![Effect::SensorBlur]);
    let o =
        suite::run_with_relief(&case, &options(SoleShape::Personalised), Some(&relief)).unwrap();
    println!(
        "named {:?}, final {:.2} vs truth {:.2} kPa",
        o.named(),
        o.diagnosis.final_calibration.rmse_held_out_kpa,
        o.truth_rmse_kpa
    );
    assert_eq!(
        o.named().first(),
        Some(&Effect::SensorBlur),
        "named {:?}",
        o.named()
    );
}
