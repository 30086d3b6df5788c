//! Typed errors of trial import, validation and bundling. Each message names the file, the line or frame where
//! that helps, and says how to fix the input.

use thiserror::Error;

use crate::pressure::PRESSURE_FORMATS;

/// Most characters of a file's text quoted in an error message
/// ([`stancelab_core::text::quote`]).
pub const QUOTE_CHARS: usize = 80;

/// Anything that stops a trial from being imported, checked, bundled or unbundled.
///
/// `file` is the name hint the caller passed (a file name, or a description such as "upload").
/// Line numbers are 1-based, as an editor shows them; frame numbers are 1-based in messages, 0-based in APIs.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TrialError {
    /// Neither the name nor the first bytes say which format this is.
    #[error("{file}: cannot tell the pressure format from the name or the first bytes; supported are {PRESSURE_FORMATS} (or set ImportOptions::format)")]
    UnknownFormat {
        /// File name hint.
        file: String,
    },
    /// The file ends before the data it announced.
    #[error("{file}: truncated at line {line}: {detail}; the file looks cut short, export or copy it again", detail = crate::error::message_text(.detail))]
    Truncated {
        /// File name hint.
        file: String,
        /// Last line read (1-based); 0 for binary files.
        line: usize,
        /// What was missing.
        detail: String,
    },
    /// A header key the format needs is absent.
    #[error("{file}: header key `{key}` is missing; {hint}", key = crate::error::quoted(.key), hint = crate::error::message_text(.hint))]
    MissingHeaderKey {
        /// File name hint.
        file: String,
        /// The key, as spelled in the format.
        key: String,
        /// How to supply it.
        hint: String,
    },
    /// A header value that cannot be used.
    #[error("{file}, line {line}: header `{key}` has value `{value}`: {reason}", key = quoted(.key), value = quoted(.value), reason = crate::error::message_text(.reason))]
    BadHeaderValue {
        /// File name hint.
        file: String,
        /// Line (1-based).
        line: usize,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Why it was rejected and what is accepted.
        reason: String,
    },
    /// A pressure or length unit this crate does not know.
    #[error("{file}, line {line}: unknown {quantity} unit `{units}`; accepted: {accepted}", units = crate::error::quoted(.units))]
    UnknownUnits {
        /// File name hint (or "options").
        file: String,
        /// Line (1-based), 0 when the unit came from options.
        line: usize,
        /// "pressure", "length" or "area".
        quantity: &'static str,
        /// The unit as written.
        units: String,
        /// The accepted spellings.
        accepted: &'static str,
    },
    /// A frame whose number of cells does not match the grid.
    #[error(
        "{file}, line {line}: frame {frame} has {got} cells, expected {rows} x {cols} = {expected}"
    )]
    FrameCellCount {
        /// File name hint.
        file: String,
        /// Line (1-based) where the frame ended or the bad row is.
        line: usize,
        /// Frame number (1-based).
        frame: usize,
        /// Cells found.
        got: usize,
        /// Grid rows.
        rows: usize,
        /// Grid columns.
        cols: usize,
        /// rows x cols.
        expected: usize,
    },
    /// A cell that is not a number (nor a mask marker where the format has one).
    #[error("{file}, line {line}, frame {frame}, cell {cell}: `{text}` is not a number{hint}", text = crate::error::quoted(.text), hint = crate::error::message_text(.hint))]
    BadNumber {
        /// File name hint.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Frame number (1-based), 0 outside frames.
        frame: usize,
        /// Cell or column (0-based).
        cell: usize,
        /// The text found.
        text: String,
        /// Extra advice, starting with "; " or empty.
        hint: &'static str,
    },
    /// A cell whose number is beyond the largest pressure a recording stores (f32, about 3.4e38 Pa).
    #[error("{file}, line {line}, frame {frame}, cell {cell}: `{text}` is beyond the largest pressure a recording stores (3.4e38 Pa); the number is corrupt, export the file again", text = crate::error::quoted(.text))]
    PressureOutOfRange {
        /// File name hint.
        file: String,
        /// Line (1-based), 0 in a binary file.
        line: usize,
        /// Frame number (1-based).
        frame: usize,
        /// Grid cell (0-based), or pedar sensor number (1-based).
        cell: usize,
        /// The number as the file gives it.
        text: String,
    },
    /// A cell masked in one frame and measured in another (the mask must be the same in every frame).
    #[error("{file}, line {line}: cell {cell} of frame {frame} is {now} but it was {before} in frame 1; a masked cell (outside the insole outline) must be masked in every frame")]
    MaskChanged {
        /// File name hint.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Frame number (1-based).
        frame: usize,
        /// Cell index, row-major (0-based).
        cell: usize,
        /// "masked" or "measured".
        now: &'static str,
        /// The opposite.
        before: &'static str,
    },
    /// Frames that are not evenly spaced in time, or frame numbers that jump.
    #[error("{file}, line {line}: {detail}; frames must be evenly spaced at the sampling rate with none missing", detail = crate::error::message_text(.detail))]
    BadTiming {
        /// File name hint.
        file: String,
        /// Line (1-based).
        line: usize,
        /// What was wrong.
        detail: String,
    },
    /// More data than the importer will allocate.
    #[error("{file}: {frames} frames x {cells} cells exceeds the limit of {limit} values ({detail}); split the recording or raise ImportOptions::max_values", detail = crate::error::message_text(.detail))]
    TooLarge {
        /// File name hint.
        file: String,
        /// Frames claimed or found.
        frames: u64,
        /// Cells per frame.
        cells: u64,
        /// The limit on frames x cells.
        limit: u64,
        /// Where the numbers came from.
        detail: String,
    },
    /// A value the caller must supply (the format does not carry it).
    #[error("{file}: {what} is needed to import {format} files and the file does not carry it; set {option}", what = crate::error::message_text(.what))]
    MissingOption {
        /// File name hint.
        file: String,
        /// What is missing (e.g. "the cell pitch").
        what: &'static str,
        /// The format.
        format: &'static str,
        /// The option to set.
        option: &'static str,
    },
    /// A structurally invalid file of a binary format (NumPy header, bundle header).
    #[error("{file}: {detail}", detail = crate::error::message_text(.detail))]
    Malformed {
        /// File name hint.
        file: String,
        /// What was wrong and how to fix it.
        detail: String,
    },
    /// A NumPy dtype that has no pressure meaning here.
    #[error("{file}: NumPy dtype `{descr}` is not supported; save pressure as float32/float64 or (u)int8/16/32/64, e.g. `a.astype(np.float32)`", descr = crate::error::quoted(.descr))]
    UnsupportedDtype {
        /// File name hint.
        file: String,
        /// The dtype descriptor from the header.
        descr: String,
    },
    /// A bundle written by a newer, incompatible format version.
    #[error("{file}: bundle format version {found_major}.{found_minor} is newer than this reader ({supported_major}.x); update stancelab to read it")]
    NewerBundleVersion {
        /// File name hint.
        file: String,
        /// Major version in the file.
        found_major: u32,
        /// Minor version in the file.
        found_minor: u32,
        /// The newest major version this reader understands.
        supported_major: u32,
    },
    /// A model value that cannot be stored or used (a NaN body mass, frames of the wrong length, ...).
    #[error("invalid {what}: {detail}", what = crate::error::message_text(.what), detail = crate::error::message_text(.detail))]
    Invalid {
        /// Which part of the trial.
        what: String,
        /// What was wrong and how to fix it.
        detail: String,
    },
    /// A per-frame query outside the recording.
    #[error("frame {frame} is out of range: the recording has {frames} frames (0-based indices 0..{frames})")]
    FrameOutOfRange {
        /// The requested 0-based frame.
        frame: usize,
        /// Frames in the recording.
        frames: usize,
    },
    /// Forces or centroids asked of a sensor list with unknown positions or areas.
    #[error("the sensor positions and areas are unknown (a pedar sensor list imported without a map); import with ImportOptions::pedar_map set to a PedarSensorMap to get forces, centroids and regional analysis")]
    NoSensorGeometry,
}

