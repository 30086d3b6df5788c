//! The ankle exports, natively and as wasm in Node (one body on both targets): the same EDEM
//! versus DEM finding as the core, pressure rows that balance the load, and errors not panics.

mod support;

use stancelab_wasm::ankle::{AnkleSensitivity, AnkleStance};

both_targets_test!(
    fn ankle_stance_rows_and_summaries_agree() {
        let a = AnkleStance::try_new("{\"points\": 17}").unwrap();
        assert_eq!(a.points(), 17);
        assert_eq!(a.triangles(), 7600);
        let summaries: serde_json::Value =
            serde_json::from_str(&a.try_summaries_json("edem").unwrap()).unwrap();
        let areas: f64 = summaries
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["contact_area_m2"].as_f64().unwrap())
            .sum();
        let dem: serde_json::Value =
            serde_json::from_str(&a.try_summaries_json("dem").unwrap()).unwrap();
        let dem_areas: f64 = dem
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["contact_area_m2"].as_f64().unwrap())
            .sum();
        // Seed 002: EDEM's active area exceeds DEM's over stance.
        assert!(areas > dem_areas, "{areas} vs {dem_areas}");
        // The largest pressure of the f32 row is the summary's peak (f32 rounding: 1e-6).
        let row = a.try_pressure_pa("edem", 12).unwrap();
        let max = row.iter().copied().fold(0.0f32, f32::max) as f64;
        let peak = summaries[12]["peak_pressure_pa"].as_f64().unwrap();
        assert!((max - peak).abs() <= 1e-6 * peak, "{max} vs {peak}");
    }
);

both_targets_test!(
    fn ankle_bad_input_is_an_error() {
        assert!(AnkleStance::try_new("{\"threshold_mm\": 1.0}")
            .err()
            .unwrap()
            .to_string()
            .contains("leaves no springs"));
        assert!(AnkleStance::try_new("{\"thresh\": 1}")
            .err()
            .unwrap()
            .to_string()
            .contains("ankle options"));
        let a = AnkleStance::try_new("{\"points\": 3}").unwrap();
        assert!(a.try_pressure_pa("edem", 3).is_err());
        assert!(a.try_pressure_pa("fem", 0).is_err());
    }
);

both_targets_test!(
    fn ankle_sensitivity_steps_to_a_surface() {
        let mut s = AnkleSensitivity::try_new("{\"points\": 9}", 2, 2).unwrap();
        assert!(s.try_result_json().is_err(), "not finished yet");
        let mut steps = 0;
        while s.try_step(1).unwrap() {
            steps += 1;
        }
        assert_eq!(steps, 3);
        let v: serde_json::Value = serde_json::from_str(&s.try_result_json().unwrap()).unwrap();
        assert_eq!(v["peak_pressure_pa"].as_array().unwrap().len(), 4);
    }
);
