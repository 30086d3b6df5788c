//! stancelab pressure CSV: a plain-text exchange format for gridded pressure frames.
//!
//! ```text
//! # stancelab-pressure-csv: 1
//! # rows: 60
//! # cols: 21
//! # row_pitch_mm: 5.08        (or row_pitch_m; `pitch_mm` / `pitch_m` sets both pitches)
//! # col_pitch_mm: 5.08        (or col_pitch_m)
//! # sensor_area_mm2: 25.8064  (optional, or sensor_area_m2; default row pitch x col pitch)
//! # rate_hz: 31.25
//! # units: kPa                (any PressureUnit spelling: Pa, kPa, MPa, N/cm2, psi, mmHg, kgf/cm2, bar)
//! # frames: 205               (optional; checked when present, so a cut-off file is an error)
//! # original_units: KPa       (optional; provenance only)
//! # anterior: minus_y         (optional: plus_x, minus_x, plus_y, minus_y; default minus_y, row 0 at the toes)
//! # origin_m: 0.1, -0.2       (optional grid placement in the lab: origin, m, and angle, rad; default 0)
//! # angle_rad: 0
//! t_s,c0,c1,...               (optional column-name line)
//! 0,0,0,18.5,,NaN,...
//! ```
//!
//! After the `# key: value` block, one line per frame: the time in s, then rows x cols cells row-major
//! (cell `c = r * cols + col`). An empty or `NaN` cell is masked (outside the outline) and must be masked in every
//! frame. Frames must be evenly spaced at `rate_hz` (within half a frame). Other `#` lines are comments.

use super::geometry::{AnteriorDirection, GridPlacement, SensorLayout};
use super::text::{
    check_header_size, check_size, numbered_lines, reserve_bound, ClockError, FrameClock, HeaderMap,
};
use super::units::{stored_pa, PressureUnit};
use super::{ImportOptions, MeasuredPressure};
use crate::error::TrialError;
use crate::model::{Provenance, Trial};

mod write;

pub use write::write_pressure_csv;

/// The first line of a stancelab pressure CSV.
pub(crate) const SIGNATURE: &str = "# stancelab-pressure-csv";

/// The newest CSV version this reader understands.
const VERSION: u32 = 1;

/// `# key: value` lines before the first frame, the other non-blank lines, and the last line
/// number.
fn split_sections<'a>(
    text: &'a str,
    file: &'a str,
) -> (HeaderMap<'a>, Vec<(usize, &'a str)>, usize) {
    let mut header = HeaderMap::new(file);
    let mut data_lines = Vec::new();
    let mut last_line = 0;
    for (line_number, line) in numbered_lines(text) {
        last_line = line_number;
        let trimmed = line.trim();
        if let Some(comment) = trimmed.strip_prefix('#') {
            if data_lines.is_empty() {
                if let Some((key, value)) = comment.split_once(':') {
                    header.entries.insert(
                        key.trim().to_ascii_lowercase(),
                        (line_number, value.trim().to_owned()),
                    );
                }
            }
        } else if !trimmed.is_empty() {
            data_lines.push((line_number, trimmed));
        }
    }
    (header, data_lines, last_line)
}

fn missing(header: &HeaderMap<'_>, key: &str) -> TrialError {
    TrialError::MissingHeaderKey {
        file: header.file.to_owned(),
        key: key.to_owned(),
        hint: format!(
            "add a `# {key}: ...` line before the frames (see the stancelab pressure CSV layout)"
        ),
    }
}

/// A whole number above 0 under `key`.
fn count(header: &HeaderMap<'_>, key: &str) -> Result<usize, TrialError> {
    let (line, text) = header.get(key).ok_or_else(|| missing(header, key))?;
    text.parse::<usize>()
        .ok()
        .filter(|count| *count > 0)
        .ok_or_else(|| header.bad(line, key, text, "expected a whole number above 0"))
}

