//! Helpers shared by the synth tests.
#![allow(dead_code)]

use stancelab_synth::{SensorModel, TruthModel};

/// The healthy default on a perfect sensor at the simulation's own rate, with fewer frames to
/// keep tests quick.
pub fn ideal_model() -> TruthModel {
    let mut model = TruthModel::healthy_default();
    model.walking.frames = 66;
    model.sensor = SensorModel::emed_like().ideal();
    model.sensor.rate_hz = (model.walking.frames - 1) as f64 / model.walking.duration_s;
    model
}

/// Reads seed 000 Table 1 from the shared reference CSV: (quantity, hs_mean, hs_sd, dns_mean,
/// dns_sd).
pub fn table1() -> Vec<(String, [f64; 4])> {
    let text = stancelab_testdata::shared_text("reference/dem_plantar_table1.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("quantity"))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |i: usize| f[i].parse::<f64>().expect("number");
            (f[0].to_owned(), [v(1), v(2), v(3), v(4)])
        })
        .collect()
}

/// The Table 1 row named `quantity`.
pub fn row(quantity: &str) -> [f64; 4] {
    table1()
        .into_iter()
        .find(|(q, _)| q == quantity)
        .map(|(_, v)| v)
        .expect("Table 1 row")
}