impl TrialError {
    /// Shorthand for [`TrialError::Malformed`].
    pub(crate) fn malformed(file: &str, detail: impl Into<String>) -> Self {
        Self::Malformed {
            file: file.to_owned(),
            detail: detail.into(),
        }
    }

    /// Shorthand for [`TrialError::Truncated`].
    pub(crate) fn truncated(file: &str, line: usize, detail: impl Into<String>) -> Self {
        Self::Truncated {
            file: file.to_owned(),
            line,
            detail: detail.into(),
        }
    }

    /// Shorthand for [`TrialError::Invalid`].
    pub(crate) fn invalid(what: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::Invalid {
            what: what.into(),
            detail: detail.into(),
        }
    }
}

/// `text` from a file, escaped and cut to [`QUOTE_CHARS`] for a message.
pub(crate) fn quoted(text: &str) -> String {
    stancelab_core::text::quote(text, QUOTE_CHARS)
}

/// The most characters of a composed part of a message (a detail, a reason) before it is cut.
pub const MESSAGE_PART_CHARS: usize = 600;

/// A composed part of a message, which may carry text from a file: on one printable line and
/// cut to [`MESSAGE_PART_CHARS`].
pub(crate) fn message_text(text: &str) -> String {
    stancelab_core::text::quote(text, MESSAGE_PART_CHARS)
}
