//! Recordings built from synthetic stances: one stance inside a long recording of unloaded
//! frames ([`lengthen_recording`]), and several footprints on one larger plate, offset in space
//! and time, as a walkway plate records left and right steps ([`walkway`]).

use stancelab_trial::{MeasuredPressure, Side, Trial};

use crate::error::{parameter, SynthError};
use crate::{synthesize_hidden, HiddenEffects, TruthModel};

/// Most values (frames x cells) a built recording may hold: 2^31 f32, 8 GiB.
const MAX_BUILT_VALUES: usize = 1 << 31;

fn first_pressure(trial: &Trial) -> Result<&MeasuredPressure, SynthError> {
    trial
        .pressure
        .first()
        .ok_or_else(|| parameter("pressure", 0.0, "a trial with a pressure recording"))
}

/// `trial` with its first pressure recording lengthened to `frames` frames: its frames start
/// at frame `before`, every other frame is unloaded (0 Pa). The recording starts `before /
/// rate_hz` earlier, so its frames keep their times and the force plate, markers and events
/// still match them.
///
/// # Errors
/// [`SynthError::Parameter`] when the trial has no pressure, when `before` plus its frames
/// exceed `frames`, or when the recording would hold more than 2^31 values.
pub fn lengthen_recording(
    trial: &Trial,
    before: usize,
    frames: usize,
) -> Result<Trial, SynthError> {
    let rec = first_pressure(trial)?;
    let cells = rec.cells();
    if before + rec.frame_count() > frames {
        return Err(parameter(
            "frames",
            frames as f64,
            "at least the frames before the stance plus the stance's frames",
        ));
    }
    if frames.saturating_mul(cells) > MAX_BUILT_VALUES {
        return Err(parameter(
            "frames",
            frames as f64,
            "frames x cells at most 2^31: fewer frames",
        ));
    }
    let mut frames_pa = vec![0.0_f32; frames * cells];
    frames_pa[before * cells..before * cells + rec.frames_pa.len()].copy_from_slice(&rec.frames_pa);
    let mut out = trial.clone();
    let long = &mut out.pressure[0];
    long.start_time_s = rec.start_time_s - before as f64 / rec.rate_hz;
    long.frames_pa = frames_pa;
    out.validate()?;
    Ok(out)
}

/// One footprint of a [`walkway`]: a trial's first pressure recording placed at `row`, `col`
/// (its cell (0, 0) on that cell of the plate) and starting at plate frame `frame`.
#[derive(Clone, Copy, Debug)]
pub struct WalkwayStep<'a> {
    /// The trial whose first pressure recording is the step.
    pub trial: &'a Trial,
    /// Plate row of the recording's row 0.
    pub row: usize,
    /// Plate column of the recording's column 0.
    pub col: usize,
    /// Plate frame of the recording's frame 0.
    pub frame: usize,
}

