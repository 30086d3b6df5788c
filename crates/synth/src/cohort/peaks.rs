//! Per-subject peak-pressure targets drawn from seed 000_fd93c816cbd773c1.txt Table 1, and the
//! calibration of each subject's roll-over and midfoot stiffness to reach them.

use serde::{Deserialize, Serialize};

use stancelab_core::gait::RollOver;

use crate::error::SynthError;
use crate::rng::Rng;
use crate::subarea::SubareaPeaks;
use crate::synthesize::synthesize;
use crate::truth::TruthModel;

/// Mean and SD over ten subjects of the largest measured pressure per subarea, Pa
/// (seed 000 Table 1, "Pmax").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupPeaks {
    /// Whole foot (mean, SD), Pa.
    pub foot_pa: (f64, f64),
    /// Forefoot (mean, SD), Pa.
    pub forefoot_pa: (f64, f64),
    /// Midfoot (mean, SD), Pa.
    pub midfoot_pa: (f64, f64),
    /// Hindfoot (mean, SD), Pa.
    pub hindfoot_pa: (f64, f64),
}

/// Healthy subjects, seed 000 Table 1: 249.5 +- 6.0, 232.1 +- 21.8, 216.2 +- 36.4,
/// 208.8 +- 20.8 kPa.
pub const HEALTHY_PEAKS: GroupPeaks = GroupPeaks {
    foot_pa: (249.5e3, 6.0e3),
    forefoot_pa: (232.1e3, 21.8e3),
    midfoot_pa: (216.2e3, 36.4e3),
    hindfoot_pa: (208.8e3, 20.8e3),
};

/// Diabetic neuropathic subjects, seed 000 Table 1: 248.6 +- 8.3, 239.9 +- 19.4,
/// 213.4 +- 27.2, 203.5 +- 23.2 kPa.
pub const DIABETIC_PEAKS: GroupPeaks = GroupPeaks {
    foot_pa: (248.6e3, 8.3e3),
    forefoot_pa: (239.9e3, 19.4e3),
    midfoot_pa: (213.4e3, 27.2e3),
    hindfoot_pa: (203.5e3, 23.2e3),
};

/// The whole-foot peak is the largest subarea peak, so no subarea target may exceed it; a
/// subarea drawn within this of the foot target becomes the foot's peak subarea, Pa.
const PEAK_GAP_PA: f64 = 2e3;

/// Draws one target per subject: a whole-foot peak with the table's mean and SD (standardised
/// scores), subarea peaks with the table's mean and SD capped `PEAK_GAP_PA` below it, and the
/// subarea closest to its cap raised to the foot peak (the foot's peak lies in some subarea).
/// Capping moves the subarea statistics a little (printed by `examples/cohort_table1.rs`).
pub(super) fn draw_targets(
    rng: &mut Rng,
    n: usize,
    table: &GroupPeaks,
    standardised: impl Fn(&mut Rng, usize) -> Vec<f64>,
) -> Vec<SubareaPeaks> {
    let foot = standardised(rng, n);
    let fore = standardised(rng, n);
    let mid = standardised(rng, n);
    let hind = standardised(rng, n);
    let at = |(mean, sd): (f64, f64), z: f64| mean + sd * z;
    (0..n)
        .map(|i| {
            let foot_pa = at(table.foot_pa, foot[i]);
            let mut sub = [
                at(table.forefoot_pa, fore[i]),
                at(table.midfoot_pa, mid[i]),
                at(table.hindfoot_pa, hind[i]),
            ];
            let top = (0..3)
                .max_by(|&a, &b| sub[a].total_cmp(&sub[b]))
                .unwrap_or(0);
            for (k, value) in sub.iter_mut().enumerate() {
                *value = if k == top {
                    foot_pa
                } else {
                    value.min(foot_pa - PEAK_GAP_PA)
                };
            }
            SubareaPeaks {
                foot_pa,
                forefoot_pa: sub[0],
                midfoot_pa: sub[1],
                hindfoot_pa: sub[2],
            }
        })
        .collect()
}

/// Hindfoot peak change per unit of heel-contact fraction, Pa (measured on the healthy
/// default: 273.5 kPa at 0.02, 186.8 kPa at 0.12).
const HINDFOOT_PA_PER_HEEL_CONTACT: f64 = -8.7e5;
/// Exponent of the midfoot peak in the midfoot stiffness multiplier (healthy default: 137.7,
/// 225.1 and 366.2 kPa at 1, 2 and 4).
const MIDFOOT_EXPONENT: f64 = 0.7;
/// Forefoot CoP fractions tried, coarse then refined by `FOREFOOT_REFINE` either side of the
/// best: the forefoot peak is not monotone in it (it moves between the heads, the crease and
/// the hallux), so the calibration searches rather than steps.
const FOREFOOT_COARSE: [f64; 6] = [0.62, 0.67, 0.72, 0.77, 0.82, 0.86];
const FOREFOOT_REFINE: f64 = 0.02;
/// A forefoot miss above this (relative) after the search also tries these toe-off CoP width
/// fractions (less medial push-off), each with three forefoot fractions.
const FOREFOOT_GOOD_ENOUGH: f64 = 0.03;
const TOE_OFF_MEDIAL_ALTERNATIVES: [f64; 2] = [0.05, -0.05];
/// A forefoot miss above this (relative) after that gets a sweep of forefoot fractions
/// 0.74, 0.75, ... 0.85.
const FOREFOOT_FAR: f64 = 0.08;
const FOREFOOT_FINE_FROM: f64 = 0.74;
const FOREFOOT_FINE_STEPS: usize = 11;
/// Still that far off after the sweep: heel off this much later (stance fraction) with the toe-off
/// CoP at this fraction of foot length, over the coarse forefoot fractions.
const LATE_HEEL_OFF: f64 = 0.08;
const LATE_TOE_OFF: f64 = 0.95;