/// A positive quantity from the first of `keys` present, times its factor: `<name>_m` (SI) or
/// `<name>_mm` (scaled), e.g. row_pitch_m / row_pitch_mm.
fn positive(header: &HeaderMap<'_>, keys: &[(&str, f64)]) -> Result<Option<f64>, TrialError> {
    for (key, factor) in keys {
        if let Some((line, text)) = header.get(key) {
            return match text.parse::<f64>() {
                Ok(number) if number.is_finite() && number > 0.0 => Ok(Some(number * factor)),
                _ => Err(header.bad(line, key, text, "expected a positive number")),
            };
        }
    }
    Ok(None)
}

/// What the header says about the grid and its frames.
struct CsvGrid {
    rows: usize,
    cols: usize,
    layout: SensorLayout,
    placement: GridPlacement,
    rate_hz: f64,
    unit: PressureUnit,
    units_text: String,
    claimed_frames: Option<u64>,
}

/// Reads the version, grid size, pitches, cell area, rate, units, placement and frame count.
fn read_grid(header: &HeaderMap<'_>) -> Result<CsvGrid, TrialError> {
    if let Some((line, version)) = header.get("stancelab-pressure-csv") {
        if version
            .parse::<u32>()
            .map_or(true, |version| version > VERSION)
        {
            let reason = "this reader understands version 1";
            return Err(header.bad(line, "stancelab-pressure-csv", version, reason));
        }
    }
    let rows = count(header, "rows")?;
    let cols = count(header, "cols")?;
    let pitch = positive(header, &[("pitch_m", 1.0), ("pitch_mm", 1e-3)])?;
    let row_pitch_m = positive(header, &[("row_pitch_m", 1.0), ("row_pitch_mm", 1e-3)])?
        .or(pitch)
        .ok_or_else(|| missing(header, "row_pitch_mm"))?;
    let col_pitch_m = positive(header, &[("col_pitch_m", 1.0), ("col_pitch_mm", 1e-3)])?
        .or(pitch)
        .ok_or_else(|| missing(header, "col_pitch_mm"))?;
    let sensor_area_m2 = positive(
        header,
        &[("sensor_area_m2", 1.0), ("sensor_area_mm2", 1e-6)],
    )?
    .unwrap_or(row_pitch_m * col_pitch_m);
    let rate_hz =
        positive(header, &[("rate_hz", 1.0)])?.ok_or_else(|| missing(header, "rate_hz"))?;
    let (units_line, units_text) = header
        .get("units")
        .ok_or_else(|| missing(header, "units"))?;
    let unit = PressureUnit::parse_or_error(units_text, header.file, units_line)?;
    let placement = read_placement(header)?;
    let claimed_frames = match header.get("frames") {
        None => None,
        Some(_) => Some(count(header, "frames")? as u64),
    };
    Ok(CsvGrid {
        rows,
        cols,
        layout: SensorLayout::Grid {
            row_pitch_m,
            col_pitch_m,
            sensor_area_m2,
        },
        placement,
        rate_hz,
        unit,
        units_text: units_text.to_owned(),
        claimed_frames,
    })
}