/// Several steps on one plate, the pressures of overlapping cells and frames added: the grid
/// is just large enough for every step, the pitch, rate and placement are the first step's.
/// The plate records pressure only: no force plate, markers or events, and neither the
/// subject nor the recording says which foot (nor the foot's size, since each footprint is its
/// own); the first step's subject id, group and mass are kept.
///
/// # Errors
/// [`SynthError::Parameter`] without steps, for steps with another pitch or rate than the
/// first, or for a plate of more than 2^31 values.
pub fn walkway(steps: &[WalkwayStep<'_>]) -> Result<Trial, SynthError> {
    let first = steps
        .first()
        .ok_or_else(|| parameter("steps", 0.0, "at least one step"))?;
    let base = first_pressure(first.trial)?;
    let (mut rows, mut cols, mut frames) = (0, 0, 0);
    for step in steps {
        let rec = first_pressure(step.trial)?;
        if rec.layout != base.layout || rec.rate_hz != base.rate_hz {
            return Err(parameter(
                "steps",
                rec.rate_hz,
                "steps of one sensor: the first step's pitch and rate",
            ));
        }
        rows = rows.max(step.row + rec.rows);
        cols = cols.max(step.col + rec.cols);
        frames = frames.max(step.frame + rec.frame_count());
    }
    let cells = rows * cols;
    if frames.saturating_mul(cells) > MAX_BUILT_VALUES {
        return Err(parameter(
            "steps",
            frames as f64,
            "frames x cells at most 2^31: fewer or closer steps",
        ));
    }
    let mut frames_pa = vec![0.0_f32; frames * cells];
    let mut mask = vec![false; cells];
    for step in steps {
        let rec = first_pressure(step.trial)?;
        for r in 0..rec.rows {
            for c in 0..rec.cols {
                mask[(step.row + r) * cols + step.col + c] |= rec.mask[r * rec.cols + c];
            }
        }
        for (f, frame) in rec.frames_pa.chunks_exact(rec.cells()).enumerate() {
            for (r, line) in frame.chunks_exact(rec.cols).enumerate() {
                let at = ((step.frame + f) * rows + step.row + r) * cols + step.col;
                for (dst, &p) in frames_pa[at..at + rec.cols].iter_mut().zip(line) {
                    *dst += p;
                }
            }
        }
    }
    let mut trial = first.trial.clone();
    trial.force_plates.clear();
    trial.markers = None;
    trial.events.clear();
    if let Some(subject) = &mut trial.subject {
        subject.side = None;
        subject.foot_length_m = None;
        subject.foot_width_m = None;
    }
    trial.pressure = vec![MeasuredPressure {
        rows,
        cols,
        frames_pa,
        mask,
        foot: None,
        ..base.clone()
    }];
    trial.validate()?;
    Ok(trial)
}

/// The left foot's offset across the plate from the right's in [`two_step_walkway`], m.
pub const WALKWAY_STEP_WIDTH_M: f64 = 0.18;
/// The left foot's offset along the plate from the right's in [`two_step_walkway`], m.
pub const WALKWAY_STEP_LENGTH_M: f64 = 0.3;
/// When the left foot lands in [`two_step_walkway`], fraction of the right foot's frames.
pub const WALKWAY_LANDING_FRACTION: f64 = 0.6;

/// A walkway plate with two footprints: `model`'s foot as the right foot (noise seed `seed`)
/// and its mirror as the left (seed `seed + 1`), the left [`WALKWAY_STEP_WIDTH_M`] to the
/// left and [`WALKWAY_STEP_LENGTH_M`] ahead, landing at [`WALKWAY_LANDING_FRACTION`] of the
/// right foot's frames (double support: both feet on the plate in those frames). As
/// [`walkway`], nothing says which foot is which. Returns the trial and the right foot's
/// truth.
///
/// # Errors
/// The synthesis's errors; [`walkway`]'s.
pub fn two_step_walkway(
    model: &TruthModel,
    hidden: &HiddenEffects,
    seed: u64,
) -> Result<(Trial, crate::Truth), SynthError> {
    let mut right_model = model.clone();
    right_model.foot.side = Side::Right;
    let right = synthesize_hidden(&right_model, hidden, seed)?;
    let mut left_model = model.clone();
    left_model.foot.side = Side::Left;
    let left = synthesize_hidden(&left_model, hidden, seed.wrapping_add(1))?.trial;
    let rec = first_pressure(&right.trial)?;
    let (row_pitch_m, col_pitch_m, _) = rec
        .layout
        .grid_m()
        .ok_or_else(|| parameter("sensor", 0.0, "a regular grid"))?;
    let steps = [
        WalkwayStep {
            trial: &right.trial,
            row: 0,
            col: 0,
            frame: 0,
        },
        WalkwayStep {
            trial: &left,
            row: (WALKWAY_STEP_WIDTH_M / row_pitch_m).round() as usize,
            col: (WALKWAY_STEP_LENGTH_M / col_pitch_m).round() as usize,
            frame: (rec.frame_count() as f64 * WALKWAY_LANDING_FRACTION).round() as usize,
        },
    ];
    Ok((walkway(&steps)?, right.truth))
}
