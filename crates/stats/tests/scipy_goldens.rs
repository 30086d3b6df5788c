//! Peer check against SciPy: `tests/peer/scipy/goldens.json`, written by
//! `tests/peer/scipy/make_goldens.py` (SciPy 1.17.1; the version is in the file).
//!
//! Tolerances:
//! - statistic: 1e-12 absolute. Rank sums are sums of multiples of 1/2, exact in both programs.
//! - p-value from a counted null distribution (exact, permutation): within 1e-12 relative of the
//!   exact rational (`p_exact`, Python integers), and within 1e-9 relative of SciPy's float, plus
//!   an absolute 1e-15: SciPy's `WilcoxonDistribution.sf` computes a small upper tail as
//!   `1 - cdf`, which carries an absolute error of a few 1e-16 (seen in the goldens: its p-values
//!   differ from `p_exact` by up to that much, tens of percent of a 1e-15 p-value).
//! - asymptotic p-value: 1e-9 relative. Same formulas; only `erfc` implementations differ (~1e-15).
//! - z: 1e-12 absolute.

use serde_json::Value;
use stancelab_stats::{
    mann_whitney_u, normal_cdf, normal_sf, wilcoxon, wilcoxon_differences, Alternative,
    MannWhitneyOptions, Method, WilcoxonOptions, ZeroMethod,
};

const STATISTIC_ABS: f64 = 1e-12;
const EXACT_REL: f64 = 1e-12;
const SCIPY_REL: f64 = 1e-9;
const SCIPY_ABS_COUNTED: f64 = 1e-15;
const Z_ABS: f64 = 1e-12;

fn goldens() -> Value {
    let text = stancelab_testdata::repo_text("tests/peer/scipy/goldens.json");
    serde_json::from_str(&text).expect("goldens.json is valid JSON")
}

fn floats(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .expect("an array of numbers")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect()
}

fn text<'a>(value: &'a Value, key: &str) -> &'a str {
    value[key]
        .as_str()
        .unwrap_or_else(|| panic!("`{key}` is a string"))
}

/// Largest deviations seen, printed with `--nocapture` for the report.
#[derive(Default, Debug)]
struct Deviations {
    checked: usize,
    statistic_abs: f64,
    p_rel_vs_scipy: f64,
    p_abs_vs_scipy: f64,
    p_rel_vs_exact: f64,
    z_abs: f64,
}

impl Deviations {
    fn check(
        &mut self,
        label: &str,
        ours: (f64, f64, Option<f64>),
        expected: &Value,
        counted: bool,
    ) {
        let (statistic, p_value, z) = ours;
        self.checked += 1;
        let scipy_statistic = expected["statistic"].as_f64().expect("statistic");
        let scipy_p = expected["p_value"].as_f64().expect("p_value");
        let ds = (statistic - scipy_statistic).abs();
        assert!(
            ds <= STATISTIC_ABS,
            "{label}: statistic {statistic} vs SciPy {scipy_statistic}"
        );
        self.statistic_abs = self.statistic_abs.max(ds);

        let dp = (p_value - scipy_p).abs();
        let allowed = SCIPY_REL * scipy_p + if counted { SCIPY_ABS_COUNTED } else { 0.0 };
        assert!(
            dp <= allowed,
            "{label}: p {p_value:e} vs SciPy {scipy_p:e} (|diff| {dp:e})"
        );
        self.p_abs_vs_scipy = self.p_abs_vs_scipy.max(dp);
        if scipy_p > 0.0 {
            self.p_rel_vs_scipy = self.p_rel_vs_scipy.max(dp / scipy_p);
        }

        if let Some(exact) = expected.get("p_exact").and_then(Value::as_f64) {
            assert!(
                counted,
                "{label}: SciPy counted the distribution but we approximated"
            );
            let rel = (p_value - exact).abs() / exact;
            assert!(
                rel <= EXACT_REL,
                "{label}: p {p_value:e} vs exact {exact:e} (rel {rel:e})"
            );
            self.p_rel_vs_exact = self.p_rel_vs_exact.max(rel);
        } else {
            assert!(
                !counted,
                "{label}: we counted a distribution but SciPy approximated"
            );
        }

        if let Some(scipy_z) = expected.get("z").and_then(Value::as_f64) {
            let ours = z.unwrap_or_else(|| panic!("{label}: SciPy gives z, we do not"));
            let dz = (ours - scipy_z).abs();
            assert!(dz <= Z_ABS, "{label}: z {ours} vs SciPy {scipy_z}");
            self.z_abs = self.z_abs.max(dz);
        }
    }
}