/// Reads the grid's placement in the lab: anterior direction, origin and angle.
fn read_placement(header: &HeaderMap<'_>) -> Result<GridPlacement, TrialError> {
    let anterior = match header.get("anterior") {
        None => AnteriorDirection::MinusY,
        Some((_, "plus_x")) => AnteriorDirection::PlusX,
        Some((_, "minus_x")) => AnteriorDirection::MinusX,
        Some((_, "plus_y")) => AnteriorDirection::PlusY,
        Some((_, "minus_y")) => AnteriorDirection::MinusY,
        Some((line, other)) => {
            let reason = "expected plus_x, minus_x, plus_y or minus_y";
            return Err(header.bad(line, "anterior", other, reason));
        }
    };
    let origin_m = match header.get("origin_m") {
        None => [0.0, 0.0],
        Some((line, text)) => {
            let numbers: Vec<Option<f64>> = text
                .split(',')
                .map(|item| item.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect();
            match numbers.as_slice() {
                [Some(x_m), Some(y_m)] => [*x_m, *y_m],
                _ => {
                    let reason = "expected two finite numbers `x, y` in m";
                    return Err(header.bad(line, "origin_m", text, reason));
                }
            }
        }
    };
    let angle_rad = match header.get("angle_rad") {
        None => 0.0,
        Some((line, text)) => text
            .parse::<f64>()
            .ok()
            .filter(|angle| angle.is_finite())
            .ok_or_else(|| header.bad(line, "angle_rad", text, "expected a finite angle in rad"))?,
    };
    Ok(GridPlacement {
        origin_m,
        angle_rad,
        anterior,
    })
}

/// The frames read from the data lines.
struct CsvFrames {
    frames_pa: Vec<f32>,
    mask: Vec<bool>,
    start_time_s: f64,
}

/// Reads one frame line's cells into `frames`: the first frame sets the mask, later ones must
/// keep it.
fn read_cells<'a>(
    fields: impl Iterator<Item = &'a str>,
    grid: &CsvGrid,
    frames: &mut CsvFrames,
    at: (&str, usize, usize, usize),
) -> Result<(), TrialError> {
    let (file, line_number, index, cells) = at;
    let frame = index + 1;
    let bad_number = |cell: usize, text: &str| bad_cell(file, line_number, frame, cell, text);
    let pa_per_unit = grid.unit.pa_per_unit();
    let mut got = 0;
    for (cell, text) in fields.enumerate() {
        got += 1;
        if cell >= cells {
            continue;
        }
        let text = text.trim();
        let number = if text.is_empty() {
            Some(f64::NAN)
        } else {
            parse_cell(text, pa_per_unit)
        };
        let number = number.ok_or_else(|| bad_number(cell, text))?;
        let inside = !number.is_nan();
        if inside && !number.is_finite() {
            return Err(bad_number(cell, text));
        }
        if index == 0 {
            frames.mask.push(inside);
        } else {
            super::check_mask_unchanged(&frames.mask, cell, inside, file, line_number, frame)?;
        }
        let pa = if inside {
            stored_pa(number).ok_or_else(|| TrialError::PressureOutOfRange {
                file: file.to_owned(),
                line: line_number,
                frame,
                cell,
                text: text.to_owned(),
            })?
        } else {
            0.0
        };
        frames.frames_pa.push(pa);
    }
    if got != cells {
        return Err(TrialError::FrameCellCount {
            file: file.to_owned(),
            line: line_number,
            frame,
            got,
            rows: grid.rows,
            cols: grid.cols,
            expected: cells,
        });
    }
    Ok(())
}

fn bad_cell(file: &str, line: usize, frame: usize, cell: usize, text: &str) -> TrialError {
    TrialError::BadNumber {
        file: file.to_owned(),
        line,
        frame,
        cell,
        text: text.to_owned(),
        hint: "; cells are numbers, or empty / NaN where masked",
    }
}

/// Reads the frame lines: each a time at the grid's rate, then rows x cols cells.
fn read_frames(
    frame_lines: &[(usize, &str)],
    grid: &CsvGrid,
    file: &str,
    capacity: usize,
) -> Result<CsvFrames, TrialError> {
    let cells = grid.rows.saturating_mul(grid.cols);
    let mut frames = CsvFrames {
        frames_pa: Vec::with_capacity(capacity),
        mask: Vec::with_capacity(cells),
        start_time_s: 0.0,
    };
    let mut clock = FrameClock::new(1.0 / grid.rate_hz);
    for (index, (line_number, line)) in frame_lines.iter().enumerate() {
        let frame = index + 1;
        let mut fields = line.split(',');
        let time_text = fields.next().unwrap_or_default().trim();
        match clock.tick(index, time_text) {
            Ok(_) => {}
            Err(ClockError::NotANumber) => {
                return Err(bad_cell(file, *line_number, frame, 0, time_text))
            }
            Err(ClockError::Off { time_s, expected_s }) => {
                return Err(TrialError::BadTiming {
                    file: file.to_owned(),
                    line: *line_number,
                    detail: format!(
                        "frame {frame} is at {time_s} s, expected {expected_s} s at {} Hz",
                        grid.rate_hz
                    ),
                })
            }
        }
        read_cells(
            fields,
            grid,
            &mut frames,
            (file, *line_number, index, cells),
        )?;
    }
    frames.start_time_s = clock.start_time_s;
    Ok(frames)
}

