//! NumPy `.npy` arrays of pressure frames.
//!
//! Format (NumPy's `numpy.lib.format`, versions 1.0 to 3.0): the magic `\x93NUMPY`, major and minor version
//! bytes, the header length (u16 LE in 1.0, u32 LE in 2.0 and 3.0), an ASCII (3.0: UTF-8) Python dict literal
//! `{'descr': '<f4', 'fortran_order': False, 'shape': (205, 60, 21), }` padded with spaces to a 64-byte boundary,
//! then the raw data. Accepted shapes: `(frames, rows, cols)` or `(rows, cols)` for one frame. NaN cells are
//! masked and must be NaN in every frame. Pitch, rate and units come from [`NpyOptions`](super::NpyOptions).
//!
//! Hand-written rather than the `npyz` crate: only three header keys matter here, and `npyz` 0.9 allocates the
//! header length it reads (up to 4 GiB) before checking it against the input, which a hostile file must not cause.

use super::geometry::{GridPlacement, SensorLayout};
use super::text::check_size;
use super::units::stored_pa;
use super::{ImportOptions, MeasuredPressure};
use crate::error::TrialError;
use crate::error::QUOTE_CHARS;
use crate::model::{Provenance, Trial};
use stancelab_core::text::quote;

/// The first six bytes of every `.npy` file.
pub(crate) const MAGIC: &[u8] = b"\x93NUMPY";

/// Element types read, all converted to f64 then to f32 Pa.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Float,
    Signed,
    Unsigned,
}

/// The parsed header dict.
struct Header {
    little_endian: bool,
    kind: Kind,
    size: usize,
    fortran_order: bool,
    shape: Vec<u64>,
}

/// Imports a `.npy` array of frames x rows x cols pressures.
pub(crate) fn import_npy(
    bytes: &[u8],
    file: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let npy = options.npy.as_ref().ok_or(TrialError::MissingOption {
        file: file.to_owned(),
        what: "the cell pitch, sampling rate and units",
        format: "NumPy",
        option: "ImportOptions::npy (NpyOptions)",
    })?;
    let (header, data) = split_header(bytes, file)?;
    let header = parse_header(header, file)?;
    let (frames, rows, cols) = match header.shape.as_slice() {
        [frames, rows, cols] => (*frames, *rows, *cols),
        [rows, cols] => (1, *rows, *cols),
        shape => {
            return Err(TrialError::malformed(
                file,
                format!("array shape {shape:?} is not (frames, rows, cols) or (rows, cols)"),
            ))
        }
    };
    if frames == 0 || rows == 0 || cols == 0 {
        return Err(TrialError::malformed(
            file,
            format!("array shape ({frames}, {rows}, {cols}) has no cells"),
        ));
    }
    let cells = rows.saturating_mul(cols);
    check_size(
        file,
        frames,
        cells,
        options.max_values,
        "the array shape in the .npy header",
    )?;
    // Within max_values (<= usize on 32-bit wasm only if the caller keeps the default), so these fit usize.
    let to_usize = |value: u64| {
        usize::try_from(value)
            .map_err(|_| TrialError::malformed(file, "array too large for this platform"))
    };
    let (frames, rows, cols, cells) = (
        to_usize(frames)?,
        to_usize(rows)?,
        to_usize(cols)?,
        to_usize(cells)?,
    );
    let count = frames * cells;
    let expected_bytes = count
        .checked_mul(header.size)
        .ok_or_else(|| TrialError::malformed(file, "array too large"))?;
    if data.len() != expected_bytes {
        let detail = format!(
            "the header promises {frames} x {rows} x {cols} values of {} bytes = {expected_bytes} bytes of data, the file has {}",
            header.size,
            data.len()
        );
        return Err(if data.len() < expected_bytes {
            TrialError::truncated(file, 0, detail)
        } else {
            TrialError::malformed(file, detail)
        });
    }

    let shape = Shape { frames, rows, cols };
    let (frames_pa, mask) = read_values(data, &header, &shape, npy.units.pa_per_unit(), file)?;

    let recording = MeasuredPressure {
        rows,
        cols,
        layout: SensorLayout::Grid {
            row_pitch_m: npy.row_pitch_m,
            col_pitch_m: npy.col_pitch_m,
            sensor_area_m2: npy
                .sensor_area_m2
                .unwrap_or(npy.row_pitch_m * npy.col_pitch_m),
        },
        placement: GridPlacement::unplaced(npy.anterior),
        rate_hz: npy.rate_hz,
        start_time_s: 0.0,
        frames_pa,
        mask,
        original_units: npy.units.symbol().to_owned(),
        foot: options.foot,
    };
    recording.validate()?;
    let mut provenance = Provenance::new(file, "npy");
    provenance
        .notes
        .push("pitch, sampling rate and units supplied by the caller (NpyOptions)".to_owned());
    Ok(Trial {
        pressure: vec![recording],
        provenance: vec![provenance],
        ..Trial::default()
    })
}

