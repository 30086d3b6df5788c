//! Draws and calibrates the default cohort (10 HS, 10 DNS), synthesises every trial and prints
//! each group's foot size and measured 5 mm peak pressures (mean +- SD over subjects) next to
//! seed 000_fd93c816cbd773c1.txt Table 1, with the drawn targets and the time taken.
//!
//! Run: `cargo run --release -p stancelab-synth --example cohort_table1 [seed] [iterations]`

use stancelab_synth::{
    generate_cohort, synthesize, CohortOptions, GroupPeaks, SubareaPeaks, DIABETIC_FOOT,
    DIABETIC_PEAKS, HEALTHY_FOOT, HEALTHY_PEAKS,
};
use stancelab_trial::SubjectGroup;

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

fn pick(p: &SubareaPeaks, i: usize) -> f64 {
    [p.foot_pa, p.forefoot_pa, p.midfoot_pa, p.hindfoot_pa][i] / 1e3
}

fn main() -> Result<(), stancelab_synth::SynthError> {
    let mut args = std::env::args().skip(1);
    let seed = args.next().and_then(|s| s.parse().ok()).unwrap_or(2024);
    let mut options = CohortOptions::default();
    if let Some(n) = args.next().and_then(|s| s.parse().ok()) {
        options.calibration_iterations = n;
    }
    let start = std::time::Instant::now();
    let cohort = generate_cohort(&options, seed)?;
    let drawn_s = start.elapsed().as_secs_f64();
    let mut rows = Vec::new();
    for m in &cohort {
        let (_, truth) = synthesize(&m.model, m.seed)?;
        rows.push((m, truth.measured.peaks));
    }
    println!(
        "cohort seed {seed}, {} calibration iterations: drawn and calibrated in {drawn_s:.1} s, \
         {:.1} s with the final syntheses",
        options.calibration_iterations,
        start.elapsed().as_secs_f64()
    );
    if std::env::var_os("PER_SUBJECT").is_some() {
        for (m, p) in &rows {
            let t = m.target_peaks.unwrap_or_default();
            let r = &m.model.walking.roll_over;
            println!(
                "{} forefoot x{:.2}: fore {:.0}/{:.0} mid {:.0}/{:.0} hind {:.0}/{:.0} kPa; \
                 CoP forefoot {:.2} toe-off width {:.2} heel {:.3}",
                m.model.subject.id,
                m.model.stiffness.multipliers.forefoot,
                p.forefoot_pa / 1e3,
                t.forefoot_pa / 1e3,
                p.midfoot_pa / 1e3,
                t.midfoot_pa / 1e3,
                p.hindfoot_pa / 1e3,
                t.hindfoot_pa / 1e3,
                r.forefoot_fraction,
                r.toe_off_medial_fraction,
                r.heel_contact_fraction
            );
        }
    }
    println!("group quantity      synthetic mean +- SD   (drawn target)     Table 1 mean +- SD");
    for (g, name, table, size) in [
        (SubjectGroup::Healthy, "HS", HEALTHY_PEAKS, HEALTHY_FOOT),
        (
            SubjectGroup::DiabeticNeuropathic,
            "DNS",
            DIABETIC_PEAKS,
            DIABETIC_FOOT,
        ),
    ] {
        let members: Vec<_> = rows
            .iter()
            .filter(|r| r.0.model.subject.group == g)
            .collect();
        for (q, get, mean, sd) in [
            (
                "length cm",
                (|m: &stancelab_synth::CohortMember| m.model.foot.foot_length_m)
                    as fn(&stancelab_synth::CohortMember) -> f64,
                size.length_mean_m,
                size.length_sd_m,
            ),
            (
                "width cm",
                |m| m.model.foot.foot_width_m,
                size.width_mean_m,
                size.width_sd_m,
            ),
        ] {
            let (m, s) = mean_sd(&members.iter().map(|r| get(r.0) * 100.0).collect::<Vec<_>>());
            println!(
                "{name:>4} {q:<10} {m:7.2} +- {s:5.2}                          {:7.2} +- {:5.2}",
                mean * 100.0,
                sd * 100.0
            );
        }
        let t =
            |g: &GroupPeaks, i: usize| [g.foot_pa, g.forefoot_pa, g.midfoot_pa, g.hindfoot_pa][i];
        for (i, area) in ["foot", "forefoot", "midfoot", "hindfoot"]
            .iter()
            .enumerate()
        {
            let (m, s) = mean_sd(&members.iter().map(|r| pick(&r.1, i)).collect::<Vec<_>>());
            let targets: Vec<f64> = members
                .iter()
                .filter_map(|r| r.0.target_peaks.as_ref().map(|p| pick(p, i)))
                .collect();
            let drawn = if targets.is_empty() {
                "                 ".to_owned()
            } else {
                let (tm, ts) = mean_sd(&targets);
                format!("({tm:6.1} +- {ts:5.1})")
            };
            let (tm, ts) = t(&table, i);
            println!(
                "{name:>4} {area:<8} kPa {m:7.1} +- {s:5.1}   {drawn}   {:7.1} +- {:5.1}",
                tm / 1e3,
                ts / 1e3
            );
        }
    }
    Ok(())
}
