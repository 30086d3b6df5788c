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

use super::geometry::{AnteriorDirection, GridPlacement, SensorLayout};
use super::text::{
    check_header_size, check_size, number_and_unit, numbered_lines, reserve_bound, HeaderMap,
};
use super::units::{
    metres_per, square_metres_per, stored_pa, PressureUnit, AREA_UNITS_ACCEPTED,
    LENGTH_UNITS_ACCEPTED,
};
use super::{ImportOptions, MeasuredPressure};
use crate::error::TrialError;
use crate::model::{Provenance, Trial};

/// A whole number under `key`, if present.
fn count(header: &HeaderMap<'_>, key: &str) -> Result<Option<u64>, TrialError> {
    let Some((line, value)) = header.get(key) else {
        return Ok(None);
    };
    value
        .trim()
        .parse::<u64>()
        .map(Some)
        .map_err(|_| header.bad(line, key, value, "expected a whole number"))
}

/// A whole number above 0 under `key`, which must be present.
fn required_count(header: &HeaderMap<'_>, key: &str) -> Result<usize, TrialError> {
    let hint = "an F-Scan ASCII export always has ROWS and COLS; export again";
    let (line, value) = header.require(key, hint)?;
    match value.trim().parse::<usize>() {
        Ok(count) if count > 0 => Ok(count),
        _ => Err(header.bad(line, key, value, "expected a whole number above 0")),
    }
}

/// A positive quantity with a unit, converted with `per_unit` (e.g. `5.08 mm` -> 0.00508 m).
fn quantity(
    header: &HeaderMap<'_>,
    key: &str,
    per_unit: fn(&str) -> Option<f64>,
    quantity: &'static str,
    accepted: &'static str,
) -> Result<Option<f64>, TrialError> {
    let Some((line, value)) = header.get(key) else {
        return Ok(None);
    };
    let (number, unit) = number_and_unit(value)
        .filter(|(number, _)| number.is_finite() && *number > 0.0)
        .ok_or_else(|| header.bad(line, key, value, "expected a positive number and a unit"))?;
    let factor = per_unit(unit).ok_or_else(|| TrialError::UnknownUnits {
        file: header.file.to_owned(),
        line,
        quantity,
        units: unit.to_owned(),
        accepted,
    })?;
    Ok(Some(number * factor))
}

