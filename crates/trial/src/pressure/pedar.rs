//! Novel pedar ASCII export (`.asc`).
//!
//! Layout (pressure_example.asc of SOURCES.md): header lines with `file name:`, `sensor type:`,
//! `total time [secs]:`, `time per frame [secs]:`, `scanning rate [Hz]:`, `pressure values in  kPa`,
//! `left insole: 1,2,...,99`, `right insole: 1,...,99`; then a column header `time[secs]  1 ... 99  1 ... 99` and
//! one tab-separated line per frame: time, the left sensors, the right sensors. Sensor positions and areas are
//! not in the file: with a [`PedarSensorMap`](super::PedarSensorMap) each foot becomes a site layout, without one
//! a 1 x N unmapped sensor list.

use super::geometry::{AnteriorDirection, GridPlacement, SensorLayout};
use super::text::{
    check_header_size, check_size, numbered_lines, reserve_bound, ClockError, FrameClock,
};
use super::units::{stored_pa, PressureUnit};
use super::{ImportOptions, MeasuredPressure};
use crate::error::TrialError;
use crate::model::{Provenance, Side, Trial};

/// The number after `key` on a header line (`total time [secs]:  22.280`).
fn number_after(line: &str, key: &str) -> Option<f64> {
    let start = line.find(key)? + key.len();
    line.get(start..)?
        .split_whitespace()
        .next()?
        .parse::<f64>()
        .ok()
        .filter(|value| value.is_finite())
}

/// The count of sensors listed after `left insole:` (a comma-separated list of sensor numbers).
fn listed_sensors(line: &str, key: &str) -> Option<usize> {
    let start = line.find(key)? + key.len();
    Some(
        line.get(start..)?
            .split(',')
            .filter(|item| !item.trim().is_empty())
            .count(),
    )
}

/// What the header says: frame period, unit, sensors per foot, the frames it promises.
struct PedarHeader {
    period_s: f64,
    unit: PressureUnit,
    unit_text: String,
    left: usize,
    right: usize,
    claimed_frames: Option<f64>,
    metadata: Vec<(String, String)>,
}

impl PedarHeader {
    fn sensors(&self) -> usize {
        self.left + self.right
    }
}

/// The header lines gathered up to the `time[secs] 1 2 ...` column header.
#[derive(Default)]
struct HeaderLines {
    period_s: Option<f64>,
    rate_hz: Option<f64>,
    total_s: Option<f64>,
    unit: Option<(usize, String)>,
    left_count: Option<usize>,
    right_count: Option<usize>,
    metadata: Vec<(String, String)>,
    columns: Option<usize>,
    last_line: usize,
}

/// Gathers the header lines up to and including the column header.
fn gather_header<'a>(lines: &mut impl Iterator<Item = (usize, &'a str)>) -> HeaderLines {
    let mut h = HeaderLines::default();
    for (line_number, line) in lines.by_ref() {
        h.last_line = line_number;
        let trimmed = line.trim();
        if trimmed.starts_with("time") && trimmed.contains("[secs]") && !trimmed.contains(':') {
            h.columns = Some(trimmed.split_whitespace().count());
            break;
        }
        h.period_s = h.period_s.or(number_after(line, "time per frame [secs]:"));
        h.rate_hz = h.rate_hz.or(number_after(line, "scanning rate [Hz]:"));
        h.total_s = h.total_s.or(number_after(line, "total time [secs]:"));
        h.left_count = h.left_count.or(listed_sensors(line, "left insole:"));
        h.right_count = h.right_count.or(listed_sensors(line, "right insole:"));
        if let Some(rest) = trimmed.strip_prefix("pressure values in") {
            h.unit = Some((line_number, rest.trim().to_owned()));
        }
        for key in ["file name:", "sensor type:"] {
            if let Some(rest) = trimmed.strip_prefix(key) {
                let key = key.trim_end_matches(':').to_owned();
                h.metadata.push((key, rest.trim().to_owned()));
            }
        }
    }
    h
}

