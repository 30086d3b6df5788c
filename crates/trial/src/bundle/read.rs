//! Reading bundles, with every length checked against the bytes actually present.

use super::{
    align8, ArrayEntry, BundleHeader, Dtype, PressureEntry, FORMAT_MAJOR, MAGIC, PREAMBLE_BYTES,
};
use crate::error::TrialError;
use crate::model::Trial;
use crate::pressure::MeasuredPressure;

/// Reads a bundle written by [`write_bundle`](super::write_bundle) (any minor version of major
/// [`FORMAT_MAJOR`]).
///
/// # Errors
/// [`TrialError::Malformed`] for a wrong magic, bad JSON or an array directory inconsistent with the recordings;
/// [`TrialError::NewerBundleVersion`] for a newer major version; [`TrialError::Truncated`] when the file is
/// shorter than its header or arrays say; [`TrialError::Invalid`] when the decoded trial fails validation.
pub fn read_bundle(bytes: &[u8]) -> Result<Trial, TrialError> {
    read_bundle_named(bytes, "bundle")
}

fn u32_at(bytes: &[u8], offset: usize) -> Option<u32> {
    let field: [u8; 4] = bytes.get(offset..offset + 4)?.try_into().ok()?;
    Some(u32::from_le_bytes(field))
}

/// [`read_bundle`] with a file name for the messages.
pub(crate) fn read_bundle_named(bytes: &[u8], file: &str) -> Result<Trial, TrialError> {
    let json = read_preamble(bytes, file)?;
    let header: BundleHeader = serde_json::from_slice(json).map_err(|error| {
        TrialError::malformed(file, format!("the JSON header does not parse: {error}"))
    })?;
    let data = bytes
        .get(align8(PREAMBLE_BYTES + json.len()).min(bytes.len())..)
        .unwrap_or_default();
    let mut pressure = Vec::with_capacity(header.pressure.len().min(1024));
    for (index, entry) in header.pressure.iter().enumerate() {
        pressure.push(read_pressure(entry, index, &header.arrays, data, file)?);
    }
    let force_plates = header
        .force_plates
        .iter()
        .map(|plate| plate.read(&header.arrays, data, file))
        .collect::<Result<Vec<_>, _>>()?;
    let markers = header
        .markers
        .as_ref()
        .map(|markers| markers.read(&header.arrays, data, file))
        .transpose()?;
    let trial = Trial {
        subject: header.subject,
        pressure,
        force_plates,
        markers,
        events: header.events,
        provenance: header.provenance,
    };
    trial.validate()?;
    Ok(trial)
}

/// Checks the 16-byte preamble (magic, version, JSON length) and returns the JSON header's bytes.
fn read_preamble<'a>(bytes: &'a [u8], file: &str) -> Result<&'a [u8], TrialError> {
    if bytes.len() < PREAMBLE_BYTES {
        if !bytes.is_empty()
            && !MAGIC.starts_with(bytes.get(..bytes.len().min(4)).unwrap_or_default())
        {
            return Err(TrialError::malformed(
                file,
                "not a stancelab bundle: it does not start with `STLB`",
            ));
        }
        return Err(TrialError::truncated(
            file,
            0,
            format!("{} bytes, shorter than the 16-byte preamble", bytes.len()),
        ));
    }
    if !bytes.starts_with(MAGIC) {
        return Err(TrialError::malformed(
            file,
            "not a stancelab bundle: it does not start with `STLB`",
        ));
    }
    let (major, minor, json_length) = match (u32_at(bytes, 4), u32_at(bytes, 8), u32_at(bytes, 12))
    {
        (Some(major), Some(minor), Some(length)) => (major, minor, length),
        _ => return Err(TrialError::truncated(file, 0, "the preamble is incomplete")),
    };
    if major > FORMAT_MAJOR {
        return Err(TrialError::NewerBundleVersion {
            file: file.to_owned(),
            found_major: major,
            found_minor: minor,
            supported_major: FORMAT_MAJOR,
        });
    }
    if major == 0 {
        return Err(TrialError::malformed(
            file,
            "bundle format version 0 does not exist; the file is damaged",
        ));
    }
    let json_end = usize::try_from(json_length)
        .ok()
        .and_then(|length| PREAMBLE_BYTES.checked_add(length));
    json_end
        .and_then(|end| bytes.get(PREAMBLE_BYTES..end))
        .ok_or_else(|| {
            TrialError::truncated(
                file,
                0,
                format!(
                    "the JSON header claims {json_length} bytes, the file has {}",
                    bytes.len()
                ),
            )
        })
}

