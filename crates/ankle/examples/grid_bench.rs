//! The sensitivity-grid benchmark: the 20 x 20 EDEM grid as `sensitivity` runs it and as
//! before (one full `simulate` per node), each as a ratio to the 65-point DEM stance timed in
//! the same process; checks that both surfaces agree.
//! `cargo run --release -p stancelab-ankle --example grid_bench [-- STEPS]`.
use std::time::Instant;

use stancelab_ankle::sensitivity::{sensitivity, SensitivityGrid, SensitivityRun};
use stancelab_ankle::*;

fn median_ms(mut f: impl FnMut(), repeat: usize) -> f64 {
    let mut t: Vec<f64> = (0..repeat)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() -> Result<(), AnkleError> {
    let steps = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let model = AnkleModel::new(ParametricAnkle::default().build()?)?;
    let stance = default_stance(65);
    let base = AnkleConfig::default();
    let dem = AnkleConfig {
        model: ContactModel::Dem,
        ..base
    };
    let dem_ms = median_ms(
        || {
            std::hint::black_box(model.simulate(&stance, &dem).ok());
        },
        20,
    );
    let grid = SensitivityGrid {
        threshold_steps: steps,
        modulus_steps: steps,
        ..SensitivityGrid::default()
    };
    let t0 = Instant::now();
    let fast = sensitivity(&model, &stance, &base, &grid, |_, _| true)?;
    let fast_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t0 = Instant::now();
    let mut run = SensitivityRun::new(&grid)?;
    while run.step(&model, &stance, &base)? {}
    let stepped_ms = t0.elapsed().as_secs_f64() * 1e3;
    let stepped = run.finish(&base)?;
    let t0 = Instant::now();
    let mut naive = Vec::with_capacity(steps * steps);
    for &t in &fast.thresholds_m {
        for &e in &fast.moduli_pa {
            let config = AnkleConfig {
                threshold_m: t,
                ligament_modulus_pa: e,
                ..base
            };
            let s = model.simulate(&stance, &config)?;
            naive.push(s.peak_point().map_or(0.0, |p| p.peak_pressure_pa));
        }
    }
    let naive_ms = t0.elapsed().as_secs_f64() * 1e3;
    let worst = |a: &[f64]| {
        a.iter()
            .zip(&naive)
            .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
            .fold(0.0, f64::max)
    };
    println!("DEM stance {dem_ms:.1} ms (baseline, median of 20)");
    println!(
        "grid {}x{}: sensitivity {:.2} s = {:.0} x DEM; SensitivityRun::step {:.2} s = {:.0} x DEM; before (simulate per node) {:.2} s = {:.0} x DEM",
        steps,
        steps,
        fast_ms / 1e3,
        fast_ms / dem_ms,
        stepped_ms / 1e3,
        stepped_ms / dem_ms,
        naive_ms / 1e3,
        naive_ms / dem_ms
    );
    println!(
        "largest relative difference to before: sensitivity {:.2e}, step {:.2e}",
        worst(&fast.peak_pressure_pa),
        worst(&stepped.peak_pressure_pa)
    );
    Ok(())
}
