//! C3D (c3d.org): a 512-byte header block, a parameter section, then frames of 3D points
//! (x, y, z, residual word) followed by that frame's analog samples, as 16-bit integers (scaled by
//! `POINT:SCALE`) or floats (when the scale is negative), in the byte order and float format of the writing
//! processor (Intel, DEC or MIPS). Every count is checked against the bytes present before anything is
//! allocated, so a corrupt header is an error, not an allocation.
//!
//! Axes: C3D labs are normally z up and are kept as they are; when `POINT:Y_SCREEN` is `+Y` (a y-up lab)
//! points and plates are rotated by [`y_up_to_z_up`](super::y_up_to_z_up). Lengths follow `POINT:UNITS`
//! (mm when absent, the C3D default).
//!
//! Not read: events, `POINT:FRAMES` beyond the header's 65535-frame limit, force plate types 1 and 4+
//! (a file with one is an error naming the plate), and `ANALOG:BITS`/`ANALOG:FORMAT` beyond `UNSIGNED`.

mod bytes;
mod params;
mod plates;

use bytes::{Processor, Words};
use params::Params;
use stancelab_core::text::quote;

use crate::error::QUOTE_CHARS;

use super::{metres_per_unit, y_up_to_z_up, ForcePlate, KineticsError, Markers, LENGTH_UNITS};

/// Analog channels of a C3D file, after `(raw - ANALOG:OFFSET) * ANALOG:SCALE * ANALOG:GEN_SCALE`, in the
/// units `ANALOG:UNITS` names (N, N.mm, V, ...: not converted to SI; the force plates are).
#[derive(Clone, Debug, PartialEq)]
pub struct AnalogChannels {
    /// Sampling rate (Hz).
    pub rate_hz: f64,
    /// Time of the first sample (s).
    pub t0_s: f64,
    /// `ANALOG:LABELS`, one per channel (empty where the file gives none).
    pub labels: Vec<String>,
    /// `ANALOG:UNITS`, one per channel (empty where the file gives none).
    pub units: Vec<String>,
    /// Values, row-major samples x channels.
    pub values: Vec<f64>,
}

impl AnalogChannels {
    /// Number of samples per channel.
    #[must_use]
    pub fn sample_count(&self) -> usize {
        self.values
            .len()
            .checked_div(self.labels.len())
            .unwrap_or(0)
    }

    /// Channel `index` over all samples; empty when out of range.
    #[must_use]
    pub fn channel(&self, index: usize) -> Vec<f64> {
        if index >= self.labels.len() {
            return Vec::new();
        }
        self.values
            .iter()
            .skip(index)
            .step_by(self.labels.len())
            .copied()
            .collect()
    }
}

/// What a C3D file holds: markers, force plates and the analog channels they were computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dTrial {
    /// 3D points (m, z-up lab); points whose residual word is negative (invalid) are NaN.
    pub markers: Markers,
    /// Force plates of types 2 and 3 (lab frame, SI), named `plate 1`, `plate 2`, ...
    pub force_plates: Vec<ForcePlate>,
    /// The analog channels.
    pub analog: AnalogChannels,
}

/// The header words this reader uses (C3D User Guide, "The header section").
struct Header {
    points: usize,
    analog_per_frame: usize,
    first_frame: usize,
    frames: usize,
    scale: f64,
    data_start_block: usize,
    rate_hz: f64,
}

