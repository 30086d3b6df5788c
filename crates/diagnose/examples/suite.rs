//! The full hidden-effect suite and the speed benchmark; prints `REPORT.md`:
//!
//! ```sh
//! cargo run --release -p stancelab-diagnose --example suite > crates/diagnose/REPORT.md
//! SUITE_SPEED_ONLY=1 cargo run --release -p stancelab-diagnose --example suite   # speed only
//! SUITE_QUICK=1 ...     # subject S1 at 2 kPa only; SUITE_PARTIAL=FILE rewrites FILE per case
//! SUITE_ONLY=S2:6:toe-flexion,S1:6:none ...   # only these cases (subject:noise kPa:hidden)
//! ```

#[path = "../tests/suite/mod.rs"]
mod suite;

use std::collections::BTreeMap;
use std::time::Instant;

use stancelab_diagnose::{DiagnoseOptions, Effect};
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions};
use stancelab_synth::{synthesize_hidden, HiddenEffects, TruthModel};

fn main() {
    let options = DiagnoseOptions::default();
    if std::env::var("SUITE_SPEED_ONLY").is_ok() {
        print!("{}", speed(&options));
        return;
    }
    let quick = std::env::var("SUITE_QUICK").is_ok();
    let only: Option<Vec<String>> = std::env::var("SUITE_ONLY")
        .ok()
        .map(|v| v.split(',').map(str::to_owned).collect());
    let key = |c: &suite::Case| {
        format!(
            "{}:{}:{}",
            c.subject.name,
            c.noise_pa * 1e-3,
            suite::names(&c.hidden)
        )
    };
    let cases: Vec<_> = suite::full_suite()
        .into_iter()
        .filter(|c| !quick || (c.subject.name == "S1" && c.noise_pa == suite::NOISE_PA[0]))
        .filter(|c| only.as_ref().is_none_or(|o| o.contains(&key(c))))
        .collect();
    // Subject/noise rounds of every effect, so that a run cut short still covers every effect.
    let mut cases = cases;
    let round = |c: &suite::Case| {
        let s = suite::SUBJECTS
            .iter()
            .position(|x| x.name == c.subject.name)
            .unwrap_or(0);
        let n = usize::from(c.noise_pa != suite::NOISE_PA[0]);
        // (S1, low), (S2, high), (S3, low), (S1, high), (S2, low), (S3, high)
        (n + s) % 2 * 3 + s
    };
    cases.sort_by_key(|c| round(c));
    let partial = std::env::var("SUITE_PARTIAL").ok();
    let mut outcomes = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let o = match suite::run(case, &options) {
            Ok(o) => o,
            Err(e) => {
                eprintln!(
                    "[{}/{}] {} {}: FAILED {e}",
                    i + 1,
                    cases.len(),
                    case.subject.name,
                    suite::names(&case.hidden)
                );
                failures.push(format!(
                    "{} {} kPa {}: {e}",
                    case.subject.name,
                    case.noise_pa * 1e-3,
                    suite::names(&case.hidden)
                ));
                continue;
            }
        };
        eprintln!(
            "[{}/{}] {} {} kPa noise, hidden {} -> named {} ({:.1} s)",
            i + 1,
            cases.len(),
            case.subject.name,
            case.noise_pa * 1e-3,
            suite::names(&case.hidden),
            suite::names(&o.named()),
            o.seconds
        );
        for st in &o.diagnosis.steps {
            let c: Vec<String> = st
                .evidence
                .candidates
                .iter()
                .take(3)
                .map(|c| format!("{} {:.3}", c.effect.name(), c.relative_gain))
                .collect();
            eprintln!(
                "    {} {:.2}->{:.2} [{}]",
                st.effect.name(),
                st.error_before,
                st.error_after,
                c.join(", ")
            );
        }
        let c: Vec<String> = o
            .diagnosis
            .stop
            .candidates
            .iter()
            .take(3)
            .map(|c| format!("{} {:.3}", c.effect.name(), c.relative_gain))
            .collect();
        eprintln!(
            "    stop: {} clusters [{}]",
            o.diagnosis.stop.clusters.significant.len(),
            c.join(", ")
        );
        outcomes.push(o);
        if let Some(path) = &partial {
            // SUITE_PARTIAL names a file to rewrite after each case of a long run.
            #[allow(clippy::disallowed_methods)]
            let _ = std::fs::write(path, report(&outcomes, cases.len()));
        }
    }
    print!("{}", report(&outcomes, cases.len()));
    for f in &failures {
        println!("- failed: {f}");
    }
    print!("{}", speed(&options));
}

