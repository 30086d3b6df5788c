//! Prints the EDEM peak-pressure surface (Pa, threshold-major) of the default ankle and stance
//! on a reduced 3 x 4 grid at full precision: the golden values of
//! tests/sensitivity_and_axis.rs came from this example at commit 40b76be (before the grid was
//! sped up). `cargo run --release -p stancelab-ankle --example grid_golden`.
use stancelab_ankle::sensitivity::{sensitivity, SensitivityGrid};
use stancelab_ankle::*;

fn main() -> Result<(), AnkleError> {
    let model = AnkleModel::new(ParametricAnkle::default().build()?)?;
    let grid = SensitivityGrid {
        threshold_steps: 3,
        modulus_steps: 4,
        ..SensitivityGrid::default()
    };
    let s = sensitivity(
        &model,
        &default_stance(65),
        &AnkleConfig::default(),
        &grid,
        |_, _| true,
    )?;
    println!("{:?}", s.peak_pressure_pa);
    Ok(())
}
