//! The four stance instants of seed 000_fd93c816cbd773c1.txt, section 2.3 (after Gefen et al. 2000).

use serde::{Deserialize, Serialize};
use stancelab_trial::StanceEvents;

use crate::{CompareError, StanceInterval};

/// One of the four instants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Instant {
    /// Initial contact: 1 % of stance.
    #[serde(rename = "IC")]
    InitialContact,
    /// Loading response: first peak of the hindfoot vertical force.
    #[serde(rename = "LR")]
    LoadingResponse,
    /// Midstance: lowest foot markers.
    #[serde(rename = "MS")]
    Midstance,
    /// Push off: peak of the forefoot vertical force.
    #[serde(rename = "PO")]
    PushOff,
}

impl Instant {
    /// In stance order.
    pub const ALL: [Instant; 4] = [
        Instant::InitialContact,
        Instant::LoadingResponse,
        Instant::Midstance,
        Instant::PushOff,
    ];

    /// `IC`, `LR`, `MS` or `PO`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::InitialContact => "IC",
            Self::LoadingResponse => "LR",
            Self::Midstance => "MS",
            Self::PushOff => "PO",
        }
    }
}

/// How midstance was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MidstanceMethod {
    /// Seed 000: the minimum height of the foot markers (their mean height) between LR and PO.
    MarkerHeight,
    /// Without markers: the minimum of the total vertical force between LR and PO and within the middle
    /// half of stance (25-75 %; the whole LR-PO span if they leave none): the valley between the two force
    /// peaks, where the body passes over the flat foot. Only a local minimum at least
    /// [`MIN_INSTANT_GAP_FRACTION`] of stance from LR and PO counts.
    ForceValley,
    /// Without markers and without a force valley (an in-shoe insole whose total force rises from heel
    /// strike to push-off, as in the Tekscan F-Scan file of shared/data/real): halfway between LR and PO.
    LrPoMidpoint,
}

/// Least separation of MS from LR and from PO without markers, fraction of stance (at least one sample):
/// at the F-Scan's 31 Hz a valley search bounded only by LR + 1 put MS one sample after LR, on the
/// shoulder of the hindfoot peak rather than in a valley.
pub const MIN_INSTANT_GAP_FRACTION: f64 = 0.1;

/// How LR and PO were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakMethod {
    /// Seed 000: hindfoot and forefoot forces from the region masks.
    RegionalForces,
    /// Without regional forces (a force plate alone): LR the total force's peak in the first half of
    /// stance, PO its peak in the second half.
    TotalForcePeaks,
}

/// The series instants are found from, one value per sample of the same clock.
#[derive(Clone, Copy, Debug, Default)]
pub struct InstantInputs<'a> {
    /// Total vertical force, N.
    pub total_force_n: &'a [f64],
    /// Hindfoot vertical force, N (from [`crate::area_force_series_n`]).
    pub hindfoot_force_n: Option<&'a [f64]>,
    /// Forefoot vertical force, N.
    pub forefoot_force_n: Option<&'a [f64]>,
    /// Mean height of the foot markers, m (NaN where unseen).
    pub foot_marker_height_m: Option<&'a [f64]>,
}

/// The instants of one stance, as sample indices of the series they were found in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StanceInstants {
    /// Initial contact.
    pub initial_contact: usize,
    /// Loading response.
    pub loading_response: usize,
    /// Midstance.
    pub midstance: usize,
    /// Push off.
    pub push_off: usize,
    /// How LR and PO were found.
    pub peak_method: PeakMethod,
    /// How MS was found.
    pub midstance_method: MidstanceMethod,
}

impl StanceInstants {
    /// The sample index of `instant`.
    #[must_use]
    pub fn frame(&self, instant: Instant) -> usize {
        match instant {
            Instant::InitialContact => self.initial_contact,
            Instant::LoadingResponse => self.loading_response,
            Instant::Midstance => self.midstance,
            Instant::PushOff => self.push_off,
        }
    }

    /// As trial events, with sample `i` at `start_time_s + i / rate_hz`, s.
    #[must_use]
    pub fn to_events(&self, rate_hz: f64, start_time_s: f64) -> StanceEvents {
        let t = |i: usize| Some(start_time_s + i as f64 / rate_hz);
        StanceEvents {
            side: None,
            initial_contact_s: t(self.initial_contact),
            loading_response_s: t(self.loading_response),
            midstance_s: t(self.midstance),
            push_off_s: t(self.push_off),
        }
    }
}

/// First index of the largest value of `series[range]` (NaN skipped).
fn argmax(series: &[f64], range: std::ops::Range<usize>) -> Option<usize> {
    extreme(series, range, |a, b| a > b)
}

fn argmin(series: &[f64], range: std::ops::Range<usize>) -> Option<usize> {
    extreme(series, range, |a, b| a < b)
}

fn extreme(
    series: &[f64],
    range: std::ops::Range<usize>,
    better: impl Fn(f64, f64) -> bool,
) -> Option<usize> {
    series
        .get(range.clone())?
        .iter()
        .enumerate()
        .filter(|(_, v)| !v.is_nan())
        .fold(None, |best: Option<(usize, f64)>, (i, &v)| match best {
            Some((_, b)) if !better(v, b) => best,
            _ => Some((i, v)),
        })
        .map(|(i, _)| range.start + i)
}

