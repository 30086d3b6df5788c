//! Fitting the sole to the MUN104 mean peak-pressure templates (Pataky et al. 2011; EMED, 5 mm).

use stancelab_core::geometry::footprint::{fit_footprint, FitOptions, FootprintFit, PressureImage};
use stancelab_core::geometry::Side;

/// EMED plate cell pitch of the templates, m (shared/data/real/SOURCES.md).
const PITCH_M: f64 = 0.005;

/// Reads a template: 63 lines of 27 comma-separated integers, no header.
fn template(name: &str) -> (Vec<f64>, usize, usize) {
    let text = stancelab_testdata::shared_text(&format!("data/real/mun104_emed_template/{name}"));
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    let cols = rows[0].len();
    assert!(rows.iter().all(|r| r.len() == cols), "{name}: ragged rows");
    (rows.concat(), rows.len(), cols)
}

fn fit(name: &str, threshold_fraction: f64) -> FootprintFit {
    let (values, rows, cols) = template(name);
    assert_eq!((rows, cols), (63, 27), "{name}: the template is 63 x 27");
    let image = PressureImage {
        values: &values,
        rows,
        cols,
        pitch_row_m: PITCH_M,
        pitch_col_m: PITCH_M,
    };
    let options = FitOptions {
        threshold_fraction,
        ..FitOptions::default()
    };
    fit_footprint(&image, &options).unwrap()
}

#[test]
fn side_size_and_outline_of_the_mun104_templates() {
    for (name, side) in [("MUN104R.csv", Side::Right), ("MUN104L.csv", Side::Left)] {
        let f = fit(name, FitOptions::default().threshold_fraction);
        println!(
            "{name}: {:?}, foot {:.4} x {:.4} m, footprint {:.4} x {:.4} m, axis {:?}, heel {:?}, \
             midfoot offset {:.4} m, IoU {:.3} over {} cells, rotation {:.1} deg",
            f.shape.side,
            f.params.foot_length_m,
            f.params.foot_width_m,
            f.shape.length_m,
            f.shape.width_m,
            f.shape.axis,
            f.shape.heel_point_m,
            f.shape.midfoot_offset_m,
            f.iou,
            f.loaded_cells,
            f.placement.rotation_rad.to_degrees()
        );
        // The arch side: the file names say which foot.
        assert_eq!(f.shape.side, side, "{name}");
        // The templates run heel (row 5) to toes (row 57) down the rows.
        assert!(f.shape.axis.y > 0.99, "{name}: axis {:?}", f.shape.axis);
        assert!(
            (0.015..0.035).contains(&f.shape.heel_point_m.y),
            "{name}: heel {:?}",
            f.shape.heel_point_m
        );
        // A mean adult footprint, normalised (Pataky et al. 2011): the loaded length spans 52-53
        // cells; the fitted foot is within the healthy cohort of seed 000 Table 1 (28.4 +- 1.9 cm
        // long, 10.6 +- 0.9 cm wide) to +-2 SD.
        assert!(
            (0.245..0.32).contains(&f.params.foot_length_m),
            "{name}: length {}",
            f.params.foot_length_m
        );
        assert!(
            (0.088..0.124).contains(&f.params.foot_width_m),
            "{name}: width {}",
            f.params.foot_width_m
        );
        // The sole's outline and relief were tuned on the right template (measured IoU 0.83); the
        // left one (0.81) is a check on data the shape was not drawn from. One cell of error
        // along the whole perimeter (about 120 of 500 cells) would cost about 0.2, so 0.80 means
        // the outlines agree to well within a cell over most of the perimeter.
        assert!(f.iou > 0.80, "{name}: IoU {}", f.iou);
    }
}

#[test]
fn side_is_robust_to_the_threshold() {
    for (name, side) in [("MUN104R.csv", Side::Right), ("MUN104L.csv", Side::Left)] {
        // Up to 10 % of the peak the lateral midfoot band stays loaded; at 20 % (about 80 of 392)
        // it vanishes in the mean template (midfoot peaks 35-60) and the side is not told
        // reliably (the right template then reads as left): a documented limit.
        for fraction in [0.02, 0.05, 0.10] {
            let f = fit(name, fraction);
            println!(
                "{name} at {fraction}: IoU {:.3}, foot {:.4} x {:.4} m",
                f.iou, f.params.foot_length_m, f.params.foot_width_m
            );
            assert_eq!(f.shape.side, side, "{name} at {fraction}");
            // Other thresholds change the outline, the contact depth stays: a looser bound.
            assert!(f.iou > 0.65, "{name} at {fraction}: IoU {}", f.iou);
        }
    }
}
