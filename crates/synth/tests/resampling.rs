//! A sensor slower than the simulation reads the force curve interpolated linearly in time.

mod common;

use stancelab_synth::synthesize_detailed;

#[test]
fn sensor_at_another_rate_keeps_the_force_curve() {
    let mut model = common::ideal_model();
    model.sensor.rate_hz = 73.0; // no common multiple with the simulated 100 Hz
    let s = synthesize_detailed(&model, 1).unwrap();
    let w = model.walking;
    let times = &s.truth.t_s;
    assert_eq!(times.len(), (w.duration_s * 73.0).floor() as usize + 1);
    let sim_dt = w.duration_s / (w.frames - 1) as f64;
    // Bound of linear interpolation: h^2 / 8 max |F''|, F'' by second differences of the
    // walking curve, away from the ends where its sin^0.6 taper has an unbounded F''.
    let f = |t: f64| w.vertical_force_n(t / w.duration_s);
    let d = 1e-4;
    let curvature = (50..=950)
        .map(|i| i as f64 / 1000.0 * w.duration_s)
        .map(|t| ((f(t + d) - 2.0 * f(t) + f(t - d)) / (d * d)).abs())
        .fold(0.0, f64::max);
    let bound = sim_dt * sim_dt / 8.0 * curvature;
    let weight = w.body_mass_kg * 9.81;
    let cells = model.sensor.grid.rows * model.sensor.grid.cols;
    let mut checked = 0;
    for (k, &t) in times.iter().enumerate() {
        let read_n = s.reading_pa[k * cells..(k + 1) * cells].iter().sum::<f64>() * 25e-6;
        // Exactly the interpolated element forces (area overlap keeps force).
        assert!((read_n - s.truth.element_force_n[k]).abs() <= 1e-9 * weight);
        let s_frac = t / w.duration_s;
        if !(0.05..=0.95).contains(&s_frac) {
            continue;
        }
        // The solver matches each simulated frame's load to 1e-6 relative.
        let tolerance = bound + 2e-6 * weight;
        assert!(
            (read_n - f(t)).abs() <= tolerance,
            "t = {t} s: read {read_n} N, curve {} N, bound {tolerance} N",
            f(t)
        );
        checked += 1;
    }
    assert!(checked > 35);
    // The bound is tight enough to mean something: under 1 % of body weight.
    assert!(bound < 0.01 * weight, "bound {bound} N");
}