/// Reads the header and checks it: a column header, a frame period, a unit, sensor columns
/// that split into the two insoles, and a size within `limit`.
fn read_header<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    file: &str,
    limit: u64,
) -> Result<(PedarHeader, usize), TrialError> {
    let h = gather_header(lines);
    let last_line = h.last_line;
    let Some(columns) = h.columns else {
        let detail = "no `time[secs] 1 2 ...` column header line";
        return Err(TrialError::truncated(file, last_line, detail));
    };
    let missing = |key: &str| TrialError::MissingHeaderKey {
        file: file.to_owned(),
        key: key.to_owned(),
        hint: "export the pedar ASCII file with its header".to_owned(),
    };
    let period_s = h
        .period_s
        .or(h.rate_hz.map(|rate| 1.0 / rate))
        .filter(|period| *period > 0.0)
        .ok_or_else(|| missing("time per frame [secs]:"))?;
    let (unit_line, unit_text) = h.unit.ok_or_else(|| missing("pressure values in"))?;
    let unit = PressureUnit::parse_or_error(&unit_text, file, unit_line)?;
    let sensors = columns.saturating_sub(1);
    let left = h.left_count.unwrap_or(sensors / 2);
    let right = h.right_count.unwrap_or(sensors.saturating_sub(left));
    if left == 0 || right == 0 || left + right != sensors {
        return Err(TrialError::malformed(
            file,
            format!("line {last_line}: the column header has {sensors} sensor columns but the mask lists {left} left + {right} right sensors"),
        ));
    }
    // total time / time per frame: the number of frames the header promises (22.280 s / 0.02 s = 1114).
    let claimed_frames = h
        .total_s
        .map(|total| (total / period_s).round())
        .filter(|frames| *frames >= 1.0);
    let claimed_whole = claimed_frames.map(|frames| {
        if frames < u64::MAX as f64 {
            frames as u64
        } else {
            u64::MAX
        }
    });
    let claimed = "total time / time per frame in the header";
    check_header_size(
        file,
        sensors,
        claimed_whole,
        limit,
        "sensor columns",
        claimed,
    )?;
    let header = PedarHeader {
        period_s,
        unit,
        unit_text,
        left,
        right,
        claimed_frames,
        metadata: h.metadata,
    };
    Ok((header, last_line))
}

/// Each foot's values, the first frame's time, the frames read and the last line.
struct PedarFrames {
    left: Vec<f32>,
    right: Vec<f32>,
    start_time_s: f64,
    frames: usize,
    last_line: usize,
}

/// Reads one frame line's sensor values (after its time) into the two feet.
fn read_sensors<'a>(
    fields: impl Iterator<Item = &'a str>,
    header: &PedarHeader,
    out: &mut PedarFrames,
    bad_number: impl Fn(usize, &str) -> TrialError,
    out_of_range: impl Fn(usize, &str) -> TrialError,
) -> Result<usize, TrialError> {
    let (sensors, pa_per_unit) = (header.sensors(), header.unit.pa_per_unit());
    let mut cells = 0;
    for text in fields {
        cells += 1;
        if cells > sensors {
            continue; // counted, reported by the caller
        }
        let value = text
            .parse::<f64>()
            .ok()
            .filter(|value| value.is_finite())
            .ok_or_else(|| bad_number(cells, text))?;
        let target = if cells <= header.left {
            &mut out.left
        } else {
            &mut out.right
        };
        target.push(stored_pa(value * pa_per_unit).ok_or_else(|| out_of_range(cells, text))?);
    }
    Ok(cells)
}