/// Pressure recording `index` from its directory entries.
fn read_pressure(
    entry: &PressureEntry,
    index: usize,
    arrays: &[ArrayEntry],
    data: &[u8],
    file: &str,
) -> Result<MeasuredPressure, TrialError> {
    let shape = &entry.header;
    let frames_shape = [shape.frames as u64, shape.rows as u64, shape.cols as u64];
    let frames = array(
        arrays,
        entry.frames_array,
        Dtype::F32,
        &frames_shape,
        data,
        file,
    )?;
    let mask = array(
        arrays,
        entry.mask_array,
        Dtype::U8,
        &frames_shape[1..],
        data,
        file,
    )?;
    let mask = mask
        .iter()
        .map(|&byte| match byte {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(TrialError::malformed(
                file,
                format!("pressure {index} mask holds {other}; masks are 0 or 1"),
            )),
        })
        .collect::<Result<Vec<bool>, _>>()?;
    let frames_pa = frames
        .chunks_exact(4)
        .map(|chunk| f32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]))
        .collect();
    Ok(MeasuredPressure {
        rows: shape.rows,
        cols: shape.cols,
        layout: shape.layout.clone(),
        placement: shape.placement,
        rate_hz: shape.rate_hz,
        start_time_s: shape.start_time_s,
        frames_pa,
        mask,
        original_units: shape.original_units.clone(),
        foot: shape.foot,
    })
}

/// The bytes of directory entry `index`, checked: it exists, has the expected dtype and shape, is 8-byte aligned,
/// its length is product(shape) x size, and it lies inside the data section.
pub(super) fn array<'a>(
    directory: &[ArrayEntry],
    index: usize,
    dtype: Dtype,
    shape: &[u64],
    data: &'a [u8],
    file: &str,
) -> Result<&'a [u8], TrialError> {
    let entry = directory.get(index).ok_or_else(|| {
        TrialError::malformed(
            file,
            format!(
                "array {index} is referenced but the directory has {}",
                directory.len()
            ),
        )
    })?;
    let name = &entry.name;
    if entry.dtype != dtype || entry.shape != shape {
        return Err(TrialError::malformed(
            file,
            format!(
                "array `{name}` is {:?} {:?}, expected {dtype:?} {shape:?}",
                entry.dtype, entry.shape
            ),
        ));
    }
    let expected = shape
        .iter()
        .try_fold(dtype.size() as u64, |length, &dimension| {
            length.checked_mul(dimension)
        });
    if expected != Some(entry.length_bytes) {
        return Err(TrialError::malformed(
            file,
            format!(
                "array `{name}` has length {} bytes, expected {expected:?} for shape {shape:?}",
                entry.length_bytes
            ),
        ));
    }
    if entry.offset % 8 != 0 {
        return Err(TrialError::malformed(
            file,
            format!(
                "array `{name}` starts at {}, not 8-byte aligned",
                entry.offset
            ),
        ));
    }
    let range = usize::try_from(entry.offset)
        .ok()
        .zip(usize::try_from(entry.length_bytes).ok())
        .and_then(|(start, length)| Some(start..start.checked_add(length)?));
    range.and_then(|range| data.get(range)).ok_or_else(|| {
        TrialError::truncated(
            file,
            0,
            format!(
                "array `{name}` spans bytes {}..+{} of the data section, which has {}",
                entry.offset,
                entry.length_bytes,
                data.len()
            ),
        )
    })
}