fn relative_miss(peak: f64, target: f64) -> f64 {
    (peak / target - 1.0).abs()
}

/// The noiseless 5 mm peaks of `model`'s synthetic trial.
fn peaks_of(model: &TruthModel) -> Result<SubareaPeaks, SynthError> {
    Ok(synthesize(model, 0)?.1.noiseless.peaks)
}

/// Calibrates one subject towards `target` and returns the peaks reached.
///
/// # Behavior
/// Hindfoot: the heel-contact point of the roll-over (a steeper heel strike lands further back
/// on the rounded heel and concentrates the loading-response force), Newton steps with the
/// measured slope [`HINDFOOT_PA_PER_HEEL_CONTACT`], and the heel-strike angle set to match it
/// (18 degrees at 6 %, 1 degree per 1 % of length further back). Midfoot: the midfoot
/// stiffness multiplier, power-law steps. Forefoot: the CoP over the metatarsal heads after heel
/// off, searched over a few values. Stiffness everywhere else (so the diabetic forefoot factor)
/// is left as drawn. At most `iterations` evaluations for hind- and midfoot, then eight for
/// the forefoot, six more with a less medial push-off when the forefoot is still more than
/// 3 % off, and twelve then six more (a later heel off) when it is still more than 8 % off.
pub(super) fn calibrate(
    model: &mut TruthModel,
    target: &SubareaPeaks,
    iterations: usize,
) -> Result<SubareaPeaks, SynthError> {
    let mut peaks = peaks_of(model)?;
    for _ in 0..iterations {
        let hind_ok = relative_miss(peaks.hindfoot_pa, target.hindfoot_pa) < 0.02;
        let mid_ok = relative_miss(peaks.midfoot_pa, target.midfoot_pa) < 0.03;
        if hind_ok && mid_ok {
            break;
        }
        let roll = &mut model.walking.roll_over;
        roll.heel_contact_fraction = (roll.heel_contact_fraction
            + (target.hindfoot_pa - peaks.hindfoot_pa) / HINDFOOT_PA_PER_HEEL_CONTACT)
            .clamp(0.0, 0.16);
        let m = &mut model.stiffness.multipliers.midfoot;
        if peaks.midfoot_pa > 0.0 {
            *m = (*m * libm::pow(target.midfoot_pa / peaks.midfoot_pa, 1.0 / MIDFOOT_EXPONENT))
                .clamp(0.3, 8.0);
        }
        peaks = peaks_of(model)?;
    }
    let heel_contact = model.walking.roll_over.heel_contact_fraction;
    model.walking.heel_strike_angle_rad = (18.0 + (0.06 - heel_contact) * 100.0)
        .clamp(8.0, 28.0)
        .to_radians();

    let drawn = model.walking.roll_over;
    // (miss, roll-over tried, peaks reached)
    let mut best = (f64::INFINITY, drawn, peaks);
    let with = |x: f64, y: f64, late: bool| RollOver {
        forefoot_fraction: x,
        toe_off_medial_fraction: y,
        heel_off_fraction: if late {
            (drawn.heel_off_fraction + LATE_HEEL_OFF).min(0.75)
        } else {
            drawn.heel_off_fraction
        },
        toe_off_fraction: if late {
            LATE_TOE_OFF
        } else {
            drawn.toe_off_fraction
        },
        ..drawn
    };
    for pass in 0..5 {
        let (x0, y0) = (best.1.forefoot_fraction, best.1.toe_off_medial_fraction);
        let candidates: Vec<RollOver> = match pass {
            0 => FOREFOOT_COARSE
                .iter()
                .map(|&x| with(x, drawn.toe_off_medial_fraction, false))
                .collect(),
            1 => vec![
                with(x0 - FOREFOOT_REFINE, y0, false),
                with(x0 + FOREFOOT_REFINE, y0, false),
            ],
            // Still off: also move the push-off CoP towards the lesser toes.
            2 if best.0 > FOREFOOT_GOOD_ENOUGH => [-FOREFOOT_REFINE, 0.0, FOREFOOT_REFINE]
                .iter()
                .flat_map(|dx| TOE_OFF_MEDIAL_ALTERNATIVES.map(|y| with(x0 + dx, y, false)))
                .collect(),
            // Far off (a very stiff diabetic forefoot): a fine sweep over the late CoP ...
            3 if best.0 > FOREFOOT_FAR => (0..=FOREFOOT_FINE_STEPS)
                .map(|k| with(FOREFOOT_FINE_FROM + 0.01 * k as f64, y0, false))
                .collect(),
            // ... and a later heel off with a push-off further onto the hallux.
            4 if best.0 > FOREFOOT_FAR => {
                FOREFOOT_COARSE.iter().map(|&x| with(x, y0, true)).collect()
            }
            _ => Vec::new(),
        };
        for roll_over in candidates {
            model.walking.roll_over = roll_over;
            let p = peaks_of(model)?;
            let miss = relative_miss(p.forefoot_pa, target.forefoot_pa);
            if miss < best.0 {
                best = (miss, roll_over, p);
            }
        }
    }
    model.walking.roll_over = best.1;
    Ok(best.2)
}
