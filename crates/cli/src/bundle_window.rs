//! One footprint's frames of a long `.stlb` bundle, read without holding the whole recording:
//! the frames are streamed once for the per-frame total load, each stance's frames are read
//! to find its footprints, and only the chosen footprint's frames (its stance and 3 frames
//! either side) become the trial, a bundle of those frames decoded by `stancelab_trial`'s own
//! reader. Memory follows the stance, not the recording.
//!
//! Only a bundle's first pressure recording on a regular grid is read this way (the layout of
//! `crates/trial/BUNDLE.md`); any other file, or a recording small enough to read whole, takes
//! the ordinary path.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use anyhow::{Context, Result};
use serde_json::Value;
use stancelab_compare::{detect_stances, find_footprints, Footprint, StanceThresholds};
use stancelab_pipeline::{choose_footprint, footprint_window, RecordingWindow};
use stancelab_trial::{
    read_any, GridPlacement, MeasuredPressure, ReadOptions, SensorLayout, Trial,
};

use crate::io;

/// Recordings of at most this many bytes of frames are read whole.
pub const READ_WHOLE_BELOW_BYTES: u64 = 32 << 20;

/// Frames per read while streaming the total load.
const CHUNK_BYTES: usize = 4 << 20;

/// The first pressure recording of a bundle, as its header describes it.
struct Recording {
    /// The parsed JSON header.
    header: Value,
    /// File offset of the data section.
    data_offset: u64,
    /// Index of the frames array in `arrays`, its offset in the data section and its length.
    frames_array: usize,
    frames_offset: u64,
    frames_bytes: u64,
    frames: usize,
    rows: usize,
    cols: usize,
    /// The recording without frames: layout, placement, rate, start time, mask.
    empty: MeasuredPressure,
}

impl Recording {
    fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// Frames `range` of the recording, read from the file, with the recording's grid.
    fn frames(&self, file: &mut File, range: std::ops::Range<usize>) -> Result<MeasuredPressure> {
        let bytes = self.frame_bytes(file, range.clone())?;
        Ok(MeasuredPressure {
            start_time_s: self.empty.time_s(range.start),
            frames_pa: f32s(&bytes),
            ..self.empty.clone()
        })
    }

    fn frame_bytes(&self, file: &mut File, range: std::ops::Range<usize>) -> Result<Vec<u8>> {
        let frame_bytes = (self.cells() * 4) as u64;
        file.seek(SeekFrom::Start(
            self.data_offset + self.frames_offset + range.start as u64 * frame_bytes,
        ))?;
        let mut bytes = vec![0_u8; range.len() * self.cells() * 4];
        file.read_exact(&mut bytes)?;
        Ok(bytes)
    }
}

fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

fn usize_at(v: &Value, key: &str) -> Option<usize> {
    v.get(key)?.as_u64().and_then(|n| usize::try_from(n).ok())
}

/// Reads the header of a bundle whose first recording is a large regular grid; `None` for
/// anything else (the ordinary reader then reads it, and reports what is wrong with it).
fn recording(file: &mut File, file_len: u64, min_bytes: u64) -> Option<Recording> {
    let mut preamble = [0_u8; 16];
    file.read_exact(&mut preamble).ok()?;
    let word = |i: usize| {
        u32::from_le_bytes([
            preamble[i],
            preamble[i + 1],
            preamble[i + 2],
            preamble[i + 3],
        ])
    };
    if &preamble[..4] != b"STLB" || word(4) != 1 {
        return None;
    }
    let json_len = u64::from(word(12));
    if json_len > (64 << 20) || 16 + json_len > file_len {
        return None;
    }
    let mut json = vec![0_u8; usize::try_from(json_len).ok()?];
    file.read_exact(&mut json).ok()?;
    let header: Value = serde_json::from_slice(&json).ok()?;
    let pressure = header.get("pressure")?.as_array()?;
    let p = pressure.first()?;
    let (frames, rows, cols) = (
        usize_at(p, "frames")?,
        usize_at(p, "rows")?,
        usize_at(p, "cols")?,
    );
    let arrays = header.get("arrays")?.as_array()?;
    let frames_array = usize_at(p, "frames_array")?;
    let mask_array = usize_at(p, "mask_array")?;
    let entry = |i: usize| -> Option<(u64, u64)> {
        let a = arrays.get(i)?;
        Some((a.get("offset")?.as_u64()?, a.get("length_bytes")?.as_u64()?))
    };
    let (frames_offset, frames_bytes) = entry(frames_array)?;
    let (mask_offset, mask_bytes) = entry(mask_array)?;
    let cells = rows.checked_mul(cols)?;
    let data_offset = (16 + json_len).div_ceil(8) * 8;
    let expected = (frames as u64).checked_mul(cells as u64)?.checked_mul(4)?;
    if frames_bytes != expected || frames_bytes < min_bytes || mask_bytes != cells as u64 {
        return None;
    }
    if data_offset + frames_offset + frames_bytes > file_len
        || data_offset + mask_offset + mask_bytes > file_len
    {
        return None;
    }
    let layout: SensorLayout = serde_json::from_value(p.get("layout")?.clone()).ok()?;
    layout.grid_m()?;
    let placement: GridPlacement = serde_json::from_value(p.get("placement")?.clone()).ok()?;
    file.seek(SeekFrom::Start(data_offset + mask_offset)).ok()?;
    let mut mask = vec![0_u8; cells];
    file.read_exact(&mut mask).ok()?;
    let empty = MeasuredPressure {
        rows,
        cols,
        layout,
        placement,
        rate_hz: p.get("rate_hz")?.as_f64()?,
        start_time_s: p.get("start_time_s")?.as_f64()?,
        frames_pa: Vec::new(),
        mask: mask.iter().map(|&m| m != 0).collect(),
        original_units: String::new(),
        foot: None,
    };
    Some(Recording {
        header,
        data_offset,
        frames_array,
        frames_offset,
        frames_bytes,
        frames,
        rows,
        cols,
        empty,
    })
}

