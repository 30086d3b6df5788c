//! Writing the stancelab pressure CSV (the layout is in the parent module's documentation).

use std::fmt::Write as _;

use super::super::geometry::AnteriorDirection;
use super::super::MeasuredPressure;
use super::{SIGNATURE, VERSION};
use crate::error::TrialError;

/// Writes a gridded recording as stancelab pressure CSV, in Pa with SI header keys, so that
/// [`import_pressure`](crate::pressure::import_pressure) reads back exactly the same frames, mask, pitches, rate and times.
///
/// # Errors
/// [`TrialError::Invalid`] for a recording that fails [`MeasuredPressure::validate`] or is not a grid.
pub fn write_pressure_csv(recording: &MeasuredPressure) -> Result<String, TrialError> {
    recording.validate()?;
    let Some((row_pitch_m, col_pitch_m, sensor_area_m2)) = recording.layout.grid_m() else {
        return Err(TrialError::invalid(
            "pressure recording",
            "only grid layouts can be written as CSV",
        ));
    };
    let anterior = match recording.placement.anterior {
        AnteriorDirection::PlusX => "plus_x",
        AnteriorDirection::MinusX => "minus_x",
        AnteriorDirection::PlusY => "plus_y",
        AnteriorDirection::MinusY => "minus_y",
    };
    let mut out = String::new();
    // Writing to a String cannot fail, so the fmt::Result values below are always Ok.
    let _ = writeln!(out, "{SIGNATURE}: {VERSION}");
    let _ = writeln!(
        out,
        "# rows: {}\n# cols: {}",
        recording.rows, recording.cols
    );
    let _ = writeln!(
        out,
        "# row_pitch_m: {row_pitch_m:?}\n# col_pitch_m: {col_pitch_m:?}"
    );
    let _ = writeln!(
        out,
        "# sensor_area_m2: {sensor_area_m2:?}\n# rate_hz: {:?}",
        recording.rate_hz
    );
    let _ = writeln!(out, "# units: Pa\n# frames: {}", recording.frame_count());
    let _ = writeln!(
        out,
        "# original_units: {}\n# anterior: {anterior}",
        recording.original_units
    );
    let _ = writeln!(out, "# start_time_s: {:?}", recording.start_time_s);
    let [x_m, y_m] = recording.placement.origin_m;
    let _ = writeln!(
        out,
        "# origin_m: {x_m:?}, {y_m:?}\n# angle_rad: {:?}",
        recording.placement.angle_rad
    );
    out.push_str("t_s");
    for cell in 0..recording.cells() {
        let _ = write!(out, ",c{cell}");
    }
    out.push('\n');
    for frame in 0..recording.frame_count() {
        let _ = write!(out, "{:?}", recording.time_s(frame));
        for (cell, value) in recording
            .frame(frame)
            .unwrap_or_default()
            .iter()
            .enumerate()
        {
            if recording.mask.get(cell).copied().unwrap_or(false) {
                let _ = write!(out, ",{value:?}");
            } else {
                out.push(',');
            }
        }
        out.push('\n');
    }
    Ok(out)
}
