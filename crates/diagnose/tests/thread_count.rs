//! Candidates and finalists are screened and refitted side by side on native targets, each on a
//! fork of the simulation cache joined in the work's order: the diagnosis, the count of contact
//! simulations run included, is the same on one thread and on two.

mod suite;

use stancelab_diagnose::{DiagnoseOptions, Effect};

#[test]
fn the_diagnosis_does_not_depend_on_the_thread_count() {
    let case = suite::Case {
        subject: suite::SUBJECTS[0],
        noise_pa: suite::NOISE_PA[0],
        hidden: vec![Effect::SensorBlur],
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| suite::run(&case, &DiagnoseOptions::default()))
            .expect("the diagnosis runs")
            .diagnosis
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(
        one.steps.first().map(|s| s.effect),
        Some(Effect::SensorBlur),
        "the blur is named first: {:?}",
        one.steps
    );
    assert!(one.simulations > 10, "{} simulations", one.simulations);
    // Debug prints every f64 to the shortest text that reads back to it: equal text, equal bits.
    assert_eq!(format!("{one:?}"), format!("{two:?}"));
}