// Examples are exempt from the 120-line limit of crates/*/src: this one is a report template.
#[allow(clippy::too_many_lines)]
fn report(outcomes: &[suite::Outcome], planned: usize) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    macro_rules! println {
        ($($t:tt)*) => { let _ = writeln!(out, $($t)*); };
    }
    if outcomes.len() < planned {
        println!(
            "**Partial run: {} of {} cases.**\n",
            outcomes.len(),
            planned
        );
    }
    println!("# Hidden-effect suite\n");
    println!("Generated by `cargo run --release -p stancelab-diagnose --example suite > crates/diagnose/REPORT.md`");
    println!(
        "(the reduced suite runs in `cargo test -p stancelab-diagnose --test hidden_effects`)."
    );
    println!("Trials from `stancelab_synth::synthesize_hidden` (truth k = {:.0e} Pa/m, healthy default walking,", suite::K);
    println!("emed-like plate, 5 kPa threshold); the workflow sees only the measured trial. Errors: pressure RMSE on held-out");
    println!("frames, kPa. Gap closed = (base - final) / (base - truth model's own RMSE).\n");
    println!("| subject | noise kPa | hidden | named | base | final | truth | gap closed | param error | s |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for o in outcomes {
        let perr: Vec<String> = o
            .case
            .hidden
            .iter()
            .map(|e| {
                suite::parameter_error(*e, &o.diagnosis)
                    .map_or("-".into(), |v| format!("{:.1} %", 100.0 * v))
            })
            .collect();
        println!(
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {} | {:.1} |",
            o.case.subject.name,
            o.case.noise_pa * 1e-3,
            suite::names(&o.case.hidden),
            suite::names(&o.named()),
            o.diagnosis.base.rmse_held_out_kpa,
            o.diagnosis.final_calibration.rmse_held_out_kpa,
            o.truth_rmse_kpa,
            if o.case.hidden.is_empty() {
                "-".into()
            } else {
                format!("{:.0} %", 100.0 * o.gap_closed())
            },
            if perr.is_empty() {
                "-".into()
            } else {
                perr.join(", ")
            },
            o.seconds
        );
    }
    // Confusion matrix of single-effect and null trials: hidden (rows) vs first named.
    let labels: Vec<String> = std::iter::once("none".to_owned())
        .chain(Effect::ALL.iter().map(|e| e.name().to_owned()))
        .collect();
    let mut matrix: BTreeMap<(String, String), usize> = BTreeMap::new();
    let (mut single, mut single_ok, mut null, mut null_ok) = (0, 0, 0, 0);
    let (mut perrs, mut gaps) = (Vec::new(), Vec::new());
    for o in outcomes.iter().filter(|o| o.case.hidden.len() <= 1) {
        let hidden = suite::names(&o.case.hidden);
        let named = o
            .named()
            .first()
            .map_or("none".to_owned(), |e| e.name().to_owned());
        *matrix.entry((hidden.clone(), named.clone())).or_default() += 1;
        if o.case.hidden.is_empty() {
            null += 1;
            null_ok += usize::from(o.diagnosis.no_missing_effect);
        } else {
            single += 1;
            let ok = o.named().len() == 1 && hidden == named;
            single_ok += usize::from(hidden == named);
            let _ = ok;
            if let Some(e) = suite::parameter_error(o.case.hidden[0], &o.diagnosis) {
                perrs.push(e);
            }
            if hidden == named {
                gaps.push(o.gap_closed());
            }
        }
    }
    println!(
        "\n## Confusion matrix (single-effect and null trials; rows hidden, columns first named)\n"
    );
    println!("| hidden \\ named | {} |", labels.join(" | "));
    println!("|---|{}", "---|".repeat(labels.len()));
    for h in &labels {
        let row: Vec<String> = labels
            .iter()
            .map(|n| {
                matrix
                    .get(&(h.clone(), n.clone()))
                    .copied()
                    .unwrap_or(0)
                    .to_string()
            })
            .collect();
        println!("| {h} | {} |", row.join(" | "));
    }
    let within = perrs.iter().filter(|e| **e <= 0.15).count();
    let gap_ok = gaps.iter().filter(|g| **g >= 0.8).count();
    let mut sorted_gaps = gaps.clone();
    sorted_gaps.sort_by(f64::total_cmp);
    let median_gap = sorted_gaps
        .get(sorted_gaps.len() / 2)
        .copied()
        .unwrap_or(f64::NAN);
    println!("\n## Goals\n");
    println!("| goal | result |");
    println!("|---|---|");
    println!("| hidden effect named first, single-effect trials (>= 90 %) | {single_ok} / {single} = {:.0} % |", 100.0 * single_ok as f64 / single.max(1) as f64);
    println!(
        "| \"no missing effect\" on null trials (>= 90 %) | {null_ok} / {null} = {:.0} % |",
        100.0 * null_ok as f64 / null.max(1) as f64
    );
    println!(
        "| fitted main parameter within 15 % of truth (when named) | {within} / {} |",
        perrs.len()
    );
    println!(
        "| gap closed >= 80 % (correctly named trials) | {gap_ok} / {} (median {:.0} %) |",
        gaps.len(),
        100.0 * median_gap
    );
    let two: Vec<_> = outcomes
        .iter()
        .filter(|o| o.case.hidden.len() == 2)
        .collect();
    let two_ok = two
        .iter()
        .filter(|o| {
            let n = o.named();
            o.case.hidden.iter().all(|h| n.contains(h))
        })
        .count();
    println!(
        "| two-effect trials: both named | {two_ok} / {} |",
        two.len()
    );
    let two_errors: Vec<f64> = two
        .iter()
        .flat_map(|o| {
            o.case
                .hidden
                .iter()
                .filter_map(|h| suite::parameter_error(*h, &o.diagnosis))
        })
        .collect();
    println!(
        "| two-effect trials: main parameters within 15 % of truth | {} / {} |",
        two_errors.iter().filter(|e| **e <= 0.15).count(),
        two_errors.len()
    );
    let secs: Vec<f64> = outcomes.iter().map(|o| o.seconds).collect();
    let mean = secs.iter().sum::<f64>() / secs.len().max(1) as f64;
    let max = secs.iter().copied().fold(0.0, f64::max);
    println!("| diagnose time per trial (< 10 s) | mean {mean:.1} s, max {max:.1} s |");
    out
}