/// The recording's total load per frame, N, streamed in chunks.
fn total_load(file: &mut File, rec: &Recording) -> Result<Vec<f64>> {
    let per_chunk = (CHUNK_BYTES / (rec.cells() * 4)).max(1);
    let mut total = Vec::with_capacity(rec.frames);
    let mut first = 0;
    while first < rec.frames {
        let end = (first + per_chunk).min(rec.frames);
        let chunk = rec.frames(file, first..end)?;
        for f in 0..chunk.frame_count() {
            total.push(chunk.total_force_n(f)?);
        }
        first = end;
    }
    Ok(total)
}

/// Every footprint of the recording: the stances of the total load, each split in space from
/// its own frames (and one either side).
fn footprints(file: &mut File, rec: &Recording, total: &[f64]) -> Result<Vec<Footprint>> {
    let thresholds = StanceThresholds::default();
    let stances = detect_stances(
        total,
        rec.empty.rate_hz,
        rec.empty.start_time_s,
        &thresholds,
    )?;
    let mut out = Vec::new();
    for stance in stances {
        let range = stance.first.saturating_sub(1)..(stance.end + 1).min(rec.frames);
        let window = rec.frames(file, range.clone())?;
        let found = find_footprints(&window, &total[range.clone()], &thresholds)?;
        for mut f in found {
            if f.region.is_none() {
                // One foot: the footprint is the recording's stance, as `find_footprints` on
                // the whole recording gives it (its completeness needs the frames before).
                f.stance = stance;
            } else {
                f.stance.first += range.start;
                f.stance.end += range.start;
            }
            out.push(f);
        }
    }
    Ok(out)
}

/// The bundle of frames `range` only: the header's frame count, start time and array offsets
/// changed, the other arrays copied.
fn window_bundle(
    file: &mut File,
    file_len: u64,
    rec: &Recording,
    range: std::ops::Range<usize>,
) -> Result<Vec<u8>> {
    let align8 = |n: u64| n.div_ceil(8) * 8;
    let new_bytes = (range.len() * rec.cells() * 4) as u64;
    let shrink = align8(rec.frames_bytes) - align8(new_bytes);
    let mut header = rec.header.clone();
    let p = &mut header["pressure"][0];
    p["frames"] = range.len().into();
    p["start_time_s"] = rec.empty.time_s(range.start).into();
    if let Some(arrays) = header["arrays"].as_array_mut() {
        for (i, a) in arrays.iter_mut().enumerate() {
            let offset = a["offset"].as_u64().unwrap_or(0);
            if i == rec.frames_array {
                a["length_bytes"] = new_bytes.into();
                a["shape"][0] = range.len().into();
            } else if offset > rec.frames_offset {
                a["offset"] = (offset - shrink).into();
            }
        }
    }
    let json = serde_json::to_vec(&header)?;
    let mut out = Vec::new();
    out.extend_from_slice(b"STLB");
    out.extend_from_slice(&1_u32.to_le_bytes());
    out.extend_from_slice(&0_u32.to_le_bytes());
    out.extend_from_slice(&u32::try_from(json.len())?.to_le_bytes());
    out.extend_from_slice(&json);
    out.resize(usize::try_from(align8(out.len() as u64))?, 0);
    let copy = |file: &mut File, out: &mut Vec<u8>, from: u64, len: u64| -> Result<()> {
        file.seek(SeekFrom::Start(from))?;
        file.take(len).read_to_end(out)?;
        Ok(())
    };
    copy(file, &mut out, rec.data_offset, rec.frames_offset)?;
    out.extend_from_slice(&rec.frame_bytes(file, range)?);
    out.resize(
        out.len() + usize::try_from(align8(new_bytes) - new_bytes)?,
        0,
    );
    let after = rec.data_offset + rec.frames_offset + align8(rec.frames_bytes);
    copy(file, &mut out, after, file_len.saturating_sub(after))?;
    Ok(out)
}

