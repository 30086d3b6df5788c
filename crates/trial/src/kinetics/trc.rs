//! OpenSim / Motion Analysis `.trc` marker files: `PathFileType` line, a line of header keys and one of
//! values (`DataRate`, `NumFrames`, `NumMarkers`, `Units`, ...), a `Frame#  Time  name1 <tab><tab> name2 ...`
//! line, an `X1 Y1 Z1 ...` line, then tab-separated rows `frame time x1 y1 z1 ...` with empty fields for gaps.
//! Coordinates are y up and scaled by `Units`; both are mapped to the z-up SI lab frame.

use super::text::{decode, numbered_lines, parse_number};
use super::{metres_per_unit, y_up_to_z_up, KineticsError, Markers, LENGTH_UNITS};

/// Reads a `.trc` file into marker trajectories (m, z-up lab frame; gaps NaN).
///
/// `file` is a name hint used in error messages.
///
/// # Errors
/// A missing header key (`DataRate`, `NumMarkers`, `Units`), an unknown unit, a marker-name count that
/// disagrees with `NumMarkers`, a row with too few fields or a non-number, or fewer rows than `NumFrames`.
pub fn read_trc(bytes: &[u8], file: &str) -> Result<Markers, KineticsError> {
    let text = decode(bytes);
    let mut lines = numbered_lines(&text).filter(|(_, l)| !l.trim().is_empty());
    let missing = |what: &str, hint: &str| KineticsError::Missing {
        file: file.to_owned(),
        what: what.to_owned(),
        hint: hint.to_owned(),
    };
    let header_hint = "a .trc file starts with PathFileType, a key line, a value line, the marker names and X/Y/Z labels";
    let (first_line, first) = lines
        .next()
        .ok_or_else(|| missing("the PathFileType line", header_hint))?;
    if !first.trim_start().starts_with("PathFileType") {
        return Err(KineticsError::BadLine {
            file: file.to_owned(),
            line: first_line,
            detail: "expected `PathFileType ...`: this does not look like a .trc file".to_owned(),
        });
    }
    let (_, keys) = lines
        .next()
        .ok_or_else(|| missing("the header key line", header_hint))?;
    let (values_line, values) = lines
        .next()
        .ok_or_else(|| missing("the header value line", header_hint))?;
    let header: Vec<(&str, &str)> = keys
        .split('\t')
        .map(str::trim)
        .zip(values.split('\t').map(str::trim))
        .collect();
    let value = |key: &str| {
        header
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| *v)
            .ok_or_else(|| missing(&format!("header key `{key}`"), header_hint))
    };
    let number = |key: &str| -> Result<f64, KineticsError> {
        parse_number(value(key)?, file, values_line, &|| {
            format!("header `{key}`")
        })
    };
    let rate_hz = number("DataRate")?;
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(KineticsError::BadLine {
            file: file.to_owned(),
            line: values_line,
            detail: format!("DataRate {rate_hz} must be a positive number of Hz"),
        });
    }
    let units = value("Units")?;
    let scale_m = metres_per_unit(units).ok_or_else(|| KineticsError::UnknownUnits {
        file: file.to_owned(),
        location: format!("line {values_line} (`Units`)"),
        quantity: "length",
        units: units.to_owned(),
        accepted: LENGTH_UNITS,
    })?;
    let claimed_markers = number("NumMarkers")?;
    let claimed_frames = value("NumFrames")
        .ok()
        .and_then(|v| v.parse::<usize>().ok());

    let (names_line, names) = lines
        .next()
        .ok_or_else(|| missing("the marker-name line", header_hint))?;
    let names: Vec<String> = names
        .split('\t')
        .skip(2)
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(str::to_owned)
        .collect();
    if names.is_empty() || claimed_markers != names.len() as f64 {
        return Err(KineticsError::BadLine {
            file: file.to_owned(),
            line: names_line,
            detail: format!(
                "{} marker names after `Frame#  Time`, but NumMarkers is {claimed_markers}",
                names.len()
            ),
        });
    }
    lines
        .next()
        .ok_or_else(|| missing("the X1 Y1 Z1 ... line", header_hint))?;

    let mut positions_m = Vec::new();
    let mut t0_s = None;
    let mut frames = 0usize;
    for (line, row) in lines {
        let time = read_row(row, line, file, &names, scale_m, &mut positions_m)?;
        t0_s.get_or_insert(time);
        frames += 1;
    }
    if let Some(claimed) = claimed_frames {
        if claimed != frames {
            return Err(KineticsError::Truncated {
                file: file.to_owned(),
                detail: format!(
                    "NumFrames is {claimed} (line {values_line}) but {frames} rows were found"
                ),
            });
        }
    }
    Ok(Markers {
        rate_hz,
        t0_s: t0_s.unwrap_or(0.0),
        names,
        positions_m,
    })
}

/// Reads one data row (`frame time x1 y1 z1 ...`, a gap's fields empty) into `positions_m`
/// (m, z-up lab) and returns its time, s.
fn read_row(
    row: &str,
    line: usize,
    file: &str,
    names: &[String],
    scale_m: f64,
    positions_m: &mut Vec<[f64; 3]>,
) -> Result<f64, KineticsError> {
    let expected_fields = 2 + 3 * names.len();
    let fields: Vec<&str> = if row.contains('\t') {
        row.split('\t').collect()
    } else {
        row.split_whitespace().collect()
    };
    if fields.len() < expected_fields
        || fields
            .iter()
            .skip(expected_fields)
            .any(|f| !f.trim().is_empty())
    {
        return Err(KineticsError::BadLine {
            file: file.to_owned(),
            line,
            detail: format!(
                "{} fields, expected {expected_fields} (frame, time and x, y, z of {} markers; \
                 leave a gap's fields empty)",
                fields.len(),
                names.len()
            ),
        });
    }
    let time = parse_number(fields.get(1).copied().unwrap_or(""), file, line, &|| {
        "the Time column".to_owned()
    })?;
    for (m, xyz) in fields
        .get(2..expected_fields)
        .unwrap_or(&[])
        .chunks_exact(3)
        .enumerate()
    {
        let mut p = [0.0; 3];
        for (axis, field) in xyz.iter().enumerate() {
            p[axis] = if field.trim().is_empty() {
                f64::NAN
            } else {
                scale_m
                    * parse_number(field, file, line, &|| {
                        format!("{} of marker `{}`", ["X", "Y", "Z"][axis], names[m])
                    })?
            };
        }
        positions_m.push(y_up_to_z_up(p));
    }
    Ok(time)
}
