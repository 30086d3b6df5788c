//! The session behind the page's `Session` handle, natively and as wasm in Node (same bodies on
//! both targets): maps, series and statistics of a synthetic trial with known truth.

mod support;

use std::sync::OnceLock;

use stancelab_compare::CONTACT_THRESHOLD_PA;
use stancelab_core::laws::{LinearSpringDamper, NormalLaw};
use stancelab_pipeline::{ModelConfig, PrepareOptions};
use stancelab_synth::{synthesize, TruthModel};
use stancelab_wasm::frames::Which;
use stancelab_wasm::{SessionCore, SessionError};

/// The healthy default subject of seed 000's cohort, seed 3 (any seed: the tests assert
/// physics, not the noise).
fn trial() -> &'static stancelab_trial::Trial {
    static TRIAL: OnceLock<stancelab_trial::Trial> = OnceLock::new();
    TRIAL.get_or_init(|| {
        synthesize(&TruthModel::healthy_default(), 3)
            .expect("the default truth model synthesises")
            .0
    })
}

fn session(model: ModelConfig) -> SessionCore {
    SessionCore::new(trial(), "synthetic.stlb", &PrepareOptions::default(), model)
        .expect("the synthetic trial prepares")
}

fn linear(stiffness_pa_per_m: f64, dissipation_s_per_m: f64) -> ModelConfig {
    ModelConfig {
        law: NormalLaw::Linear(LinearSpringDamper {
            stiffness_pa_per_m,
            dissipation_s_per_m,
        }),
        ..ModelConfig::default()
    }
}

both_targets_test!(
    fn measured_maps_are_the_recording_in_kpa_and_their_force_is_its_total_load() {
        let s = session(ModelConfig::default());
        let rec = &trial().pressure[0];
        assert_eq!(s.maps().frame_count(), rec.frame_count());
        assert_eq!(s.maps().cells(), rec.rows * rec.cols);
        let total = rec.total_force_series_n().unwrap();
        let force = s.series("force_n", "measured").unwrap();
        for f in [0, rec.frame_count() / 3, rec.frame_count() / 2] {
            let map = s.frame(Which::Measured, f).unwrap();
            let cells = rec.rows * rec.cols;
            for (kpa, pa) in map.iter().zip(&rec.frames_pa[f * cells..(f + 1) * cells]) {
                // f32 Pa -> f64 -> kPa -> f32: within one f32 rounding of the value.
                assert!(
                    (f64::from(*kpa) - f64::from(*pa) * 1e-3).abs()
                        <= 1e-6 * f64::from(pa.abs()) + 1e-9
                );
            }
            // Both sum the same f32 values as f64: equal up to summation order (1e-9 relative).
            assert!(
                (force[f] - total[f]).abs() <= 1e-9 * total[f].max(1.0),
                "frame {f}: {} vs {}",
                force[f],
                total[f]
            );
        }
    }
);

both_targets_test!(
    fn simulated_force_follows_the_measured_load_over_stance() {
        let s = session(ModelConfig::default());
        let stance = s.prepared().stance();
        let measured = s.series("force_n", "measured").unwrap();
        let simulated = s.series("force_n", "simulated").unwrap();
        let peak = measured.iter().copied().fold(0.0, f64::max);
        assert!(peak > 500.0, "peak measured load {peak} N");
        // The simulation is driven by the trial's force plate (the truth's ground reaction) and
        // rasterised force-preservingly onto a grid that covers the foot; the measured maps carry
        // the sensor model's noise, threshold and saturation. 10 % of the peak bounds that.
        let mid = (stance.first + stance.end) / 2;
        for f in [
            stance.first + stance.len() / 5,
            mid,
            stance.end - stance.len() / 5,
        ] {
            assert!(
                (simulated[f] - measured[f]).abs() < 0.1 * peak,
                "frame {f}: simulated {} N, measured {} N",
                simulated[f],
                measured[f]
            );
        }
    }
);

both_targets_test!(
    fn the_difference_is_simulated_minus_measured_and_peaks_are_the_largest_cells() {
        let s = session(ModelConfig::default());
        let f = s.prepared().instants().midstance;
        let (m, sim, d) = (
            s.frame(Which::Measured, f).unwrap(),
            s.frame(Which::Simulated, f).unwrap(),
            s.frame(Which::Difference, f).unwrap(),
        );
        for ((m, sim), d) in m.iter().zip(sim).zip(d) {
            assert_eq!(*d, sim - m, "difference is computed in f32 exactly so");
        }
        let peak = s.maps().peak_cell(Which::Measured, f).unwrap();
        assert!(m.iter().all(|v| *v <= m[peak]));
        let peak = s.maps().peak_cell(Which::Difference, f).unwrap();
        assert!(d.iter().all(|v| v.abs() <= d[peak].abs()));
        let max = s.maps().max_kpa();
        assert!(m.iter().chain(sim).all(|v| *v <= max));
        let peaks = s.series("peak_kpa", "measured").unwrap();
        assert!(
            (peaks[f] - f64::from(m[s.maps().peak_cell(Which::Measured, f).unwrap()])).abs() < 1e-3
        );
        // A frame has a peak exactly when some cell is loaded (this trial's sensor noise loads
        // every frame a little; the simulated maps are zero outside the simulated span).
        for which in [Which::Measured, Which::Simulated] {
            for f in 0..s.maps().frame_count() {
                let loaded = s.frame(which, f).unwrap().iter().any(|v| *v > 0.0);
                assert_eq!(
                    s.maps().peak_cell(which, f).is_some(),
                    loaded,
                    "{which:?} frame {f}"
                );
            }
        }
    }
);