/// The `KEY value` lines up to `ASCII_DATA`, and the free-text comment lines among them.
fn read_header<'a, 'b>(
    lines: &mut impl Iterator<Item = (usize, &'b str)>,
    file: &'a str,
) -> Result<(HeaderMap<'a>, Vec<String>), TrialError> {
    let mut header = HeaderMap::new(file);
    let mut comments = Vec::new();
    let mut last_line = 0;
    for (line_number, line) in lines.by_ref() {
        last_line = line_number;
        let line = line.trim();
        if line.starts_with("ASCII_DATA") {
            return Ok((header, comments));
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
    Err(TrialError::truncated(
        file,
        last_line,
        "no `ASCII_DATA` line ends the header",
    ))
}

/// What the header says about the grid and its frames.
struct AsfGrid {
    rows: usize,
    cols: usize,
    row_pitch_m: f64,
    col_pitch_m: f64,
    sensel_area_m2: Option<f64>,
    seconds_per_frame: f64,
    unit: PressureUnit,
    units_text: String,
    start_frame: Option<u64>,
    claimed_frames: Option<u64>,
}

/// Reads the grid size, pitches, sensel area, frame period, units and frame range.
fn read_grid(header: &HeaderMap<'_>) -> Result<AsfGrid, TrialError> {
    let rows = required_count(header, "ROWS")?;
    let cols = required_count(header, "COLS")?;
    let length = |key| quantity(header, key, metres_per, "length", LENGTH_UNITS_ACCEPTED);
    let missing = |key: &str| TrialError::MissingHeaderKey {
        file: header.file.to_owned(),
        key: key.to_owned(),
        hint: "the cell pitch is needed for areas and positions; add e.g. `ROW_SPACING 5.08 mm`"
            .to_owned(),
    };
    let row_pitch_m = length("ROW_SPACING")?.ok_or_else(|| missing("ROW_SPACING"))?;
    let col_pitch_m = length("COL_SPACING")?.ok_or_else(|| missing("COL_SPACING"))?;
    let sensel_area_m2 = quantity(
        header,
        "SENSEL_AREA",
        square_metres_per,
        "area",
        AREA_UNITS_ACCEPTED,
    )?;
    let (period_line, period_text) =
        header.require("SECONDS_PER_FRAME", "add e.g. `SECONDS_PER_FRAME 0.032`")?;
    let seconds_per_frame = period_text
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|period| period.is_finite() && *period > 0.0)
        .ok_or_else(|| {
            let reason = "expected a positive number";
            header.bad(period_line, "SECONDS_PER_FRAME", period_text, reason)
        })?;
    let (units_line, units_text) =
        header.require("UNITS", "export calibrated pressure (e.g. `UNITS KPa`)")?;
    let unit = PressureUnit::parse_or_error(units_text, header.file, units_line)?;
    let start_frame = count(header, "START_FRAME")?;
    let end_frame = count(header, "END_FRAME")?;
    let claimed_frames = match (start_frame, end_frame) {
        (Some(start), Some(end)) if end >= start => Some((end - start).saturating_add(1)),
        (Some(start), Some(end)) => {
            let (line, value) = header.require("END_FRAME", "")?;
            let reason = format!("END_FRAME {end} is before START_FRAME {start}");
            return Err(header.bad(line, "END_FRAME", value, &reason));
        }
        _ => None,
    };
    Ok(AsfGrid {
        rows,
        cols,
        row_pitch_m,
        col_pitch_m,
        sensel_area_m2,
        seconds_per_frame,
        unit,
        units_text: units_text.trim().to_owned(),
        start_frame,
        claimed_frames,
    })
}

/// Imports an F-Scan ASCII export. See the module documentation for the layout.
pub(crate) fn import_asf(
    text: &str,
    file: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let mut lines = numbered_lines(text);
    let (header, comments) = read_header(&mut lines, file)?;
    let grid = read_grid(&header)?;
    let cells = grid.rows.saturating_mul(grid.cols);
    let claimed = "START_FRAME..END_FRAME in the header";
    check_header_size(
        file,
        cells,
        grid.claimed_frames,
        options.max_values,
        "ROWS x COLS",
        claimed,
    )?;
    let frames = read_frames(lines, file, &grid, text.len(), options.max_values)?;

    let mut provenance = Provenance::new(file, "tekscan-asf");
    header.record_in(&mut provenance);
    if !comments.is_empty() {
        provenance
            .metadata
            .insert("COMMENTS".to_owned(), comments.join("\n"));
    }
    let sensor_area_m2 = grid.sensel_area_m2.unwrap_or_else(|| {
        provenance.notes.push(
            "no SENSEL_AREA in the header: cell area taken as ROW_SPACING x COL_SPACING".to_owned(),
        );
        grid.row_pitch_m * grid.col_pitch_m
    });
    let seconds_per_frame = grid.seconds_per_frame;
    let recording = MeasuredPressure {
        rows: grid.rows,
        cols: grid.cols,
        layout: SensorLayout::Grid {
            row_pitch_m: grid.row_pitch_m,
            col_pitch_m: grid.col_pitch_m,
            sensor_area_m2,
        },
        placement: GridPlacement::unplaced(AnteriorDirection::MinusY),
        rate_hz: 1.0 / seconds_per_frame,
        start_time_s: grid.start_frame.unwrap_or(1).saturating_sub(1) as f64 * seconds_per_frame,
        frames_pa: frames.values,
        mask: frames.mask,
        original_units: grid.units_text,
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

/// Where [`read_frames`] is: frames started so far (the 1-based number of the current one),
/// cells read of it, and the last `Frame N` number.
struct FrameCursor {
    frame: usize,
    frame_cells: usize,
    last_number: Option<u64>,
}

/// Starts the frame of a `Frame N` line, whose number must follow the last (or START_FRAME).
fn start_frame(
    cursor: &mut FrameCursor,
    line: &str,
    line_number: usize,
    file: &str,
    start_frame: Option<u64>,
) -> Result<(), TrialError> {
    let number =
        line["Frame".len()..]
            .trim()
            .parse::<u64>()
            .map_err(|_| TrialError::BadTiming {
                file: file.to_owned(),
                line: line_number,
                detail: format!("`{line}` is not `Frame <number>`"),
            })?;
    let last_number = cursor.last_number;
    let expected = last_number
        .map(|previous| previous.saturating_add(1))
        .or(start_frame);
    if expected.is_some_and(|expected| expected != number) {
        return Err(TrialError::BadTiming {
            file: file.to_owned(),
            line: line_number,
            detail: format!(
                "frame number {number} follows {last_number:?} (START_FRAME {start_frame:?})"
            ),
        });
    }
    cursor.last_number = Some(number);
    cursor.frame += 1;
    cursor.frame_cells = 0;
    Ok(())
}

/// Reads one data row of the current frame into `frames`: numbers, or `B` for a masked cell.
fn read_row(
    cursor: &mut FrameCursor,
    frames: &mut Frames,
    (line, line_number): (&str, usize),
    file: &str,
    grid: &AsfGrid,
) -> Result<(), TrialError> {
    let (cols, cells, frame) = (grid.cols, grid.rows * grid.cols, cursor.frame);
    let pa_per_unit = grid.unit.pa_per_unit();
    let mut row_cells = 0;
    for token in line.split(',') {
        let token = token.trim();
        let cell = cursor.frame_cells + row_cells;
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
            stored_pa(value * pa_per_unit).ok_or_else(|| TrialError::PressureOutOfRange {
                file: file.to_owned(),
                line: line_number,
                frame,
                cell,
                text: token.to_owned(),
            })?
        } else {
            0.0
        };
        if frame == 1 {
            frames.mask.push(inside);
        } else {
            super::check_mask_unchanged(&frames.mask, cell, inside, file, line_number, frame)?;
        }
        frames.values.push(value);
    }
    if row_cells != cols {
        let got = cursor.frame_cells + row_cells;
        return Err(TrialError::malformed(
            file,
            format!("line {line_number}: frame {frame} has a row of {row_cells} cells, expected COLS = {cols} (frame total so far {got})"),
        ));
    }
    cursor.frame_cells += row_cells;
    Ok(())
}

/// Reads `Frame N` blocks until `@@`. Masked (`B`) cells are stored as 0.0 and must be the same in every frame.
fn read_frames<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    file: &str,
    grid: &AsfGrid,
    text_len: usize,
    limit: u64,
) -> Result<Frames, TrialError> {
    let (rows, cols) = (grid.rows, grid.cols);
    let cells = rows * cols;
    let capacity = reserve_bound(
        grid.claimed_frames
            .unwrap_or(0)
            .saturating_mul(cells as u64),
        text_len,
    );
    let mut frames = Frames {
        values: Vec::with_capacity(capacity),
        mask: Vec::with_capacity(cells),
    };
    let mut cursor = FrameCursor {
        frame: 0,
        frame_cells: 0,
        last_number: None,
    };
    let mut last_line = 0;
    let mut closed = false;
    for (line_number, raw) in lines {
        last_line = line_number;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if line == "@@" || line.starts_with("Frame") {
            if cursor.frame > 0 && cursor.frame_cells != cells {
                return Err(TrialError::FrameCellCount {
                    file: file.to_owned(),
                    line: line_number,
                    frame: cursor.frame,
                    got: cursor.frame_cells,
                    rows,
                    cols,
                    expected: cells,
                });
            }
            if line == "@@" {
                closed = true;
                break;
            }
            start_frame(&mut cursor, line, line_number, file, grid.start_frame)?;
            let what = "frames found in the data";
            check_size(file, cursor.frame as u64, cells as u64, limit, what)?;
            continue;
        }
        if cursor.frame == 0 {
            return Err(TrialError::malformed(
                file,
                format!("line {line_number}: data before the first `Frame` line"),
            ));
        }
        read_row(&mut cursor, &mut frames, (line, line_number), file, grid)?;
    }
    check_frame_count(cursor.frame, closed, grid.claimed_frames, file, last_line)?;
    // File column c is grid column cols - 1 - c (module docs: the image is seen from above).
    for row in frames.values.chunks_exact_mut(cols.max(1)) {
        row.reverse();
    }
    for row in frames.mask.chunks_exact_mut(cols.max(1)) {
        row.reverse();
    }
    Ok(frames)
}

/// The data must end with `@@`, hold at least one frame and as many as the header's range.
fn check_frame_count(
    frame: usize,
    closed: bool,
    claimed_frames: Option<u64>,
    file: &str,
    last_line: usize,
) -> Result<(), TrialError> {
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
    Ok(())
}