/// Reads a C3D file: markers, force plates (types 2 and 3) and analog channels.
///
/// `file` is a name hint used in error messages.
///
/// # Errors
/// Not a C3D file (byte 2 is not 0x50), an unknown processor type, a parameter or data section running past
/// the end of the file, inconsistent counts (`POINT:USED` vs the header, analog words not a multiple of
/// `ANALOG:USED`), unknown units, or unsupported force plate types (1, 4+).
pub fn read_c3d(bytes: &[u8], file: &str) -> Result<C3dTrial, KineticsError> {
    let (words, params) = open_sections(bytes, file)?;
    let header = read_header(file, words, &params)?;
    let layout = frame_layout(bytes.len(), file, &header, &params)?;
    let (to_lab, metres) = lab_frame(file, &params)?;
    let t0_s = header.first_frame.saturating_sub(1) as f64 / header.rate_hz;
    let analog_rate_hz = params
        .scalar("ANALOG", "RATE")
        .filter(|r| r.is_finite() && *r > 0.0)
        .unwrap_or(header.rate_hz * layout.per_channel as f64);
    let scaling = AnalogScaling::of(&params, layout.analog_count)?;
    let (positions_m, values) = read_frames(words, &header, &layout, &scaling, (to_lab, metres));
    let analog_count = layout.analog_count;
    let pad = |mut v: Vec<String>, n: usize| {
        v.resize(n, String::new());
        v
    };
    let analog = AnalogChannels {
        rate_hz: analog_rate_hz,
        t0_s,
        labels: pad(params.strings_continued("ANALOG", "LABELS"), analog_count),
        units: pad(params.strings_continued("ANALOG", "UNITS"), analog_count),
        values,
    };
    let mut names = params.strings_continued("POINT", "LABELS");
    names.truncate(header.points);
    for k in names.len()..header.points {
        names.push(format!("point {}", k + 1));
    }
    let markers = Markers {
        rate_hz: header.rate_hz,
        t0_s,
        names,
        positions_m,
    };
    let force_plates = plates::force_plates(&params, &analog, layout.per_channel, metres, to_lab)?;
    Ok(C3dTrial {
        markers,
        force_plates,
        analog,
    })
}

/// Checks the header block and the parameter section's start, then parses the parameters.
fn open_sections<'a>(bytes: &'a [u8], file: &str) -> Result<(Words<'a>, Params), KineticsError> {
    let bad = |location: &str, detail: String| KineticsError::BadC3d {
        file: file.to_owned(),
        location: location.to_owned(),
        detail,
    };
    let truncated = |detail: String| KineticsError::Truncated {
        file: file.to_owned(),
        detail,
    };
    if bytes.len() < 512 {
        return Err(truncated(format!(
            "{} bytes, less than the 512-byte header block",
            bytes.len()
        )));
    }
    if bytes.get(1) != Some(&0x50) {
        return Err(bad(
            "header byte 2",
            format!(
                "is {:#04x}, expected 0x50: this is not a C3D file",
                bytes.get(1).copied().unwrap_or(0)
            ),
        ));
    }
    let param_block = usize::from(bytes.first().copied().unwrap_or(0));
    if param_block < 2 {
        return Err(bad(
            "header byte 1",
            format!("parameter section starts at block {param_block}; it must be 2 or later"),
        ));
    }
    let param_at = (param_block - 1) * 512;
    let (Some(&param_blocks), Some(&code)) = (bytes.get(param_at + 2), bytes.get(param_at + 3))
    else {
        return Err(truncated(format!(
            "the parameter section should start at byte {param_at}"
        )));
    };
    let processor = Processor::from_code(code).ok_or_else(|| {
        bad(
            "parameter section byte 4",
            format!("processor type {code}; expected 84 (Intel), 85 (DEC) or 86 (MIPS)"),
        )
    })?;
    let words = Words {
        data: bytes,
        processor,
    };
    let param_end = param_at + 512 * usize::from(param_blocks.max(1));
    if param_end > bytes.len() {
        return Err(truncated(format!(
            "the parameter section ({param_blocks} blocks from byte {param_at}) ends past the file's {} bytes",
            bytes.len()
        )));
    }
    let params = params::parse(file, words, param_at + 4, param_end)?;
    Ok((words, params))
}

/// How a frame of the data section is laid out.
struct FrameLayout {
    /// Floats (a negative `POINT:SCALE`) rather than 16-bit integers.
    float: bool,
    /// Bytes per word: 4 or 2.
    word: usize,
    /// Analog channels.
    analog_count: usize,
    /// Analog samples per channel per frame.
    per_channel: usize,
    /// Words per frame: 4 per point, then the analog samples.
    frame_words: usize,
    /// Byte offset of the first frame.
    data_at: usize,
}