both_targets_test!(
    fn contact_area_and_cop_follow_from_the_map() {
        let s = session(ModelConfig::default());
        let p = s.prepared();
        let f = p.instants().midstance;
        let map = s.frame(Which::Measured, f).unwrap();
        let cell_cm2 = p.measured().cell_area_m2 * 1e4;
        let loaded = map
            .iter()
            .filter(|v| f64::from(**v) * 1e3 > CONTACT_THRESHOLD_PA)
            .count();
        let area = s.series("contact_area_cm2", "measured").unwrap()[f];
        // Same cells up to the f32 rounding of cells at the threshold: within one cell.
        assert!((area - loaded as f64 * cell_cm2).abs() <= cell_cm2 + 1e-9);
        let (x, y) = (
            s.series("cop_x_m", "measured").unwrap()[f],
            s.series("cop_y_m", "measured").unwrap()[f],
        );
        let width = p.measured().cols as f64 * p.measured().col_pitch_m;
        let height = p.measured().rows as f64 * p.measured().row_pitch_m;
        assert!(
            (0.0..width).contains(&x) && (0.0..height).contains(&y),
            "CoP ({x}, {y})"
        );
        // Lab CoP: the grid placement applied to the grid CoP (angle and origin of the grid).
        let (lx, ly) = (
            s.series("cop_lab_x_m", "measured").unwrap()[f],
            s.series("cop_lab_y_m", "measured").unwrap()[f],
        );
        let (sin, cos) = libm::sincos(p.grid().angle_rad);
        assert!((lx - (p.grid().origin_m.x + cos * x - sin * y)).abs() < 1e-12);
        assert!((ly - (p.grid().origin_m.y + sin * x + cos * y)).abs() < 1e-12);
        // No CoP exactly where there is no load.
        for which in ["measured", "simulated"] {
            let force = s.series("force_n", which).unwrap();
            let cop = s.series("cop_x_m", which).unwrap();
            for (f, (force, cop)) in force.iter().zip(&cop).enumerate() {
                assert_eq!(
                    cop.is_nan(),
                    *force == 0.0,
                    "{which} frame {f}: {force} N, CoP x {cop}"
                );
            }
        }
    }
);

both_targets_test!(
    fn a_stiffer_sole_raises_peaks_and_the_default_model_comes_back_bit_for_bit() {
        let mut s = session(ModelConfig::default());
        let before = s.statistics_json().unwrap();
        let ms = s.prepared().instants().midstance;
        let soft_peak = s.series("peak_kpa", "simulated").unwrap()[ms];
        s.set_model(linear(8e7, 0.0)).unwrap();
        let stiff_peak = s.series("peak_kpa", "simulated").unwrap()[ms];
        // Four times k under the same load: less indentation, smaller contact, higher peaks.
        assert!(
            stiff_peak > 1.2 * soft_peak,
            "{stiff_peak} vs {soft_peak} kPa"
        );
        assert_ne!(s.statistics_json().unwrap(), before);
        s.set_model(ModelConfig::default()).unwrap();
        assert_eq!(
            s.statistics_json().unwrap(),
            before,
            "same model, same numbers"
        );
    }
);

both_targets_test!(
    fn a_bad_model_is_refused_and_changes_nothing() {
        let mut s = session(ModelConfig::default());
        let before = s.statistics_json().unwrap();
        let frame: Vec<f32> = s.frame(Which::Simulated, 60).unwrap().to_vec();
        let err = s.set_model(linear(-1.0, 0.0)).unwrap_err();
        assert!(err.to_string().contains("stiffness"), "{err}");
        let err = s
            .set_model(ModelConfig {
                law: NormalLaw::Neptune(Default::default()),
                regional_stiffness: true,
                ..ModelConfig::default()
            })
            .unwrap_err();
        assert!(err.to_string().contains("regional stiffness"), "{err}");
        assert_eq!(s.statistics_json().unwrap(), before);
        assert_eq!(s.frame(Which::Simulated, 60).unwrap(), frame.as_slice());
        assert_eq!(s.model(), &ModelConfig::default());
    }
);

