//! `stancelab fit-footprint`: fit the parametric sole's outline to a peak-pressure image.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_core::geometry::footprint::{fit_footprint, FitOptions, PressureImage};
use stancelab_core::geometry::{Side, SoleMesh};
use stancelab_meshio::write_obj;
use stancelab_trial::read_image_csv;

use crate::io;

/// Arguments of `stancelab fit-footprint`.
#[derive(Args, Debug)]
pub struct FootprintArgs {
    /// Image as CSV: one line per row, comma-separated values in any pressure unit (rows along
    /// the foot or across it; seen from above). Empty or NaN cells are masked.
    pub image: PathBuf,
    /// Cell pitch, mm (both axes).
    #[arg(long, default_value_t = 5.0, value_parser = crate::finite_f64)]
    pub pitch_mm: f64,
    /// Loaded-cell threshold as a fraction of the image's peak.
    #[arg(long, default_value_t = 0.05, value_parser = crate::finite_f64)]
    pub threshold: f64,
    /// Also write the fitted sole, placed on the image, as an OBJ mesh (metres).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Fits and returns the fit as JSON.
pub fn run(args: &FootprintArgs) -> Result<serde_json::Value> {
    let bytes = io::read_bytes(&args.image)?;
    let csv = read_image_csv(&bytes, &args.image.display().to_string())?;
    let pitch = args.pitch_mm * 1e-3;
    let image = PressureImage {
        values: &csv.values,
        rows: csv.rows,
        cols: csv.cols,
        pitch_row_m: pitch,
        pitch_col_m: pitch,
    };
    let options = FitOptions {
        threshold_fraction: args.threshold,
        ..FitOptions::default()
    };
    let fit = fit_footprint(&image, &options)
        .with_context(|| format!("fitting {}", args.image.display()))?;
    if let Some(out) = &args.out {
        let sole = SoleMesh::generate(&fit.params)?;
        let mut placed = sole.mesh.clone();
        for p in &mut placed.positions {
            let xy = fit.placement.apply(*p);
            *p = glam::DVec3::new(xy.x, xy.y, p.z);
        }
        io::write_bytes(out, &write_obj(&placed))?;
    }
    Ok(json!({
        "side": match fit.shape.side { Side::Left => "left", Side::Right => "right" },
        "foot_length_m": fit.params.foot_length_m,
        "foot_width_m": fit.params.foot_width_m,
        "footprint_length_m": fit.shape.length_m,
        "footprint_width_m": fit.shape.width_m,
        "heel_point_m": fit.shape.heel_point_m.to_array(),
        "axis": fit.shape.axis.to_array(),
        "rotation_rad": fit.placement.rotation_rad,
        "translation_m": fit.placement.translation_m.to_array(),
        "loaded_cells": fit.loaded_cells,
        "iou": fit.iou,
    }))
}
