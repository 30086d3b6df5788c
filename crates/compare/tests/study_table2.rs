//! Cohort summaries: Table 2 of seed 000 from per-subject errors, the boxes of Figures 5-7, and the rank
//! tests, on hand-made cohorts whose answers are known.

use stancelab_compare::{
    error_boxes, study_tests, Area, CohortRecord, ErrorQuantity, Instant, Subarea, Table2,
};

fn record(
    subject: usize,
    group: &str,
    model: &str,
    area: Area,
    instant: Instant,
    error: f64,
) -> CohortRecord {
    CohortRecord {
        subject: format!("S{subject:02}"),
        group: group.to_owned(),
        model: model.to_owned(),
        instant,
        area,
        measured_peak_kpa: 250.0,
        simulated_peak_kpa: 250.0 + 2.5 * error,
        peak_error_pct: error,
        ap_error_pct: Some(0.5 * error),
        ml_error_pct: None,
    }
}

#[test]
fn small_cohort_gives_exact_mean_min_max() {
    // Signed errors; Table 2 summarises their absolute values.
    let records = vec![
        record(1, "HS", "DEM", Area::Foot, Instant::LoadingResponse, -10.0),
        record(2, "HS", "DEM", Area::Foot, Instant::LoadingResponse, 20.0),
        record(3, "HS", "DEM", Area::Foot, Instant::LoadingResponse, 30.0),
        record(1, "HS", "FEM", Area::Foot, Instant::LoadingResponse, 40.0),
        record(1, "HS", "DEM", Area::Foot, Instant::Midstance, -4.0),
        record(2, "HS", "DEM", Area::Foot, Instant::Midstance, 8.0),
    ];
    let table = Table2::from_records(&records);
    assert_eq!(table.groups, ["HS"]);
    assert_eq!(table.models, ["DEM", "FEM"]);
    assert_eq!(table.rows.len(), 2);
    let lr = table
        .cell(Area::Foot, Instant::LoadingResponse, "HS", "DEM")
        .expect("cell");
    assert_eq!(
        (lr.mean_pct, lr.min_pct, lr.max_pct, lr.count),
        (20.0, 10.0, 30.0, 3)
    );
    let fem = table
        .cell(Area::Foot, Instant::LoadingResponse, "HS", "FEM")
        .expect("cell");
    assert_eq!(
        (fem.mean_pct, fem.min_pct, fem.max_pct, fem.count),
        (40.0, 40.0, 40.0, 1)
    );
    let ms = table
        .cell(Area::Foot, Instant::Midstance, "HS", "DEM")
        .expect("cell");
    assert_eq!((ms.mean_pct, ms.min_pct, ms.max_pct), (6.0, 4.0, 8.0));
    assert!(table
        .cell(Area::Foot, Instant::Midstance, "HS", "FEM")
        .is_none());
    // Average row: DEM over its two rows, FEM over its one.
    let dem = &table.average[0];
    assert_eq!(
        (
            dem.model.as_str(),
            dem.mean_pct,
            dem.min_pct,
            dem.max_pct,
            dem.count
        ),
        ("DEM", 13.0, 7.0, 19.0, 2)
    );
    assert_eq!(table.average[1].mean_pct, 40.0);

    let boxes = error_boxes(&records);
    assert_eq!(boxes.len(), 3);
    let b = &boxes[0];
    assert_eq!(b.subjects, ["S01", "S02", "S03"]);
    assert_eq!(b.peak_error_pct, [-10.0, 20.0, 30.0]);
    // NumPy percentile (linear) of [-10, 20, 30]: q1 = 5, median 20, q3 = 25.
    let five = b.peak_summary.expect("summary");
    assert_eq!(
        (five.min, five.q1, five.median, five.q3, five.max),
        (-10.0, 5.0, 20.0, 25.0, 30.0)
    );
    assert_eq!(b.ap_summary.expect("ap").median, 10.0);
    assert!(b.ml_summary.is_none());
}

/// `shared/reference/dem_plantar_table2_abs_peak_error.csv`.
fn seed_table2() -> Vec<(String, String, Vec<f64>)> {
    let text = stancelab_testdata::shared_text("reference/dem_plantar_table2_abs_peak_error.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("area"))
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            let values = fields[2..]
                .iter()
                .map(|v| v.parse().expect("number"))
                .collect();
            (fields[0].to_owned(), fields[1].to_owned(), values)
        })
        .collect()
}