/// The data section's layout, checked against `ANALOG:USED` and the file's length.
fn frame_layout(
    len: usize,
    file: &str,
    header: &Header,
    params: &Params,
) -> Result<FrameLayout, KineticsError> {
    let float = header.scale < 0.0;
    let word = if float { 4 } else { 2 };
    let analog_count = match params.scalar("ANALOG", "USED") {
        Some(n) if n >= 0.0 => n as usize,
        Some(n) => return Err(params.error("ANALOG", "USED", format!("{n} channels"))),
        None => usize::from(header.analog_per_frame > 0),
    };
    let per_channel = if analog_count == 0 {
        0
    } else if header.analog_per_frame % analog_count == 0 {
        header.analog_per_frame / analog_count
    } else {
        return Err(params.error(
            "ANALOG",
            "USED",
            format!(
                "{analog_count} channels do not divide the header's {} analog values per frame",
                header.analog_per_frame
            ),
        ));
    };
    let analog_count = if per_channel == 0 { 0 } else { analog_count };
    let frame_words = header.points * 4 + header.analog_per_frame;
    let data_at = (header.data_start_block.max(1) - 1) * 512;
    let needed = header
        .frames
        .checked_mul(frame_words * word)
        .and_then(|n| n.checked_add(data_at));
    match needed {
        Some(end) if end <= len => {}
        _ => {
            return Err(KineticsError::Truncated {
                file: file.to_owned(),
                detail: format!(
                    "{} frames of {} points and {} analog values need {} bytes from byte {data_at}, the file has {len}",
                    header.frames,
                    header.points,
                    header.analog_per_frame,
                    header.frames as u128 * (frame_words * word) as u128,
                ),
            })
        }
    }
    Ok(FrameLayout {
        float,
        word,
        analog_count,
        per_channel,
        frame_words,
        data_at,
    })
}

/// A point in the file's axes and units to the z-up lab.
type ToLab = fn([f64; 3]) -> [f64; 3];

/// The rotation into the z-up lab (`POINT:Y_SCREEN`) and metres per length unit (`POINT:UNITS`).
fn lab_frame(file: &str, params: &Params) -> Result<(ToLab, f64), KineticsError> {
    let y_screen = params
        .string("POINT", "Y_SCREEN")
        .map(|s| s.to_ascii_uppercase());
    let to_lab: ToLab = match y_screen.as_deref() {
        None | Some("") | Some("+Z") => |v| v,
        Some("+Y") => y_up_to_z_up,
        Some(other) => {
            return Err(params.error(
                "POINT",
                "Y_SCREEN",
                format!(
                    "is `{}`; only +Z (z up) and +Y (y up) labs are supported",
                    quote(other, QUOTE_CHARS)
                ),
            ))
        }
    };
    let units = params
        .string("POINT", "UNITS")
        .unwrap_or_else(|| "mm".to_owned());
    let metres = metres_per_unit(&units).ok_or_else(|| KineticsError::UnknownUnits {
        file: file.to_owned(),
        location: "parameter POINT:UNITS".to_owned(),
        quantity: "length",
        units: units.clone(),
        accepted: LENGTH_UNITS,
    })?;
    Ok((to_lab, metres))
}

/// `(raw - ANALOG:OFFSET) * ANALOG:SCALE * ANALOG:GEN_SCALE` per channel; `ANALOG:FORMAT
/// UNSIGNED` words read as 0..65535.
struct AnalogScaling {
    scales: Vec<f64>,
    offsets: Vec<f64>,
    gen_scale: f64,
    unsigned: bool,
}