/// The frame count the file must have, and `start_time_s` (written by [`write_pressure_csv`]:
/// the exact f64 that the first time column approximates) in place of the first frame's time.
fn check_frames_and_start(
    header: &HeaderMap<'_>,
    grid: &CsvGrid,
    frames: &mut CsvFrames,
    found: usize,
    last_line: usize,
) -> Result<(), TrialError> {
    let file = header.file;
    if found == 0 {
        let detail = "no frame lines after the header";
        return Err(TrialError::truncated(file, last_line, detail));
    }
    if let Some(claimed) = grid.claimed_frames {
        if claimed != found as u64 {
            let detail = format!("found {found} frames but `# frames:` says {claimed}");
            return Err(TrialError::truncated(file, last_line, detail));
        }
    }
    if let Some((line, text)) = header.get("start_time_s") {
        match text.parse::<f64>() {
            Ok(time) if (time - frames.start_time_s).abs() <= 0.5 * (1.0 / grid.rate_hz) => {
                frames.start_time_s = time;
            }
            _ => {
                let reason = "expected the time of the first frame, s";
                return Err(header.bad(line, "start_time_s", text, reason));
            }
        }
    }
    Ok(())
}

/// Imports a stancelab pressure CSV. See the module documentation for the layout.
pub(crate) fn import_csv(
    text: &str,
    file: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let (header, data_lines, last_line) = split_sections(text, file);
    let grid = read_grid(&header)?;
    let cells = grid.rows.saturating_mul(grid.cols);
    let limit = options.max_values;
    let claimed = "`# frames:` in the header";
    check_header_size(
        file,
        cells,
        grid.claimed_frames,
        limit,
        "rows x cols",
        claimed,
    )?;
    // Frames in the data, skipping a column-name line (one whose first field is not a number).
    let frame_lines: Vec<(usize, &str)> = data_lines
        .into_iter()
        .skip_while(|(_, line)| {
            line.split(',')
                .next()
                .is_some_and(|first| first.trim().parse::<f64>().is_err())
        })
        .collect();
    let found = frame_lines.len() as u64;
    check_size(file, found, cells as u64, limit, "frame lines in the data")?;
    let capacity = reserve_bound(
        grid.claimed_frames
            .unwrap_or(0)
            .saturating_mul(cells as u64),
        text.len(),
    );
    let mut frames = read_frames(&frame_lines, &grid, file, capacity)?;
    check_frames_and_start(&header, &grid, &mut frames, frame_lines.len(), last_line)?;
    let original_units = header
        .get("original_units")
        .map_or(grid.units_text.as_str(), |(_, text)| text)
        .to_owned();
    let recording = MeasuredPressure {
        rows: grid.rows,
        cols: grid.cols,
        layout: grid.layout,
        placement: grid.placement,
        rate_hz: grid.rate_hz,
        start_time_s: frames.start_time_s,
        frames_pa: frames.frames_pa,
        mask: frames.mask,
        original_units,
        foot: options.foot,
    };
    let mut provenance = Provenance::new(file, "stancelab-csv");
    header.record_in(&mut provenance);
    Ok(Trial {
        pressure: vec![recording],
        provenance: vec![provenance],
        ..Trial::default()
    })
}

/// A cell in Pa. Values already in Pa are parsed as f32 directly, so the shortest f32 text that
/// [`write_pressure_csv`] writes reads back bit-exactly (no rounding through f64).
fn parse_cell(text: &str, pa_per_unit: f64) -> Option<f64> {
    if pa_per_unit == 1.0 {
        text.parse::<f32>().ok().map(f64::from)
    } else {
        text.parse::<f64>().ok().map(|value| value * pa_per_unit)
    }
}
