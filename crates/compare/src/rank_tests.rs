//! The rank tests of seed 000_fd93c816cbd773c1.txt, section 2.4, over a cohort: Wilcoxon signed-rank of
//! simulated against measured peaks (paired by subject) and two-sided Mann-Whitney U between models and
//! between groups, at a 5 % significance level.

use serde::{Deserialize, Serialize};
use stancelab_stats::{mann_whitney_u, wilcoxon, MannWhitneyOptions, WilcoxonOptions};

use crate::{Area, CohortRecord, Instant};

/// Seed 000's significance level.
pub const SIGNIFICANCE_LEVEL: f64 = 0.05;

/// Which per-subject error a between-sample test compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorQuantity {
    /// Signed peak pressure error, % (Figure 5).
    PeakError,
    /// Signed AP location error, % (Figure 6).
    ApError,
    /// Signed ML location error, % (Figure 7).
    MlError,
}

impl ErrorQuantity {
    /// All three.
    pub const ALL: [ErrorQuantity; 3] = [Self::PeakError, Self::ApError, Self::MlError];

    fn of(self, record: &CohortRecord) -> Option<f64> {
        match self {
            Self::PeakError => Some(record.peak_error_pct),
            Self::ApError => record.ap_error_pct,
            Self::MlError => record.ml_error_pct,
        }
    }
}

/// A test's outcome; `p_value` is `None` when the test could not be computed (`note` says why, e.g. all
/// differences zero or an empty sample).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TestOutcome {
    /// SciPy's statistic (W = min(W+, W-) two-sided; U of the first sample).
    pub statistic: Option<f64>,
    /// Two-sided p-value.
    pub p_value: Option<f64>,
    /// `p_value < SIGNIFICANCE_LEVEL`.
    pub significant: bool,
    /// Sizes of the two samples (pairs twice for the signed-rank test).
    pub sizes: [usize; 2],
    /// Why there is no p-value, when there is none.
    pub note: Option<String>,
}

impl TestOutcome {
    fn from(result: Result<(f64, f64), stancelab_stats::StatsError>, sizes: [usize; 2]) -> Self {
        match result {
            Ok((statistic, p_value)) => Self {
                statistic: Some(statistic),
                p_value: Some(p_value),
                significant: p_value < SIGNIFICANCE_LEVEL,
                sizes,
                note: None,
            },
            Err(error) => Self {
                statistic: None,
                p_value: None,
                significant: false,
                sizes,
                note: Some(error.to_string()),
            },
        }
    }
}

/// Simulated against measured peaks of one group and model at an area and instant (Figure 5's squares).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignedRankTest {
    /// Group.
    pub group: String,
    /// Model.
    pub model: String,
    /// Area.
    pub area: Area,
    /// Instant.
    pub instant: Instant,
    /// The Wilcoxon signed-rank test (SciPy defaults: zero differences dropped, exact when small).
    pub outcome: TestOutcome,
}

/// Two samples of one error quantity compared at an area and instant: between two models within a
/// group (Figures 5-7's asterisks) or between two groups within a model (triangles).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RankSumTest {
    /// The error compared.
    pub quantity: ErrorQuantity,
    /// Area.
    pub area: Area,
    /// Instant.
    pub instant: Instant,
    /// What is held fixed: the group (between models) or the model (between groups).
    pub within: String,
    /// First sample's model or group.
    pub first: String,
    /// Second sample's model or group.
    pub second: String,
    /// The two-sided Mann-Whitney U test (SciPy defaults).
    pub outcome: TestOutcome,
}

/// All tests of a cohort.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StudyTests {
    /// Simulated vs measured peaks, per group, model, area and instant.
    pub simulated_vs_measured: Vec<SignedRankTest>,
    /// Between models, per group, quantity, area and instant.
    pub between_models: Vec<RankSumTest>,
    /// Between groups, per model, quantity, area and instant.
    pub between_groups: Vec<RankSumTest>,
}

fn unique<T: PartialEq + Clone>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut seen = Vec::new();
    for item in items {
        if !seen.contains(&item) {
            seen.push(item);
        }
    }
    seen
}

/// Runs seed 000's tests over `records` (every pair of models and every pair of groups).
#[must_use]
pub fn study_tests(records: &[CohortRecord]) -> StudyTests {
    let groups = unique(records.iter().map(|r| r.group.clone()));
    let models = unique(records.iter().map(|r| r.model.clone()));
    let keys = unique(records.iter().map(|r| (r.area, r.instant)));
    let select = |area: Area, instant: Instant, group: &str, model: &str| -> Vec<&CohortRecord> {
        records
            .iter()
            .filter(|r| {
                r.area == area && r.instant == instant && r.group == group && r.model == model
            })
            .collect()
    };
    let sample = |rs: &[&CohortRecord], q: ErrorQuantity| -> Vec<f64> {
        rs.iter().filter_map(|r| q.of(r)).collect()
    };
    let rank_sum = |x: &[f64], y: &[f64]| {
        TestOutcome::from(
            mann_whitney_u(x, y, MannWhitneyOptions::default()).map(|r| (r.statistic, r.p_value)),
            [x.len(), y.len()],
        )
    };
    let mut tests = StudyTests::default();
    for &(area, instant) in &keys {
        for group in &groups {
            for model in &models {
                let rs = select(area, instant, group, model);
                if rs.is_empty() {
                    continue;
                }
                let simulated: Vec<f64> = rs.iter().map(|r| r.simulated_peak_kpa).collect();
                let measured: Vec<f64> = rs.iter().map(|r| r.measured_peak_kpa).collect();
                tests.simulated_vs_measured.push(SignedRankTest {
                    group: group.clone(),
                    model: model.clone(),
                    area,
                    instant,
                    outcome: TestOutcome::from(
                        wilcoxon(&simulated, &measured, WilcoxonOptions::default())
                            .map(|r| (r.statistic, r.p_value)),
                        [rs.len(), rs.len()],
                    ),
                });
            }
        }
        for quantity in ErrorQuantity::ALL {
            for (within, pairs, is_models) in [(&groups, &models, true), (&models, &groups, false)]
            {
                for fixed in within {
                    for (i, a) in pairs.iter().enumerate() {
                        for b in pairs.iter().skip(i + 1) {
                            let (ra, rb) = if is_models {
                                (
                                    select(area, instant, fixed, a),
                                    select(area, instant, fixed, b),
                                )
                            } else {
                                (
                                    select(area, instant, a, fixed),
                                    select(area, instant, b, fixed),
                                )
                            };
                            if ra.is_empty() || rb.is_empty() {
                                continue;
                            }
                            let test = RankSumTest {
                                quantity,
                                area,
                                instant,
                                within: fixed.clone(),
                                first: a.clone(),
                                second: b.clone(),
                                outcome: rank_sum(&sample(&ra, quantity), &sample(&rb, quantity)),
                            };
                            if is_models {
                                tests.between_models.push(test);
                            } else {
                                tests.between_groups.push(test);
                            }
                        }
                    }
                }
            }
        }
    }
    tests
}