#[test]
fn wilcoxon_matches_scipy() {
    let goldens = goldens();
    let mut deviations = Deviations::default();
    for case in goldens["wilcoxon"].as_array().expect("wilcoxon cases") {
        let seed = &case["seed"];
        for run in case["runs"].as_array().expect("runs") {
            for (alternative, expected) in run["by_alternative"].as_object().expect("alternatives")
            {
                let options = WilcoxonOptions {
                    zero_method: text(run, "zero_method")
                        .parse::<ZeroMethod>()
                        .expect("zero method"),
                    correction: run["correction"].as_bool().expect("correction"),
                    alternative: alternative.parse::<Alternative>().expect("alternative"),
                    method: text(run, "method").parse::<Method>().expect("method"),
                };
                let result = match case.get("d") {
                    Some(d) => wilcoxon_differences(&floats(d), options),
                    None => wilcoxon(&floats(&case["x"]), &floats(&case["y"]), options),
                };
                let label = format!("wilcoxon seed {seed} {options:?}");
                let result = result.unwrap_or_else(|e| panic!("{label}: {e}"));
                let counted = matches!(result.method, Method::Exact | Method::Permutation);
                deviations.check(
                    &label,
                    (result.statistic, result.p_value, result.z),
                    expected,
                    counted,
                );
            }
        }
    }
    println!(
        "wilcoxon vs SciPy {}: {deviations:?}",
        goldens["scipy_version"]
    );
    // The file holds 1200 runs; a silently empty loop must not pass.
    assert!(
        deviations.checked >= 1000,
        "only {} runs checked",
        deviations.checked
    );
}

#[test]
fn mann_whitney_matches_scipy() {
    let goldens = goldens();
    let mut deviations = Deviations::default();
    for case in goldens["mannwhitneyu"]
        .as_array()
        .expect("mannwhitneyu cases")
    {
        let (x, y) = (floats(&case["x"]), floats(&case["y"]));
        for run in case["runs"].as_array().expect("runs") {
            for (alternative, expected) in run["by_alternative"].as_object().expect("alternatives")
            {
                let options = MannWhitneyOptions {
                    use_continuity: run["use_continuity"].as_bool().expect("use_continuity"),
                    alternative: alternative.parse::<Alternative>().expect("alternative"),
                    method: text(run, "method").parse::<Method>().expect("method"),
                };
                let label = format!("mannwhitneyu seed {} {options:?}", case["seed"]);
                let result =
                    mann_whitney_u(&x, &y, options).unwrap_or_else(|e| panic!("{label}: {e}"));
                let counted = result.method == Method::Exact;
                // SciPy does not return z for Mann-Whitney; none is compared.
                deviations.check(
                    &label,
                    (result.statistic, result.p_value, None),
                    expected,
                    counted,
                );
            }
        }
    }
    println!(
        "mannwhitneyu vs SciPy {}: {deviations:?}",
        goldens["scipy_version"]
    );
    assert!(
        deviations.checked >= 500,
        "only {} runs checked",
        deviations.checked
    );
}

#[test]
fn normal_cdf_matches_scipy_ndtr_and_mpmath() {
    let goldens = goldens();
    let (mut worst_vs_truth, mut worst_vs_scipy): (f64, f64) = (0.0, 0.0);
    for triple in goldens["ndtr"].as_array().expect("ndtr triples") {
        let [z, scipy, truth] = floats(triple)[..] else {
            panic!("triple {triple}")
        };
        let ours = normal_cdf(z);
        let vs_truth = (ours - truth).abs() / truth;
        // A few ulps: erfc (< 1 ulp), the first-order residue term and the final halving.
        assert!(
            vs_truth <= 1e-15,
            "Phi({z}) = {ours:e}, mpmath {truth:e} (rel {vs_truth:e})"
        );
        // SciPy's ndtr rounds erfc's argument, costing ~ z^2 / 2 * 1.1e-16 relative (see normal.rs).
        let vs_scipy = (ours - scipy).abs() / scipy;
        assert!(
            vs_scipy <= 2e-16 * (4.0 + z * z),
            "Phi({z}) = {ours:e}, SciPy {scipy:e}"
        );
        // The upper tail is the mirrored lower one, by construction and by symmetry of Phi.
        assert_eq!(normal_sf(-z), ours);
        worst_vs_truth = worst_vs_truth.max(vs_truth);
        worst_vs_scipy = worst_vs_scipy.max(vs_scipy);
    }
    println!("normal_cdf: max rel deviation vs mpmath {worst_vs_truth:e}, vs SciPy ndtr {worst_vs_scipy:e}");
}
