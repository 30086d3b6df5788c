//! Shared helpers of the text importers: numbered lines, number-with-unit values, allocation bounds.

use std::borrow::Cow;

use crate::error::TrialError;

/// The bytes as text; invalid UTF-8 (a stray Latin-1 byte in a comment) becomes U+FFFD rather than an error,
/// since numbers and keys are ASCII.
pub(crate) fn text_of(bytes: &[u8]) -> Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}

/// Lines numbered from 1, without their `\n` or `\r\n` terminator.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n')
        .enumerate()
        .map(|(index, line)| (index + 1, line.strip_suffix('\r').unwrap_or(line)))
}

/// Splits `"5.08 mm"` into `(5.08, "mm")`; the unit may be empty. `None` when the number does not parse.
pub(crate) fn number_and_unit(value: &str) -> Option<(f64, &str)> {
    let value = value.trim();
    let (number, unit) = value.split_once(char::is_whitespace).unwrap_or((value, ""));
    Some((number.parse::<f64>().ok()?, unit.trim()))
}

/// Refuses a recording of `frames x cells` values above `limit`, before anything is allocated.
pub(crate) fn check_size(
    file: &str,
    frames: u64,
    cells: u64,
    limit: u64,
    detail: &str,
) -> Result<(), TrialError> {
    match frames.checked_mul(cells) {
        Some(values) if values <= limit => Ok(()),
        _ => Err(TrialError::TooLarge {
            file: file.to_owned(),
            frames,
            cells,
            limit,
            detail: detail.to_owned(),
        }),
    }
}

/// A capacity to reserve for `claimed` values read from `text_len` bytes of text: never more than the text can
/// hold (each value takes at least two bytes, a digit and a separator), so a lying header cannot force a large
/// allocation.
pub(crate) fn reserve_bound(claimed: u64, text_len: usize) -> usize {
    usize::try_from(claimed)
        .unwrap_or(usize::MAX)
        .min(text_len / 2 + 1)
}

/// Refuses a header whose grid (`cells` per frame, named `cells_what`) or announced frames
/// (`claimed`, named `claimed_what`) exceed `limit` values, before anything is allocated.
pub(crate) fn check_header_size(
    file: &str,
    cells: usize,
    claimed: Option<u64>,
    limit: u64,
    cells_what: &str,
    claimed_what: &str,
) -> Result<(), TrialError> {
    check_size(file, 1, cells as u64, limit, cells_what)?;
    match claimed {
        Some(frames) => check_size(file, frames, cells as u64, limit, claimed_what),
        None => Ok(()),
    }
}

/// A text header as `key -> (line, value)`, with the errors that name the file, line and key.
pub(crate) struct HeaderMap<'a> {
    /// The file name hint.
    pub file: &'a str,
    /// Each key's line (1-based) and value, as written.
    pub entries: std::collections::BTreeMap<String, (usize, String)>,
}

impl<'a> HeaderMap<'a> {
    /// An empty header of `file`.
    pub fn new(file: &'a str) -> Self {
        Self {
            file,
            entries: std::collections::BTreeMap::new(),
        }
    }

    /// The line and value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<(usize, &str)> {
        self.entries
            .get(key)
            .map(|(line, value)| (*line, value.as_str()))
    }

    /// The line and value of `key`, or [`TrialError::MissingHeaderKey`] with `hint`.
    pub fn require(&self, key: &str, hint: &str) -> Result<(usize, &str), TrialError> {
        self.get(key).ok_or_else(|| TrialError::MissingHeaderKey {
            file: self.file.to_owned(),
            key: key.to_owned(),
            hint: hint.to_owned(),
        })
    }

    /// [`TrialError::BadHeaderValue`] for `key` = `value` on `line`.
    pub fn bad(&self, line: usize, key: &str, value: &str, reason: &str) -> TrialError {
        TrialError::BadHeaderValue {
            file: self.file.to_owned(),
            line,
            key: key.to_owned(),
            value: value.to_owned(),
            reason: reason.to_owned(),
        }
    }

    /// Copies every entry into `provenance`'s metadata.
    pub fn record_in(&self, provenance: &mut crate::model::Provenance) {
        for (key, (_, value)) in &self.entries {
            provenance.metadata.insert(key.clone(), value.clone());
        }
    }
}

/// Why a frame's time was refused by [`FrameClock::tick`].
pub(crate) enum ClockError {
    /// The time is not a finite number.
    NotANumber,
    /// The time is more than half a period from where the rate puts the frame.
    Off {
        /// The frame's time, s.
        time_s: f64,
        /// Where it should be, s.
        expected_s: f64,
    },
}

/// The times of evenly spaced frames: the first frame's time, then one period per frame, each
/// within half a period.
pub(crate) struct FrameClock {
    /// The first frame's time, s (0 before any frame).
    pub start_time_s: f64,
    /// Seconds per frame.
    pub period_s: f64,
}

impl FrameClock {
    /// A clock of `period_s` seconds per frame.
    pub fn new(period_s: f64) -> Self {
        Self {
            start_time_s: 0.0,
            period_s,
        }
    }

    /// Reads frame `index`'s (0-based) time from `text`; the first frame's sets the start.
    pub fn tick(&mut self, index: usize, text: &str) -> Result<f64, ClockError> {
        let time_s = text
            .parse::<f64>()
            .ok()
            .filter(|time| time.is_finite())
            .ok_or(ClockError::NotANumber)?;
        if index == 0 {
            self.start_time_s = time_s;
        }
        let expected_s = self.start_time_s + index as f64 * self.period_s;
        if (time_s - expected_s).abs() > 0.5 * self.period_s {
            return Err(ClockError::Off { time_s, expected_s });
        }
        Ok(time_s)
    }
}
