//! What the sensor model does to the noiseless maps: each effect alone, on the truth stance.

mod common;

use stancelab_synth::synthesize_detailed;

/// Frames carrying at least this much (N) are compared relatively; below, the relative error
/// of a near-empty frame says nothing.
const LOADED_N: f64 = 1.0;

#[test]
fn ideal_sensor_preserves_the_truth_force_every_frame() {
    let model = common::ideal_model();
    let s = synthesize_detailed(&model, 3).unwrap();
    assert_eq!(
        s.truth.max_force_off_grid_n, 0.0,
        "the plate must cover the foot"
    );
    let cells = model.sensor.grid.rows * model.sensor.grid.cols;
    let area = model.sensor.grid.row_pitch_m * model.sensor.grid.col_pitch_m;
    let pressure = &s.trial.pressure[0];
    let mut compared = 0;
    for (k, truth_n) in s.truth.element_force_n.iter().enumerate() {
        let read_n: f64 = s.reading_pa[k * cells..(k + 1) * cells].iter().sum::<f64>() * area;
        if *truth_n < LOADED_N {
            continue;
        }
        compared += 1;
        // Area overlap and linear interpolation keep force to rounding: 1e-9 relative.
        assert!(
            (read_n - truth_n).abs() <= 1e-9 * truth_n,
            "frame {k}: read {read_n} N, truth {truth_n} N"
        );
        // Stored as f32: 2^-24 relative per cell, summed over cells: 1e-6 relative.
        let stored_n = pressure.total_force_n(k).unwrap();
        assert!(
            (stored_n - truth_n).abs() <= 1e-6 * truth_n,
            "frame {k} stored"
        );
    }
    assert!(compared > 50, "only {compared} loaded frames");
    // Sensor times coincide with the simulated frames here, so the truth is the solved load,
    // which the load-driven solver matches to 1e-6 of the load (its force tolerance) plus the
    // clamped 20 N floor of that tolerance.
    for (k, f) in s.stance.frames.iter().enumerate() {
        let t = s.truth.t_s[k];
        assert!((s.stance.t_s[k] - t).abs() < 1e-12);
        assert!((s.truth.element_force_n[k] - f.force_n.z).abs() <= 1e-9 * f.force_n.z.max(1.0));
    }
}

#[test]
fn saturation_clips_exactly_at_the_ceiling() {
    let mut model = common::ideal_model();
    let ceiling = 150e3;
    model.sensor.saturation_pa = Some(ceiling);
    let s = synthesize_detailed(&model, 3).unwrap();
    let mut clipped = 0;
    for (read, truth) in s.reading_pa.iter().zip(&s.noiseless_pa) {
        if *truth > ceiling {
            assert_eq!(*read, ceiling);
            clipped += 1;
        } else {
            assert_eq!(read, truth);
        }
    }
    assert!(
        clipped > 10,
        "the stance must exceed the ceiling somewhere ({clipped} cells)"
    );
    let peak = s.trial.pressure[0]
        .frames_pa
        .iter()
        .copied()
        .fold(0.0f32, f32::max);
    assert_eq!(peak, ceiling as f32);
}

#[test]
fn threshold_zeroes_readings_below_it() {
    let mut model = common::ideal_model();
    let threshold = 40e3;
    model.sensor.threshold_pa = threshold;
    let s = synthesize_detailed(&model, 3).unwrap();
    let (mut zeroed, mut kept) = (0, 0);
    for (read, truth) in s.reading_pa.iter().zip(&s.noiseless_pa) {
        if *truth < threshold {
            assert_eq!(*read, 0.0);
            zeroed += usize::from(*truth > 0.0);
        } else {
            assert_eq!(read, truth);
            kept += 1;
        }
    }
    assert!(zeroed > 100 && kept > 100, "zeroed {zeroed}, kept {kept}");
}