/// The trial of one footprint of a long bundle (`stance`: as `--stance`, else the first
/// complete footprint) and where its frames lie in the recording; `None` when the file is not
/// a bundle of a long gridded recording, or its footprint cannot be chosen (the ordinary path
/// then reads it and reports why).
///
/// # Errors
/// Unreadable files; the bundle reader's errors on the footprint's frames.
pub fn read_footprint(
    path: &Path,
    stance: Option<usize>,
    min_bytes: u64,
) -> Result<Option<(Trial, RecordingWindow)>> {
    let (mut file, meta) = io::open_regular(path)?;
    let Some(rec) = recording(&mut file, meta.len(), min_bytes) else {
        return Ok(None);
    };
    let cannot = || format!("cannot read {}", path.display());
    let total = total_load(&mut file, &rec).with_context(cannot)?;
    let footprints = footprints(&mut file, &rec, &total).with_context(cannot)?;
    let Ok(index) = choose_footprint(&footprints, stance) else {
        return Ok(None);
    };
    let window = footprint_window(&footprints[index].stance, rec.frames);
    let first_frame = window.start;
    let bytes = window_bundle(&mut file, meta.len(), &rec, window).with_context(cannot)?;
    let name = path.to_string_lossy();
    let (trial, _) = read_any(&bytes, &name, &ReadOptions::default())
        .with_context(|| format!("reading {}", path.display()))?;
    Ok(Some((
        trial,
        RecordingWindow {
            first_frame,
            footprints,
        },
    )))
}

#[cfg(test)]
mod tests {
    use stancelab_pipeline::{prepare, prepare_window, PrepareOptions};
    use stancelab_synth::{lengthen_recording, two_step_walkway, HiddenEffects, TruthModel};
    use stancelab_trial::write_bundle;

    use super::read_footprint;

    #[test]
    fn a_footprint_read_alone_prepares_as_the_whole_recording_does() {
        let mut model = TruthModel::healthy_default();
        model.walking.frames = 40;
        let (plate, _) = two_step_walkway(&model, &HiddenEffects::default(), 3).unwrap();
        let long = lengthen_recording(&plate, 700, 2000).unwrap();
        let path =
            std::env::temp_dir().join(format!("stancelab-window-{}.stlb", std::process::id()));
        std::fs::write(&path, write_bundle(&long).unwrap()).unwrap();
        for stance in [0, 1] {
            let options = PrepareOptions {
                stance: Some(stance),
                ..PrepareOptions::default()
            };
            let whole = prepare(&long, &options).unwrap();
            let (trial, window) = read_footprint(&path, Some(stance), 0)
                .unwrap()
                .expect("a long bundle");
            let held = trial.pressure[0].frame_count();
            assert!(held < 200, "{held} frames read of 2000");
            let part = prepare_window(&trial, &options, &window).unwrap();
            assert_eq!(part.stances(), whole.stances());
            assert_eq!(part.footprints().len(), 2);
            assert_eq!(
                (part.stance_index(), part.first_frame(), part.side()),
                (whole.stance_index(), whole.first_frame(), whole.side())
            );
            assert_eq!(
                part.measured().frames_pa,
                whole.measured().frames_pa,
                "stance {stance}"
            );
            assert_eq!(part.instants(), whole.instants());
        }
        // Past the footprints: the ordinary path reads the file and reports the index.
        assert!(read_footprint(&path, Some(2), 0).unwrap().is_none());
        std::fs::remove_file(&path).unwrap();
    }
}
