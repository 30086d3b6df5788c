//! Tekscan F-Scan ASCII movie export (`.asf`).
//!
//! Layout (Tekscan Research 6.x, e.g. FrasP01L.asf of SOURCES.md): `KEY value` header lines (`ROWS 60`,
//! `COLS 21`, `ROW_SPACING 5.08 mm`, `COL_SPACING 5.08 mm`, `SENSEL_AREA 25.8064 mm2`,
//! `SECONDS_PER_FRAME 0.032`, `UNITS KPa`, `START_FRAME 1`, `END_FRAME 205`, free text after `COMMENTS:`),
//! then `ASCII_DATA @@`; each frame is a `Frame N` line and ROWS comma-separated lines of COLS cells, where `B`
//! marks a cell outside the insole outline (masked); the file ends with `@@`. Row 0 is at the toes.
//!
//! Handedness: F-Scan writes the insole image as seen from above (the dorsal view its software
//! shows), row 0 at the top and column 0 on the left: the right insole's toe end sits on the
//! left (the big-toe side). stancelab's grid frame is right-handed seen from above (x along the
//! columns, y along the rows, z up), in which that image, read as it is, would be mirrored (a
//! right insole would have the outline of a left one). Each row's columns are therefore reversed
//! on import: grid column `cols - 1 - c` is file column `c`, a half turn of the image, not a
//! mirror. Error messages name the file's own rows and columns.

use std::collections::BTreeMap;

use super::geometry::{AnteriorDirection, GridPlacement, SensorLayout};
use super::text::{check_size, number_and_unit, numbered_lines, reserve_bound, text_of};
use super::units::{
    metres_per, square_metres_per, PressureUnit, AREA_UNITS_ACCEPTED, LENGTH_UNITS_ACCEPTED,
};
use super::{ImportOptions, MeasuredPressure};
use crate::error::TrialError;
use crate::model::{Provenance, Trial};

/// The header, as `KEY -> (line, value)`.
struct Header<'a> {
    file: &'a str,
    entries: BTreeMap<String, (usize, String)>,
}

impl Header<'_> {
    fn value(&self, key: &str, hint: &str) -> Result<(usize, &str), TrialError> {
        self.entries
            .get(key)
            .map(|(line, value)| (*line, value.as_str()))
            .ok_or_else(|| TrialError::MissingHeaderKey {
                file: self.file.to_owned(),
                key: key.to_owned(),
                hint: hint.to_owned(),
            })
    }

    fn bad(&self, line: usize, key: &str, value: &str, reason: &str) -> TrialError {
        TrialError::BadHeaderValue {
            file: self.file.to_owned(),
            line,
            key: key.to_owned(),
            value: value.to_owned(),
            reason: reason.to_owned(),
        }
    }

    fn count(&self, key: &str) -> Result<Option<u64>, TrialError> {
        let Some((line, value)) = self.entries.get(key) else {
            return Ok(None);
        };
        value
            .trim()
            .parse::<u64>()
            .map(Some)
            .map_err(|_| self.bad(*line, key, value, "expected a whole number"))
    }

    fn required_count(&self, key: &str) -> Result<usize, TrialError> {
        let (line, value) = self.value(
            key,
            "an F-Scan ASCII export always has ROWS and COLS; export again",
        )?;
        match value.trim().parse::<usize>() {
            Ok(count) if count > 0 => Ok(count),
            _ => Err(self.bad(line, key, value, "expected a whole number above 0")),
        }
    }

    /// A positive quantity with a unit, converted with `per_unit` (e.g. `5.08 mm` -> 0.00508 m).
    fn quantity(
        &self,
        key: &str,
        per_unit: fn(&str) -> Option<f64>,
        quantity: &'static str,
        accepted: &'static str,
    ) -> Result<Option<f64>, TrialError> {
        let Some((line, value)) = self.entries.get(key) else {
            return Ok(None);
        };
        let (number, unit) = number_and_unit(value)
            .filter(|(number, _)| number.is_finite() && *number > 0.0)
            .ok_or_else(|| self.bad(*line, key, value, "expected a positive number and a unit"))?;
        let factor = per_unit(unit).ok_or_else(|| TrialError::UnknownUnits {
            file: self.file.to_owned(),
            line: *line,
            quantity,
            units: unit.to_owned(),
            accepted,
        })?;
        Ok(Some(number * factor))
    }
}