impl AnalogScaling {
    fn of(params: &Params, analog_count: usize) -> Result<Self, KineticsError> {
        let (scales, offsets) = if analog_count > 0 {
            (
                params.require_numbers("ANALOG", "SCALE", analog_count)?,
                params
                    .numbers("ANALOG", "OFFSET")
                    .unwrap_or_else(|| vec![0.0; analog_count]),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        Ok(Self {
            scales,
            offsets,
            gen_scale: params.scalar("ANALOG", "GEN_SCALE").unwrap_or(1.0),
            unsigned: params
                .string("ANALOG", "FORMAT")
                .is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED")),
        })
    }
}

/// Reads every frame: point positions (lab, m; NaN where the residual word marks a point
/// invalid) and analog values, row-major samples x channels.
fn read_frames(
    words: Words<'_>,
    header: &Header,
    layout: &FrameLayout,
    scaling: &AnalogScaling,
    (to_lab, metres): (ToLab, f64),
) -> (Vec<[f64; 3]>, Vec<f64>) {
    let (float, word, analog_count) = (layout.float, layout.word, layout.analog_count);
    let point_scale = header.scale.abs();
    let mut positions_m = Vec::with_capacity(header.frames * header.points);
    let mut values = Vec::with_capacity(header.frames * layout.per_channel * analog_count);
    for frame in 0..header.frames {
        let at = layout.data_at + frame * layout.frame_words * word;
        let read = |k: usize| -> f64 {
            let o = at + k * word;
            let v = if float {
                words.f32(o).map(f64::from)
            } else {
                words.i16(o).map(f64::from)
            };
            v.unwrap_or(f64::NAN)
        };
        for p in 0..header.points {
            let s = if float { 1.0 } else { point_scale };
            let xyz = [read(4 * p), read(4 * p + 1), read(4 * p + 2)];
            positions_m.push(if invalid_residual(read(4 * p + 3)) {
                [f64::NAN; 3]
            } else {
                to_lab([
                    xyz[0] * s * metres,
                    xyz[1] * s * metres,
                    xyz[2] * s * metres,
                ])
            });
        }
        for k in 0..layout.per_channel * analog_count {
            let c = k % analog_count;
            let mut raw = read(4 * header.points + k);
            let mut offset = scaling.offsets.get(c).copied().unwrap_or(0.0);
            if scaling.unsigned && !float {
                raw = raw.rem_euclid(65536.0);
                offset = offset.rem_euclid(65536.0);
            }
            let scale = scaling.scales.get(c).copied().unwrap_or(1.0);
            values.push((raw - offset) * scale * scaling.gen_scale);
        }
    }
    (positions_m, values)
}

/// True when a point's fourth word marks it invalid: the word is a signed 16-bit integer (camera mask in the
/// high byte, residual in the low byte), negative when the point was not seen. Float files store that
/// integer as a float, so 65535.0 (as Qualisys writes gaps) is the word 0xFFFF, i.e. -1.
fn invalid_residual(word: f64) -> bool {
    if !(0.0..65536.0).contains(&word) {
        return true;
    }
    (word as u32) & 0x8000 != 0
}

/// The header words, cross-checked with the parameters that repeat them.
fn read_header(file: &str, words: Words<'_>, params: &Params) -> Result<Header, KineticsError> {
    let word = |k: usize| usize::from(words.u16(2 * k).unwrap_or(0));
    let bad = |location: &str, detail: String| KineticsError::BadC3d {
        file: file.to_owned(),
        location: location.to_owned(),
        detail,
    };
    let points = word(1);
    if let Some(used) = params.scalar("POINT", "USED") {
        // POINT:USED is a signed word that writers use as unsigned past 32767.
        if used.rem_euclid(65536.0) as usize != points {
            return Err(params.error(
                "POINT",
                "USED",
                format!("is {used} but the header (word 2) says {points} points"),
            ));
        }
    }
    let first_frame = word(3);
    let last_frame = word(4);
    if last_frame < first_frame {
        return Err(bad(
            "header words 4-5",
            format!("last frame {last_frame} is before first frame {first_frame}"),
        ));
    }
    let scale = params
        .scalar("POINT", "SCALE")
        .or_else(|| words.f32(12).map(f64::from))
        .unwrap_or(f64::NAN);
    if !(scale.is_finite() && scale != 0.0) {
        return Err(params.error("POINT", "SCALE", format!("is {scale}; it must be non-zero")));
    }
    let rate_hz = params
        .scalar("POINT", "RATE")
        .or_else(|| words.f32(20).map(f64::from))
        .unwrap_or(f64::NAN);
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(params.error(
            "POINT",
            "RATE",
            format!("is {rate_hz} Hz; it must be positive"),
        ));
    }
    let data_start_block = match params.scalar("POINT", "DATA_START") {
        Some(b) => b.rem_euclid(65536.0) as usize,
        None => word(8),
    };
    if data_start_block < 2 {
        return Err(params.error(
            "POINT",
            "DATA_START",
            format!("is block {data_start_block}; data follows the header and parameters"),
        ));
    }
    Ok(Header {
        points,
        analog_per_frame: word(2),
        first_frame,
        frames: last_frame - first_frame + 1,
        scale,
        data_start_block,
        rate_hz,
    })
}
