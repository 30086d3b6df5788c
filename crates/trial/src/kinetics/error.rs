//! Typed errors of the force-plate and marker importers. Each message names the file (the name hint the caller
//! passed), the line, byte offset or C3D parameter where the problem is, and says how to fix the input.

use thiserror::Error;

/// Anything that stops an OpenSim `.mot`/`.sto`/`.trc`, ExternalLoads `.xml` or C3D file from being imported.
///
/// Line numbers are 1-based, as an editor shows them; byte offsets are 0-based.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum KineticsError {
    /// A text line that cannot be read.
    #[error("{file}, line {line}: {detail}", detail = crate::error::message_text(.detail))]
    BadLine {
        /// File name hint.
        file: String,
        /// Line (1-based).
        line: usize,
        /// What was wrong and what was expected.
        detail: String,
    },
    /// A header key or section the format needs is absent.
    #[error("{file}: {what} is missing; {hint}", what = crate::error::message_text(.what), hint = crate::error::message_text(.hint))]
    Missing {
        /// File name hint.
        file: String,
        /// What is missing (a header key, a column, a parameter).
        what: String,
        /// How to supply it.
        hint: String,
    },
    /// A length or force/moment unit this importer does not know.
    #[error("{file}: {location} gives unknown {quantity} unit `{units}`; accepted: {accepted}", location = crate::error::message_text(.location), units = crate::error::quoted(.units))]
    UnknownUnits {
        /// File name hint.
        file: String,
        /// Where the unit was written (a line or a C3D parameter).
        location: String,
        /// "length", "force" or "moment".
        quantity: &'static str,
        /// The unit as written.
        units: String,
        /// Accepted spellings.
        accepted: &'static str,
    },
    /// The file ends before the data its header announced.
    #[error("{file}: truncated: {detail}; the file looks cut short, export or copy it again", detail = crate::error::message_text(.detail))]
    Truncated {
        /// File name hint.
        file: String,
        /// What was missing.
        detail: String,
    },
    /// A C3D header word or parameter whose value cannot be used.
    #[error("{file}: C3D {location}: {detail}", location = crate::error::message_text(.location), detail = crate::error::message_text(.detail))]
    BadC3d {
        /// File name hint.
        file: String,
        /// `header word 3`, `parameter POINT:SCALE`, `byte 1024`, ...
        location: String,
        /// What was wrong and what is accepted.
        detail: String,
    },
    /// Malformed XML.
    #[error("{file}: XML error at byte {position}: {detail}", detail = crate::error::message_text(.detail))]
    BadXml {
        /// File name hint.
        file: String,
        /// Byte offset (0-based).
        position: u64,
        /// The parser's message.
        detail: String,
    },
    /// Samples that are not uniformly spaced in time.
    #[error("{file}: sample {sample} (time {time_s} s): {detail}; samples must be uniformly spaced with none missing", detail = crate::error::message_text(.detail))]
    NotUniform {
        /// File name hint.
        file: String,
        /// Sample (1-based).
        sample: usize,
        /// Its time (s).
        time_s: f64,
        /// What was wrong.
        detail: String,
    },
    /// A header asks for more values than the importer allows (an allocation bound).
    #[error("{file}: {what} claims {claimed} values, more than the limit of {limit}; the header is probably corrupt", what = crate::error::message_text(.what))]
    TooLarge {
        /// File name hint.
        file: String,
        /// What was counted.
        what: String,
        /// The count the header implies.
        claimed: u64,
        /// The bound.
        limit: u64,
    },
    /// A valid file using a feature this importer does not implement.
    #[error("{file}: {detail}", detail = crate::error::message_text(.detail))]
    Unsupported {
        /// File name hint.
        file: String,
        /// What is not supported and what to do instead.
        detail: String,
    },
}