/// The total force's valley between `lr` and `po`: the lowest sample at least
/// [`MIN_INSTANT_GAP_FRACTION`] of stance from both, inside the middle half of stance when that leaves
/// samples (right after a heel-strike transient an insole's total force can dip below its midstance
/// valley), and a local minimum (not lower on either side); `None` when there is none.
fn force_valley(total: &[f64], first: usize, len: usize, lr: usize, po: usize) -> Option<usize> {
    let gap = ((MIN_INSTANT_GAP_FRACTION * len as f64).round() as usize).max(1);
    let span = (lr + gap)..po.saturating_sub(gap - 1).max(lr + gap);
    let middle_half = (first + len / 4).max(span.start)..(first + 3 * len / 4).min(span.end);
    let valley = argmin(total, middle_half).or_else(|| argmin(total, span))?;
    let value = *total.get(valley)?;
    let not_lower = |k: Option<usize>| {
        k.and_then(|k| total.get(k))
            .is_none_or(|&v| v.is_nan() || v >= value)
    };
    (not_lower(valley.checked_sub(1)) && not_lower(Some(valley + 1))).then_some(valley)
}

/// Finds IC, LR, MS and PO of `stance` (seed 000 section 2.3).
///
/// # Behavior
/// - IC: the sample at 1 % of stance, `first + round(0.01 (len - 1))`.
/// - LR: the peak of the hindfoot force over stance; PO: the peak of the forefoot force after LR. Without
///   regional forces, the total force's peaks in the first and second half ([`PeakMethod`]).
/// - MS: the lowest mean foot-marker height strictly between LR and PO; without markers (or if they are
///   unseen there), the valley of the total force between LR and PO in the middle half of stance
///   ([`MidstanceMethod::ForceValley`]), or, when the force has no valley there, halfway between LR and PO
///   ([`MidstanceMethod::LrPoMidpoint`]).
///
/// Ties go to the earliest sample.
///
/// # Errors
/// [`CompareError::Stance`] for an interval outside the series or shorter than 8 samples;
/// [`CompareError::Length`] when a series is shorter than the interval needs;
/// [`CompareError::InstantOrder`] when the instants are not strictly IC < LR < MS < PO (a stance without a
/// heel strike, or regional masks swapped).
pub fn detect_instants(
    inputs: &InstantInputs,
    stance: &StanceInterval,
) -> Result<StanceInstants, CompareError> {
    let (first, end) = (stance.first, stance.end);
    const MIN_SAMPLES: usize = 8;
    if end > inputs.total_force_n.len() || end < first + MIN_SAMPLES {
        return Err(CompareError::Stance {
            first,
            end,
            reason: format!(
                "needs at least {MIN_SAMPLES} samples inside a series of {}",
                inputs.total_force_n.len()
            ),
        });
    }
    for (what, series) in [
        ("hindfoot_force_n", inputs.hindfoot_force_n),
        ("forefoot_force_n", inputs.forefoot_force_n),
        ("foot_marker_height_m", inputs.foot_marker_height_m),
    ] {
        if let Some(series) = series {
            if series.len() < end {
                return Err(CompareError::Length {
                    what,
                    got: series.len(),
                    expected: end,
                    hint: "give one value per sample of the total force series",
                });
            }
        }
    }
    let len = end - first;
    let initial_contact = first + (0.01 * (len - 1) as f64).round() as usize;
    let middle = first + len / 2;
    let none = |what: &'static str| CompareError::Stance {
        first,
        end,
        reason: format!("{what} is NaN throughout"),
    };
    let (loading_response, push_off, peak_method) =
        match (inputs.hindfoot_force_n, inputs.forefoot_force_n) {
            (Some(hind), Some(fore)) => {
                let lr = argmax(hind, first..end).ok_or_else(|| none("the hindfoot force"))?;
                let po = argmax(fore, (lr + 1).min(end)..end).unwrap_or(lr);
                (lr, po, PeakMethod::RegionalForces)
            }
            _ => {
                let total = inputs.total_force_n;
                let lr = argmax(total, first..middle).ok_or_else(|| none("the total force"))?;
                let po = argmax(total, middle..end).ok_or_else(|| none("the total force"))?;
                (lr, po, PeakMethod::TotalForcePeaks)
            }
        };
    let between = (loading_response + 1)..push_off.max(loading_response + 1);
    let by_markers = inputs
        .foot_marker_height_m
        .and_then(|h| argmin(h, between.clone()));
    let (midstance, midstance_method) = match by_markers {
        Some(ms) => (ms, MidstanceMethod::MarkerHeight),
        None => match force_valley(inputs.total_force_n, first, len, loading_response, push_off) {
            Some(ms) => (ms, MidstanceMethod::ForceValley),
            None => (
                (loading_response + push_off) / 2,
                MidstanceMethod::LrPoMidpoint,
            ),
        },
    };
    let instants = StanceInstants {
        initial_contact,
        loading_response,
        midstance,
        push_off,
        peak_method,
        midstance_method,
    };
    if !(initial_contact < loading_response && loading_response < midstance && midstance < push_off)
    {
        return Err(CompareError::InstantOrder {
            ic: initial_contact,
            lr: loading_response,
            ms: midstance,
            po: push_off,
            hint: "the hindfoot force must peak before the forefoot force, with samples between them; check the foot frame's anterior direction and the masks",
        });
    }
    Ok(instants)
}