#[test]
fn a_cohort_built_on_seed_table_2_reproduces_it() {
    let columns = [("HS", "DEM"), ("HS", "FEM"), ("DNS", "DEM"), ("DNS", "FEM")];
    let area_of = |name: &str| match name {
        "foot" => Area::Foot,
        "forefoot" => Area::Subarea(Subarea::Forefoot),
        "midfoot" => Area::Subarea(Subarea::Midfoot),
        "hindfoot" => Area::Subarea(Subarea::Hindfoot),
        other => panic!("area {other}"),
    };
    let instant_of = |name: &str| {
        Instant::ALL
            .into_iter()
            .find(|i| i.name() == name)
            .unwrap_or_else(|| panic!("instant {name}"))
    };
    let table = seed_table2();
    let (rows, average): (Vec<_>, Vec<_>) =
        table.iter().partition(|(area, _, _)| area != "average");
    assert_eq!((rows.len(), average.len()), (10, 1));
    // Ten subjects per cell: one at the minimum, one at the maximum, eight at the value that makes the
    // mean; signs alternate (Table 2 reports absolute errors).
    let mut records = Vec::new();
    for (area, instant, values) in &rows {
        for (column, (group, model)) in columns.iter().enumerate() {
            let (mean, min, max) = (
                values[3 * column],
                values[3 * column + 1],
                values[3 * column + 2],
            );
            let rest = (10.0 * mean - min - max) / 8.0;
            assert!(
                min <= rest && rest <= max,
                "{area} {instant} {group} {model}: {rest}"
            );
            let magnitudes = [min, max].into_iter().chain(std::iter::repeat_n(rest, 8));
            for (subject, magnitude) in magnitudes.enumerate() {
                let sign = if subject % 2 == 0 { 1.0 } else { -1.0 };
                records.push(record(
                    subject,
                    group,
                    model,
                    area_of(area),
                    instant_of(instant),
                    sign * magnitude,
                ));
            }
        }
    }
    let report = Table2::from_records(&records);
    assert_eq!(report.groups, ["HS", "DNS"]);
    assert_eq!(report.models, ["DEM", "FEM"]);
    assert_eq!(report.rows.len(), 10);
    for ((area, instant, values), row) in rows.iter().zip(&report.rows) {
        assert_eq!(
            (row.area, row.instant),
            (area_of(area), instant_of(instant))
        );
        for (column, summary) in row.columns.iter().enumerate() {
            assert_eq!(
                (summary.group.as_str(), summary.model.as_str()),
                columns[column]
            );
            // min and max are inputs, exact; the mean is rebuilt from a sum of ten: 1e-12 relative.
            assert_eq!(summary.min_pct, values[3 * column + 1]);
            assert_eq!(summary.max_pct, values[3 * column + 2]);
            assert!(
                (summary.mean_pct - values[3 * column]).abs() < 1e-12 * values[3 * column].max(1.0)
            );
            assert_eq!(summary.count, 10);
        }
    }
    // The published average row is the mean of the ten published rows, rounded to 2 decimals: within
    // 0.005 (half the last digit).
    let published = &average[0].2;
    for (column, summary) in report.average.iter().enumerate() {
        for (k, got) in [summary.mean_pct, summary.min_pct, summary.max_pct]
            .into_iter()
            .enumerate()
        {
            let want = published[3 * column + k];
            assert!(
                (got - want).abs() <= 0.005 + 1e-12,
                "average column {column}.{k}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn rank_tests_give_the_exact_p_values_of_known_samples() {
    let mut records = Vec::new();
    // HS-DEM overestimates every subject by a distinct amount: W = 0 of 10 pairs, exact two-sided
    // p = 2 / 2^10.
    for s in 0..10 {
        records.push(record(
            s,
            "HS",
            "DEM",
            Area::Foot,
            Instant::PushOff,
            1.0 + s as f64,
        ));
    }
    // Five HS-FEM errors all above the DEM's: U = 0; SciPy's auto method is exact below 8 values
    // per sample without ties: p = 2 / C(15, 5).
    for s in 0..5 {
        records.push(record(
            s,
            "HS",
            "FEM",
            Area::Foot,
            Instant::PushOff,
            20.0 + s as f64,
        ));
    }
    let tests = study_tests(&records);
    let dem = tests
        .simulated_vs_measured
        .iter()
        .find(|t| t.model == "DEM")
        .expect("DEM test");
    assert_eq!(dem.outcome.statistic, Some(0.0));
    assert!((dem.outcome.p_value.expect("p") - 2.0 / 1024.0).abs() < 1e-15);
    assert!(dem.outcome.significant);
    let between = tests
        .between_models
        .iter()
        .find(|t| t.quantity == ErrorQuantity::PeakError)
        .expect("between models");
    assert_eq!(
        (
            between.first.as_str(),
            between.second.as_str(),
            between.within.as_str()
        ),
        ("DEM", "FEM", "HS")
    );
    assert_eq!(between.outcome.statistic, Some(0.0));
    assert!((between.outcome.p_value.expect("p") - 2.0 / 3003.0).abs() < 1e-15);
    // ML errors are all missing: the test cannot run and says why.
    let ml = tests
        .between_models
        .iter()
        .find(|t| t.quantity == ErrorQuantity::MlError)
        .expect("ml");
    assert_eq!(ml.outcome.p_value, None);
    assert!(
        ml.outcome
            .note
            .as_deref()
            .is_some_and(|n| n.contains("empty")),
        "{:?}",
        ml.outcome.note
    );
    // One group only: no between-group test.
    assert!(tests.between_groups.is_empty());
}