/// The array's shape as frames x rows x cols.
struct Shape {
    frames: usize,
    rows: usize,
    cols: usize,
}

/// Reads every value in Pa (frames x rows x cols, C order whatever the file's order) and the
/// mask (NaN cells of the first frame, the same in every frame).
fn read_values(
    data: &[u8],
    header: &Header,
    shape: &Shape,
    pa_per_unit: f64,
    file: &str,
) -> Result<(Vec<f32>, Vec<bool>), TrialError> {
    let Shape { frames, rows, cols } = *shape;
    let cells = rows * cols;
    let mut frames_pa = Vec::with_capacity(frames * cells);
    let mut mask = vec![true; cells];
    for frame in 0..frames {
        for cell in 0..cells {
            // C order: (frame, row, col) is element frame * cells + cell; Fortran order reverses the strides.
            let element = if header.fortran_order {
                let (row, col) = (cell / cols, cell % cols);
                frame + frames * (row + rows * col)
            } else {
                frame * cells + cell
            };
            let raw = data
                .get(element * header.size..(element + 1) * header.size)
                .unwrap_or_default();
            let value = decode(raw, header.kind, header.little_endian);
            let inside = !value.is_nan();
            if frame == 0 {
                if let Some(slot) = mask.get_mut(cell) {
                    *slot = inside;
                }
            } else {
                super::check_mask_unchanged(&mask, cell, inside, file, 0, frame + 1)?;
            }
            if inside && !value.is_finite() {
                return Err(TrialError::BadNumber {
                    file: file.to_owned(),
                    line: 0,
                    frame: frame + 1,
                    cell,
                    text: value.to_string(),
                    hint: "; use NaN for masked cells and finite values elsewhere",
                });
            }
            frames_pa.push(if inside {
                stored_pa(value * pa_per_unit).ok_or_else(|| TrialError::PressureOutOfRange {
                    file: file.to_owned(),
                    line: 0,
                    frame: frame + 1,
                    cell,
                    text: format!("{value:e}"),
                })?
            } else {
                0.0
            });
        }
    }
    Ok((frames_pa, mask))
}

/// Splits the file into the header dict text and the data, checking magic, version and lengths.
fn split_header<'a>(bytes: &'a [u8], file: &str) -> Result<(&'a str, &'a [u8]), TrialError> {
    if !bytes.starts_with(MAGIC) {
        return Err(TrialError::malformed(
            file,
            "not a .npy file: it does not start with \\x93NUMPY",
        ));
    }
    let (major, minor) = match bytes.get(6..8) {
        Some(&[major, minor]) => (major, minor),
        _ => {
            return Err(TrialError::truncated(
                file,
                0,
                "the .npy version bytes are missing",
            ))
        }
    };
    let (length_bytes, start): (usize, usize) = match major {
        1 => (2, 10),
        2 | 3 => (4, 12),
        _ => {
            return Err(TrialError::malformed(
                file,
                format!(".npy format version {major}.{minor} is not supported (1.0 to 3.0 are); save with numpy.save"),
            ))
        }
    };
    let length = match bytes.get(8..8 + length_bytes) {
        Some(&[a, b]) => usize::from(u16::from_le_bytes([a, b])),
        Some(&[a, b, c, d]) => {
            usize::try_from(u32::from_le_bytes([a, b, c, d])).unwrap_or(usize::MAX)
        }
        _ => {
            return Err(TrialError::truncated(
                file,
                0,
                "the .npy header length is missing",
            ))
        }
    };
    let end = start
        .checked_add(length)
        .filter(|end| *end <= bytes.len())
        .ok_or_else(|| {
            TrialError::truncated(
                file,
                0,
                format!(
                    "the .npy header claims {length} bytes but the file has {}",
                    bytes.len()
                ),
            )
        })?;
    let header = bytes
        .get(start..end)
        .and_then(|header| std::str::from_utf8(header).ok())
        .ok_or_else(|| TrialError::malformed(file, "the .npy header is not text"))?;
    Ok((header, bytes.get(end..).unwrap_or_default()))
}