/// Imports an F-Scan ASCII export. See the module documentation for the layout.
pub(crate) fn import_asf(
    bytes: &[u8],
    file: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let text = text_of(bytes);
    let mut lines = numbered_lines(&text);
    let mut header = Header {
        file,
        entries: BTreeMap::new(),
    };
    let mut comments = Vec::new();
    let mut last_line = 0;
    let mut found_data = false;
    for (line_number, line) in lines.by_ref() {
        last_line = line_number;
        let line = line.trim();
        if line.starts_with("ASCII_DATA") {
            found_data = true;
            break;
        }
        let (key, value) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let is_key = !key.is_empty()
            && key
                .trim_end_matches(':')
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_');
        if is_key {
            header.entries.insert(
                key.trim_end_matches(':').to_owned(),
                (line_number, value.trim().to_owned()),
            );
        } else if !line.is_empty() {
            comments.push(line.to_owned());
        }
    }
    if !found_data {
        return Err(TrialError::truncated(
            file,
            last_line,
            "no `ASCII_DATA` line ends the header",
        ));
    }

    let rows = header.required_count("ROWS")?;
    let cols = header.required_count("COLS")?;
    let cells = rows.saturating_mul(cols);
    let length = |key| header.quantity(key, metres_per, "length", LENGTH_UNITS_ACCEPTED);
    let missing = |key: &str| TrialError::MissingHeaderKey {
        file: file.to_owned(),
        key: key.to_owned(),
        hint: "the cell pitch is needed for areas and positions; add e.g. `ROW_SPACING 5.08 mm`"
            .to_owned(),
    };
    let row_pitch_m = length("ROW_SPACING")?.ok_or_else(|| missing("ROW_SPACING"))?;
    let col_pitch_m = length("COL_SPACING")?.ok_or_else(|| missing("COL_SPACING"))?;
    let sensel_area = header.quantity(
        "SENSEL_AREA",
        square_metres_per,
        "area",
        AREA_UNITS_ACCEPTED,
    )?;
    let (period_line, period_text) =
        header.value("SECONDS_PER_FRAME", "add e.g. `SECONDS_PER_FRAME 0.032`")?;
    let seconds_per_frame = period_text
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|period| period.is_finite() && *period > 0.0)
        .ok_or_else(|| {
            header.bad(
                period_line,
                "SECONDS_PER_FRAME",
                period_text,
                "expected a positive number",
            )
        })?;
    let (units_line, units_text) =
        header.value("UNITS", "export calibrated pressure (e.g. `UNITS KPa`)")?;
    let unit = PressureUnit::parse_or_error(units_text, file, units_line)?;
    let start_frame = header.count("START_FRAME")?;
    let end_frame = header.count("END_FRAME")?;
    let claimed_frames = match (start_frame, end_frame) {
        (Some(start), Some(end)) if end >= start => Some((end - start).saturating_add(1)),
        (Some(start), Some(end)) => {
            let (line, value) = header.value("END_FRAME", "")?;
            let reason = format!("END_FRAME {end} is before START_FRAME {start}");
            return Err(header.bad(line, "END_FRAME", value, &reason));
        }
        _ => None,
    };
    let limit = options.max_values;
    check_size(file, 1, cells as u64, limit, "ROWS x COLS")?;
    if let Some(frames) = claimed_frames {
        check_size(
            file,
            frames,
            cells as u64,
            limit,
            "START_FRAME..END_FRAME in the header",
        )?;
    }

    let frames = read_frames(
        lines,
        file,
        rows,
        cols,
        unit.pa_per_unit(),
        start_frame,
        claimed_frames,
        text.len(),
        limit,
    )?;

    let mut provenance = Provenance::new(file, "tekscan-asf");
    for (key, (_, value)) in &header.entries {
        provenance.metadata.insert(key.clone(), value.clone());
    }
    if !comments.is_empty() {
        provenance
            .metadata
            .insert("COMMENTS".to_owned(), comments.join("\n"));
    }
    let sensor_area_m2 = sensel_area.unwrap_or_else(|| {
        provenance.notes.push(
            "no SENSEL_AREA in the header: cell area taken as ROW_SPACING x COL_SPACING".to_owned(),
        );
        row_pitch_m * col_pitch_m
    });
    let recording = MeasuredPressure {
        rows,
        cols,
        layout: SensorLayout::Grid {
            row_pitch_m,
            col_pitch_m,
            sensor_area_m2,
        },
        placement: GridPlacement::unplaced(AnteriorDirection::MinusY),
        rate_hz: 1.0 / seconds_per_frame,
        start_time_s: start_frame.unwrap_or(1).saturating_sub(1) as f64 * seconds_per_frame,
        frames_pa: frames.values,
        mask: frames.mask,
        original_units: units_text.trim().to_owned(),
        foot: options.foot,
    };
    Ok(Trial {
        pressure: vec![recording],
        provenance: vec![provenance],
        ..Trial::default()
    })
}