fn speed(options: &DiagnoseOptions) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    macro_rules! println {
        ($($t:tt)*) => { let _ = writeln!(out, $($t)*); };
    }

    // Speed: one simulation of a 150-frame stance as the baseline, in this process.
    let (trial, _) =
        synthesize_hidden(&TruthModel::healthy_default(), &HiddenEffects::default(), 1)
            .map(|s| (s.trial, s.truth))
            .expect("synthesis");
    let prepared = prepare(&trial, &PrepareOptions::default()).expect("prepare");
    let t = Instant::now();
    let reps = 5;
    for _ in 0..reps {
        prepared
            .simulate(&ModelConfig::default())
            .expect("simulate");
    }
    let one = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    let c =
        stancelab_diagnose::calibrate(&prepared, &ModelConfig::default(), &[], &Default::default())
            .expect("calibrate");
    let calib = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let d = stancelab_diagnose::diagnose(&prepared, &ModelConfig::default(), options)
        .expect("diagnose");
    let diag = t.elapsed().as_secs_f64();
    println!(
        "\n## Speed (this machine, this run; {} loads, {} measured frames, {} elements)\n",
        prepared.loads().len(),
        prepared.measured().frame_count(),
        prepared.elements().len()
    );
    println!("| what | seconds | ratio to one pipeline simulation |");
    println!("|---|---|---|");
    println!("| one pipeline simulation (load-driven + rasterise) | {one:.3} | 1 |");
    println!(
        "| calibrate k ({} fit-loop simulations) | {calib:.3} | {:.1} |",
        c.simulations,
        calib / one
    );
    println!(
        "| diagnose, damping hidden ({} simulations, named {}) | {diag:.3} | {:.1} |",
        d.simulations,
        suite::names(&d.steps.iter().map(|s| s.effect).collect::<Vec<_>>()),
        diag / one
    );
    out
}
