//! Timing of a sole frame rasterised onto plate-sized grids, as ratios against the contact
//! evaluation of the same frame measured in the same run (so the numbers compare across
//! machines). Prints only; nothing is asserted about time.
//!
//! `cargo run --release -p stancelab-core --example raster_bench`

#[path = "../tests/raster_support/mod.rs"]
mod raster_support;

use std::time::Instant;

use raster_support::{centred_grid, foot_pose, sole_middle, SoleFixture};
use stancelab_core::raster::rasterize;

/// Mean wall-clock time of `f` over `calls` calls, microseconds.
fn per_call_us(calls: usize, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    for _ in 0..calls {
        f();
    }
    start.elapsed().as_secs_f64() / calls as f64 * 1e6
}

fn main() -> Result<(), stancelab_core::raster::RasterError> {
    let fx = SoleFixture::new();
    // Flat foot pressed 4 mm (the flat-foot contact depth), toes level: a mid-stance frame.
    let foot = foot_pose(0.0, 0.0, 0.004, 0.25, 0.0, 0.0);
    let poses = fx.poses(foot, 0.0);
    let forces = fx.forces(&poses);
    let total: f64 = forces.iter().sum();
    let calls = 2000;
    let baseline_us = per_call_us(calls, || {
        std::hint::black_box(fx.forces(std::hint::black_box(&poses)));
    });
    println!(
        "baseline: contact forces of {} elements, {baseline_us:.1} us per frame",
        fx.sole.mesh.len()
    );
    for (row_pitch_m, col_pitch_m) in [(0.005, 0.005), (0.00762, 0.00508), (0.008, 0.008)] {
        let grid = centred_grid(
            sole_middle(&foot),
            64,
            48,
            row_pitch_m,
            col_pitch_m,
            0.25 + std::f64::consts::FRAC_PI_2,
        );
        let mut map = Vec::new();
        let mut raster = || {
            rasterize(
                &fx.sole.mesh,
                &fx.sole.segment,
                &poses,
                &forces,
                &grid,
                &mut map,
            )
        };
        let stats = raster()?;
        // The timing is only meaningful if the frame really was rasterised onto the grid.
        let inside = (stats.force_inside_n - total).abs() <= 1e-12 * total;
        let us = per_call_us(calls, || {
            let _ = raster();
        });
        println!(
            "onto 64 x 48 at {:.2} x {:.2} mm: {} loaded elements ({} edge-on), {} cells loaded, \
             all force inside: {inside}; {us:.1} us per frame = {:.2} x baseline",
            row_pitch_m * 1e3,
            col_pitch_m * 1e3,
            stats.loaded_elements,
            stats.degenerate_elements,
            stats.loaded_cells,
            us / baseline_us
        );
    }
    Ok(())
}
