//! The layout every frame series here shares: `rows x cols` cells per frame, frames one after
//! another in one row-major buffer, sampled uniformly from a start time.

/// Cells per frame, `rows x cols` (saturating).
#[must_use]
pub fn cells_per_frame(rows: usize, cols: usize) -> usize {
    rows.saturating_mul(cols)
}

/// Whole frames of `cells` values in a buffer of `len` values (0 when `cells` is 0).
#[must_use]
pub fn frame_count(len: usize, cells: usize) -> usize {
    len.checked_div(cells).unwrap_or(0)
}

/// Frame `frame` (0-based) of a buffer of frames of `cells` values; `None` past the end.
#[must_use]
pub fn frame_slice<T>(values: &[T], cells: usize, frame: usize) -> Option<&[T]> {
    let start = frame.checked_mul(cells)?;
    values.get(start..start.checked_add(cells)?)
}

/// Time of frame `frame` (0-based), s, of frames sampled at `rate_hz` from `start_time_s`.
#[must_use]
pub fn frame_time_s(start_time_s: f64, rate_hz: f64, frame: usize) -> f64 {
    start_time_s + frame as f64 / rate_hz
}