/// Reads the frame lines: a time at the header's period, then every sensor of both feet.
fn read_frames<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    header: &PedarHeader,
    file: &str,
    (capacity, limit, last_line): (usize, u64, usize),
) -> Result<PedarFrames, TrialError> {
    let sensors = header.sensors();
    let mut out = PedarFrames {
        left: Vec::with_capacity(capacity / 2),
        right: Vec::with_capacity(capacity / 2),
        start_time_s: 0.0,
        frames: 0,
        last_line,
    };
    let period_s = header.period_s;
    let mut clock = FrameClock::new(period_s);
    for (line_number, line) in lines {
        out.last_line = line_number;
        if line.trim().is_empty() {
            continue;
        }
        out.frames += 1;
        let frames = out.frames;
        check_size(
            file,
            frames as u64,
            sensors as u64,
            limit,
            "frames found in the data",
        )?;
        let mut fields = line.split_whitespace();
        let time_text = fields.next().unwrap_or_default();
        let bad_number = |cell: usize, text: &str| TrialError::BadNumber {
            file: file.to_owned(),
            line: line_number,
            frame: frames,
            cell,
            text: text.to_owned(),
            hint: "",
        };
        let out_of_range = |cell: usize, text: &str| TrialError::PressureOutOfRange {
            file: file.to_owned(),
            line: line_number,
            frame: frames,
            cell,
            text: text.to_owned(),
        };
        match clock.tick(frames - 1, time_text) {
            Ok(_) => {}
            Err(ClockError::NotANumber) => return Err(bad_number(0, time_text)),
            Err(ClockError::Off { time_s, expected_s }) => {
                return Err(TrialError::BadTiming {
                    file: file.to_owned(),
                    line: line_number,
                    detail: format!("frame {frames} is at {time_s} s, expected {expected_s:.5} s at {period_s} s per frame"),
                })
            }
        }
        let cells = read_sensors(fields, header, &mut out, bad_number, out_of_range)?;
        if cells != sensors {
            return Err(TrialError::FrameCellCount {
                file: file.to_owned(),
                line: line_number,
                frame: frames,
                got: cells,
                rows: 1,
                cols: sensors,
                expected: sensors,
            });
        }
    }
    out.start_time_s = clock.start_time_s;
    Ok(out)
}

/// Each foot's layout: the map's sites, or unmapped sensor lists (with a note saying so).
fn layouts(
    header: &PedarHeader,
    options: &ImportOptions,
    file: &str,
    provenance: &mut Provenance,
) -> Result<[SensorLayout; 2], TrialError> {
    let (left, right) = (header.left, header.right);
    match &options.pedar_map {
        Some(map) => {
            if map.left.len() != left || map.right.len() != right {
                return Err(TrialError::malformed(
                    file,
                    format!("the sensor map has {} left and {} right sensors but the file has {left} and {right}", map.left.len(), map.right.len()),
                ));
            }
            Ok([
                SensorLayout::Sites(map.left.clone()),
                SensorLayout::Sites(map.right.clone()),
            ])
        }
        None => {
            provenance.notes.push(format!(
                "imported without a pedar sensor map: each foot is a 1 x {left} sensor list with unknown positions and areas; total force, centroids and regional analysis need a PedarSensorMap (ImportOptions::pedar_map)"
            ));
            Ok([SensorLayout::Unmapped, SensorLayout::Unmapped])
        }
    }
}

/// Imports a pedar ASCII export. See the module documentation for the layout.
pub(crate) fn import_pedar(
    text: &str,
    file: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let mut lines = numbered_lines(text);
    let limit = options.max_values;
    let (header, last_line) = read_header(&mut lines, file, limit)?;
    let capacity = reserve_bound(
        (header.claimed_frames.unwrap_or(0.0) as u64).saturating_mul(header.sensors() as u64),
        text.len(),
    );
    let data = read_frames(lines, &header, file, (capacity, limit, last_line))?;
    let (frames, last_line) = (data.frames, data.last_line);
    if frames == 0 {
        let detail = "no frames after the column header";
        return Err(TrialError::truncated(file, last_line, detail));
    }
    if let Some(claimed) = header.claimed_frames {
        if claimed != frames as f64 {
            return Err(TrialError::truncated(
                file,
                last_line,
                format!("found {frames} frames but the header's total time / time per frame gives {claimed}"),
            ));
        }
    }
    let mut provenance = Provenance::new(file, "pedar-asc");
    for (key, value) in &header.metadata {
        provenance.metadata.insert(key.clone(), value.clone());
    }
    let [left_layout, right_layout] = layouts(&header, options, file, &mut provenance)?;
    let recording =
        |cols: usize, layout: SensorLayout, frames_pa: Vec<f32>, foot: Side| MeasuredPressure {
            rows: 1,
            cols,
            layout,
            placement: GridPlacement::unplaced(AnteriorDirection::PlusY),
            rate_hz: 1.0 / header.period_s,
            start_time_s: data.start_time_s,
            frames_pa,
            mask: vec![true; cols],
            original_units: header.unit_text.clone(),
            foot: Some(foot),
        };
    Ok(Trial {
        pressure: vec![
            recording(header.left, left_layout, data.left, Side::Left),
            recording(header.right, right_layout, data.right, Side::Right),
        ],
        provenance: vec![provenance],
        ..Trial::default()
    })
}
