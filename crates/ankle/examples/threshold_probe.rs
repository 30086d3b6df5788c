//! Seed 002 findings against the parametric gap profile: for a few minimum gaps and curvatures,
//! the EDEM peak's change across thresholds 2.5-4.5 mm relative to 2.5 mm (paper: about 30 %), EDEM and DEM peaks
//! (paper: 7.3 and 6.92 MPa), mean areas (4.67 and 4.18 cm2) and the talus rise (0.57 mm).
//! `cargo run --release -p stancelab-ankle --example threshold_probe`.
use stancelab_ankle::*;

fn main() -> Result<(), AnkleError> {
    let stance = default_stance(65);
    println!("min_gap ap ml | thr% | EDEM MPa  DEM MPa | EDEM cm2 DEM cm2 | rise mm | at %  x mm");
    for min_gap_mm in [1.2, 1.4, 1.6, 1.8, 2.1] {
        for ap in [8.0, 12.0, 16.0, 20.0] {
            for ml in [1.0, 3.0, 5.0] {
                let params = ParametricAnkle {
                    min_gap_m: min_gap_mm * 1e-3,
                    ap_curvature_per_m: ap,
                    ml_curvature_per_m: ml,
                    ..ParametricAnkle::default()
                };
                let model = AnkleModel::new(params.build()?)?;
                let run = |model_kind: ContactModel, threshold_m: f64| {
                    model.simulate(
                        &stance,
                        &AnkleConfig {
                            model: model_kind,
                            threshold_m,
                            ..AnkleConfig::default()
                        },
                    )
                };
                let (Ok(lo), Ok(mid), Ok(hi), Ok(dem)) = (
                    run(ContactModel::Edem, 0.0025),
                    run(ContactModel::Edem, 0.0035),
                    run(ContactModel::Edem, 0.0045),
                    run(ContactModel::Dem, 0.0035),
                ) else {
                    println!("{min_gap_mm} {ap} {ml} | failed");
                    continue;
                };
                let peak = |s: &StanceSolution| s.peak_point().map_or(0.0, |p| p.peak_pressure_pa);
                let pk = mid.peak_point().expect("points");
                println!(
                    "{min_gap_mm:.1} {ap:4.0} {ml:4.0} | {:5.1} | {:6.2} {:6.2} | {:5.2} {:5.2} | {:.2} | {:4.1} {:5.1}",
                    100.0 * (peak(&hi) - peak(&lo)) / peak(&lo),
                    peak(&mid) / 1e6,
                    peak(&dem) / 1e6,
                    mid.mean_contact_area_m2() * 1e4,
                    dem.mean_contact_area_m2() * 1e4,
                    pk.talus_displacement_m[2] * 1e3,
                    pk.stance_percent,
                    pk.peak_location_m.map_or(0.0, |l| l[0] * 1e3)
                );
            }
        }
    }
    Ok(())
}