#[test]
fn blur_preserves_total_force_and_lowers_peaks() {
    let mut model = common::ideal_model();
    let sigma = 1.5;
    model.sensor.blur_sigma_cells = Some(sigma);
    // A plate with 5 cells (> 3 sigma, the kernel's reach) of margin around the previous one.
    model.sensor.grid.rows += 10;
    model.sensor.grid.cols += 10;
    model.sensor.grid.origin_m -= glam::DVec2::splat(5.0 * 0.005);
    let s = synthesize_detailed(&model, 3).unwrap();
    let cells = model.sensor.grid.rows * model.sensor.grid.cols;
    for (k, truth_n) in s.truth.element_force_n.iter().enumerate() {
        let read = &s.reading_pa[k * cells..(k + 1) * cells];
        let read_n: f64 = read.iter().sum::<f64>() * 25e-6;
        if *truth_n >= LOADED_N {
            // Normalised kernel, nothing spread off the grid: rounding only.
            assert!(
                (read_n - truth_n).abs() <= 1e-9 * truth_n,
                "frame {k}: {read_n} vs {truth_n}"
            );
        }
    }
    assert!(s.truth.measured.peaks.foot_pa < 0.95 * s.truth.noiseless.peaks.foot_pa);
}

#[test]
fn noise_has_the_requested_spread_off_the_foot() {
    let mut model = common::ideal_model();
    model.sensor.noise_sd_pa = 3e3;
    let s = synthesize_detailed(&model, 9).unwrap();
    // Unloaded cells read max(0, noise): half are 0, the rest half-normal with mean
    // sd sqrt(2/pi) each; over the unloaded cells the mean reading is sd / sqrt(2 pi).
    let unloaded: Vec<f64> = s
        .reading_pa
        .iter()
        .zip(&s.noiseless_pa)
        .filter(|(_, t)| **t == 0.0)
        .map(|(r, _)| *r)
        .collect();
    let n = unloaded.len() as f64;
    let mean = unloaded.iter().sum::<f64>() / n;
    let expected = 3e3 / (2.0 * std::f64::consts::PI).sqrt();
    // n > 10^5 cells: standard error of the mean below 0.3 % of it; allow 2 %.
    assert!(n > 1e5);
    assert!(
        (mean - expected).abs() < 0.02 * expected,
        "mean {mean} vs {expected}"
    );
    let zeros = unloaded.iter().filter(|r| **r == 0.0).count() as f64 / n;
    assert!((zeros - 0.5).abs() < 0.01, "zero fraction {zeros}");
}

#[test]
fn insole_mask_masks_cells_off_the_outline_only() {
    let mut model = common::ideal_model();
    model.sensor.insole_mask = true;
    let s = synthesize_detailed(&model, 3).unwrap();
    let p = &s.trial.pressure[0];
    let masked = p.masked_cell_count();
    assert!(
        masked > p.cells() / 3 && masked < p.cells(),
        "{masked} of {} masked",
        p.cells()
    );
    let cells = p.cells();
    for (k, truth_n) in s.truth.element_force_n.iter().enumerate() {
        if *truth_n < 100.0 {
            continue;
        }
        let frame = &s.reading_pa[k * cells..(k + 1) * cells];
        assert!(frame.iter().zip(&p.mask).all(|(v, m)| *m || *v == 0.0));
        // The mask is the flat foot's outline: until the heel rises (60 % of stance) the load
        // stays on it but for the rounded heel edge at loading response (measured: at least
        // 98.9 %, 85.5 kg default); at push-off the toes, hinged above the
        // ground, roll about 1 cm forward of it (measured: at most 9 % off, at 85 %).
        let kept = frame.iter().sum::<f64>() * 25e-6;
        let stance_fraction = s.truth.t_s[k] / model.walking.duration_s;
        let least = if stance_fraction <= 0.6 { 0.98 } else { 0.88 };
        assert!(
            kept >= least * truth_n,
            "frame {k}: {kept} of {truth_n} N on sensors"
        );
    }
}