/// Frames read from the data section.
struct Frames {
    values: Vec<f32>,
    mask: Vec<bool>,
}

/// Reads `Frame N` blocks until `@@`. Masked (`B`) cells are stored as 0.0 and must be the same in every frame.
#[allow(clippy::too_many_arguments)]
fn read_frames<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    file: &str,
    rows: usize,
    cols: usize,
    pa_per_unit: f64,
    start_frame: Option<u64>,
    claimed_frames: Option<u64>,
    text_len: usize,
    limit: u64,
) -> Result<Frames, TrialError> {
    let cells = rows * cols;
    let capacity = reserve_bound(
        claimed_frames.unwrap_or(0).saturating_mul(cells as u64),
        text_len,
    );
    let mut values: Vec<f32> = Vec::with_capacity(capacity);
    let mut mask: Vec<bool> = Vec::with_capacity(cells);
    let mut frame = 0_usize; // frames started so far = 1-based number of the current frame
    let mut frame_cells = 0_usize;
    let mut last_number: Option<u64> = None;
    let mut last_line = 0;
    let mut closed = false;
    let cell_count_error = |line: usize, frame: usize, got: usize| TrialError::FrameCellCount {
        file: file.to_owned(),
        line,
        frame,
        got,
        rows,
        cols,
        expected: cells,
    };
    for (line_number, raw) in lines {
        last_line = line_number;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if line == "@@" || line.starts_with("Frame") {
            if frame > 0 && frame_cells != cells {
                return Err(cell_count_error(line_number, frame, frame_cells));
            }
            if line == "@@" {
                closed = true;
                break;
            }
            let number =
                line["Frame".len()..]
                    .trim()
                    .parse::<u64>()
                    .map_err(|_| TrialError::BadTiming {
                        file: file.to_owned(),
                        line: line_number,
                        detail: format!("`{line}` is not `Frame <number>`"),
                    })?;
            let expected = last_number
                .map(|previous| previous.saturating_add(1))
                .or(start_frame);
            if expected.is_some_and(|expected| expected != number) {
                return Err(TrialError::BadTiming {
                    file: file.to_owned(),
                    line: line_number,
                    detail: format!("frame number {number} follows {last_number:?} (START_FRAME {start_frame:?})"),
                });
            }
            last_number = Some(number);
            frame += 1;
            frame_cells = 0;
            check_size(
                file,
                frame as u64,
                cells as u64,
                limit,
                "frames found in the data",
            )?;
            continue;
        }
        if frame == 0 {
            return Err(TrialError::malformed(
                file,
                format!("line {line_number}: data before the first `Frame` line"),
            ));
        }
        let mut row_cells = 0;
        for token in line.split(',') {
            let token = token.trim();
            let cell = frame_cells + row_cells;
            row_cells += 1;
            if cell >= cells {
                continue; // counted, reported when the frame ends
            }
            let inside = token != "B";
            let value = if inside {
                let value = token
                    .parse::<f64>()
                    .ok()
                    .filter(|value| value.is_finite())
                    .ok_or_else(|| TrialError::BadNumber {
                        file: file.to_owned(),
                        line: line_number,
                        frame,
                        cell,
                        text: token.to_owned(),
                        hint: "; F-Scan cells are numbers or `B` (outside the insole)",
                    })?;
                (value * pa_per_unit) as f32
            } else {
                0.0
            };
            if frame == 1 {
                mask.push(inside);
            } else {
                super::check_mask_unchanged(&mask, cell, inside, file, line_number, frame)?;
            }
            values.push(value);
        }
        if row_cells != cols {
            let got = frame_cells + row_cells;
            return Err(TrialError::malformed(
                file,
                format!("line {line_number}: frame {frame} has a row of {row_cells} cells, expected COLS = {cols} (frame total so far {got})"),
            ));
        }
        frame_cells += row_cells;
    }
    if !closed {
        return Err(TrialError::truncated(
            file,
            last_line,
            format!("no closing `@@` after frame {frame}"),
        ));
    }
    if let Some(claimed) = claimed_frames {
        if claimed != frame as u64 {
            return Err(TrialError::truncated(
                file,
                last_line,
                format!("found {frame} frames but START_FRAME..END_FRAME says {claimed}"),
            ));
        }
    }
    if frame == 0 {
        return Err(TrialError::truncated(
            file,
            last_line,
            "no frames after ASCII_DATA",
        ));
    }
    // File column c is grid column cols - 1 - c (module docs: the image is seen from above).
    for row in values.chunks_exact_mut(cols.max(1)) {
        row.reverse();
    }
    for row in mask.chunks_exact_mut(cols.max(1)) {
        row.reverse();
    }
    Ok(Frames { values, mask })
}