/// Parses `{'descr': '<f4', 'fortran_order': False, 'shape': (205, 60, 21), }`.
fn parse_header(text: &str, file: &str) -> Result<Header, TrialError> {
    let bad = |what: &str| {
        TrialError::malformed(
            file,
            format!(
                "the .npy header `{}` {what}",
                quote(text.trim(), QUOTE_CHARS)
            ),
        )
    };
    let descr = quoted_value(text, "descr").ok_or_else(|| bad("has no 'descr' string"))?;
    let fortran_order = match after_key(text, "fortran_order").map(|rest| rest.trim_start()) {
        Some(rest) if rest.starts_with("True") => true,
        Some(rest) if rest.starts_with("False") => false,
        _ => return Err(bad("has no 'fortran_order': True/False")),
    };
    let shape_text = after_key(text, "shape")
        .and_then(|rest| rest.trim_start().strip_prefix('('))
        .and_then(|rest| rest.split_once(')'))
        .map(|(inside, _)| inside)
        .ok_or_else(|| bad("has no 'shape' tuple"))?;
    let shape = shape_text
        .split(',')
        .map(str::trim)
        .filter(|item| !item.is_empty())
        .map(|item| item.parse::<u64>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| bad("has a shape that is not a tuple of whole numbers"))?;
    let unsupported = || TrialError::UnsupportedDtype {
        file: file.to_owned(),
        descr: descr.to_owned(),
    };
    let mut chars = descr.chars();
    let little_endian = match chars.next() {
        Some('<' | '|' | '=') => true, // '=' is native; every wasm32 and x86 host is little-endian
        Some('>') => false,
        _ => return Err(unsupported()),
    };
    let kind = match chars.next() {
        Some('f') => Kind::Float,
        Some('i') => Kind::Signed,
        Some('u') => Kind::Unsigned,
        _ => return Err(unsupported()),
    };
    let size: usize = chars.as_str().parse().map_err(|_| unsupported())?;
    let supported = match kind {
        Kind::Float => matches!(size, 4 | 8),
        Kind::Signed | Kind::Unsigned => matches!(size, 1 | 2 | 4 | 8),
    };
    if !supported {
        return Err(unsupported());
    }
    Ok(Header {
        little_endian,
        kind,
        size,
        fortran_order,
        shape,
    })
}

/// The text after `'key':` (either quote style).
fn after_key<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    [format!("'{key}'"), format!("\"{key}\"")]
        .iter()
        .find_map(|quoted| {
            let start = text.find(quoted.as_str())? + quoted.len();
            text.get(start..)?.trim_start().strip_prefix(':')
        })
}

/// The quoted string value of `key`.
fn quoted_value<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let rest = after_key(text, key)?.trim_start();
    let quote = rest.chars().next().filter(|c| *c == '\'' || *c == '"')?;
    let rest = rest.get(1..)?;
    rest.split_once(quote).map(|(value, _)| value)
}

/// Decodes one element of 1, 2, 4 or 8 bytes (NaN for any other length, which the length checks exclude).
fn decode(raw: &[u8], kind: Kind, little_endian: bool) -> f64 {
    let size = raw.len();
    if !matches!(size, 1 | 2 | 4 | 8) {
        return f64::NAN;
    }
    let mut buffer = [0_u8; 8];
    for (index, byte) in raw.iter().enumerate() {
        let slot = if little_endian {
            index
        } else {
            size - 1 - index
        };
        if let Some(target) = buffer.get_mut(slot) {
            *target = *byte;
        }
    }
    let bits = u64::from_le_bytes(buffer);
    let shift = 64 - 8 * size as u32; // 0 to 56: sign-extends signed integers narrower than 8 bytes
    match (kind, size) {
        (Kind::Float, 4) => f64::from(f32::from_bits(bits as u32)),
        (Kind::Float, _) => f64::from_bits(bits),
        (Kind::Signed, _) => (((bits << shift) as i64) >> shift) as f64,
        (Kind::Unsigned, _) => bits as f64,
    }
}