both_targets_test!(
    fn region_masks_cover_the_foot_with_every_region() {
        let s = session(ModelConfig::default());
        for scheme in ["subarea", "fine"] {
            let names = SessionCore::region_names(scheme).unwrap();
            let mask = s.region_mask(scheme).unwrap();
            assert_eq!(mask.len(), s.maps().cells());
            for k in 1..=names.len() {
                assert!(
                    mask.contains(&(k as u8)),
                    "{scheme} region {} is empty",
                    names[k - 1]
                );
            }
            assert!(mask.iter().all(|&k| usize::from(k) <= names.len()));
        }
        // Peak measured loads at midstance and push off lie in some subarea.
        let subarea = s.region_mask("subarea").unwrap();
        for f in [
            s.prepared().instants().midstance,
            s.prepared().instants().push_off,
        ] {
            let cell = s.maps().peak_cell(Which::Measured, f).unwrap();
            assert_ne!(subarea[cell], 0, "peak of frame {f} outside every subarea");
        }
        assert!(matches!(
            s.region_mask("coarse"),
            Err(SessionError::Scheme(_))
        ));
    }
);

both_targets_test!(
    fn statistics_hold_four_instants_and_leave_out_the_series() {
        let s = session(ModelConfig::default());
        let stats = s.statistics_json().unwrap();
        assert!(stats.get("time_s").is_none());
        let instants = stats["instants"].as_array().unwrap();
        assert_eq!(instants.len(), s.comparison().instants.len());
        for name in ["IC", "LR", "MS", "PO"] {
            assert!(instants.iter().any(|i| i["instant"] == name), "{name}");
        }
        for area in stats["areas"].as_array().unwrap() {
            assert!(area.get("measured").is_none() && area["area_name"].is_string());
        }
        let marks = s.instants();
        assert_eq!(
            marks.iter().map(|m| m.name).collect::<Vec<_>>(),
            ["IC", "LR", "MS", "PO"]
        );
        assert!(marks.windows(2).all(|w| w[0].frame <= w[1].frame));
        assert!(marks
            .iter()
            .all(|m| (0.0..=1.0).contains(&m.stance_fraction)));
        let foot = s.area_series("foot", "measured", "force_n").unwrap();
        assert_eq!(foot.len(), s.comparison().time_s.len());
    }
);

both_targets_test!(
    fn bad_names_and_frames_are_errors_that_say_what_to_use() {
        let s = session(ModelConfig::default());
        let frames = s.maps().frame_count();
        let err = s.frame(Which::Measured, frames).unwrap_err().to_string();
        assert_eq!(
            err,
            format!(
                "frame {frames} does not exist: the trial has {frames} frames (0 to {})",
                frames - 1
            )
        );
        let err = s.series("force", "measured").unwrap_err().to_string();
        assert!(err.contains("force_n"), "{err}");
        assert!(s.series("force_n", "difference").is_err());
        assert!(s.area_series("toes", "measured", "force_n").is_err());
    }
);

both_targets_test!(
    fn adopting_another_sessions_simulation_is_setting_the_model() {
        let model = linear(1.2e7, 0.5);
        // The page's session and a worker's: the worker simulates, the page adopts.
        let worker = session(ModelConfig::default());
        let frames = worker.simulate(&model).unwrap();
        let mut adopted = session(ModelConfig::default());
        adopted.adopt(model.clone(), frames).unwrap();
        let mut set = session(ModelConfig::default());
        set.set_model(model.clone()).unwrap();
        assert_eq!(adopted.model(), set.model());
        assert_eq!(
            format!("{:?}", adopted.comparison()),
            format!("{:?}", set.comparison())
        );
        for f in 0..set.maps().frame_count() {
            assert_eq!(
                adopted.frame(Which::Simulated, f).unwrap(),
                set.frame(Which::Simulated, f).unwrap()
            );
        }
        assert_eq!(
            adopted.series("force_n", "simulated").unwrap(),
            set.series("force_n", "simulated").unwrap()
        );
        // The worker's own session kept its model.
        assert_eq!(worker.model(), &ModelConfig::default());
    }
);

both_targets_test!(
    fn simulated_maps_that_cannot_be_the_sessions_are_refused_and_nothing_changes() {
        let mut s = session(ModelConfig::default());
        let before = format!("{:?}", s.comparison());
        let good = s.simulate(&linear(1.2e7, 0.5)).unwrap();
        let mut short = good.clone();
        short.pop();
        let mut negative = good.clone();
        negative[7] = -1.0;
        let mut nan = good;
        nan[3] = f64::NAN;
        for (frames, expect) in [
            (short, "values, but"),
            (negative, "value 7 is -1"),
            (nan, "value 3 is NaN"),
        ] {
            let error = s.adopt(linear(1.2e7, 0.5), frames).unwrap_err().to_string();
            assert!(error.contains(expect), "{error}");
            assert!(matches!(
                s.adopt(linear(1.2e7, 0.5), vec![]),
                Err(SessionError::Simulated { .. })
            ));
        }
        assert_eq!(s.model(), &ModelConfig::default());
        assert_eq!(format!("{:?}", s.comparison()), before);
    }
);
