//! Typed errors of the mesh readers. Each message names the file, says what was wrong and which
//! setting or value would be right; front ends add their own control names.

use std::fmt;

use stancelab_core::MeshError;
use thiserror::Error;

use crate::units::LengthUnit;

/// A mesh file that could not be imported: which file and what was wrong with it.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("{file}: {kind}")]
pub struct MeshIoError {
    /// The file name as given (the name hint), or `<mesh>` when none was given.
    pub file: String,
    /// What was wrong.
    pub kind: MeshIoErrorKind,
}

/// The element of the source file a triangle came from, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceElement {
    /// STL facet, counted from 0 in file order.
    Facet(usize),
    /// OBJ face, by its 1-based line number.
    FaceOnLine(usize),
    /// VTK polygon or triangle strip, counted from 0 over all pieces in file order, polygons
    /// before strips within a piece (`Verts` and `Lines` are not counted).
    Cell(usize),
}

impl fmt::Display for SourceElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Facet(i) => write!(f, "STL facet {i} (counted from 0)"),
            Self::FaceOnLine(line) => write!(f, "the OBJ face on line {line}"),
            Self::Cell(i) => write!(f, "VTK cell {i} (counted from 0)"),
        }
    }
}

/// The unit that would make an implausibly sized mesh plausible, and the size it would then
/// have.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitAlternative {
    /// The mesh's units, probably.
    pub unit: LengthUnit,
    /// Largest bounding-box side in metres when read in [`UnitAlternative::unit`].
    pub extent_m: f64,
}

impl fmt::Display for UnitAlternative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the mesh's units are probably {} ({}; it would then be {} m across)",
            self.unit.name(),
            self.unit.symbol(),
            self.extent_m
        )
    }
}

/// What was wrong with a mesh file.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MeshIoErrorKind {
    /// Neither the name nor the content says which format this is.
    #[error("cannot tell the mesh format from the name or the content; give an .stl (binary or ASCII), .obj, .vtp or legacy .vtk file")]
    UnknownFormat,
    /// No bytes at all.
    #[error("the file is empty")]
    EmptyFile,
    /// A text format with a line that does not fit the grammar.
    #[error("line {line}: {message}", message = crate::error::message_text(.message))]
    Syntax {
        /// 1-based line number.
        line: usize,
        /// What was found and what was expected.
        message: String,
    },
    /// A token that should be a number and is not.
    #[error("line {line}: {token:?} is not a number ({what})", what = crate::error::message_text(.what))]
    BadNumber {
        /// 1-based line number.
        line: usize,
        /// The token as read (cut to 40 characters).
        token: String,
        /// What the number was meant to be.
        what: &'static str,
    },
    /// A binary STL whose length does not match its triangle count.
    #[error("binary STL header says {facets} facets, which needs {expected_bytes} bytes, but the file has {actual_bytes}; the file is truncated or not a binary STL")]
    StlLength {
        /// Facet count from the header.
        facets: u64,
        /// 84 + 50 x facets.
        expected_bytes: u64,
        /// Bytes actually given.
        actual_bytes: u64,
    },
    /// A face or cell refers to a vertex that does not exist.
    #[error("{element} refers to vertex {index} but the file has {vertices} vertices")]
    VertexIndex {
        /// The offending face or cell.
        element: SourceElement,
        /// The index as written (OBJ: 1-based or negative; VTK: 0-based).
        index: i64,
        /// Number of vertices read.
        vertices: usize,
    },
    /// A face with fewer than three corners.
    #[error("{element} has {corners} corners; a face needs at least 3")]
    TooFewCorners {
        /// The offending face or cell.
        element: SourceElement,
        /// Its corner count.
        corners: usize,
    },
    /// A VTK structure problem: a missing or inconsistent array or attribute.
    #[error("VTK: {}", message_text(.0))]
    Vtk(String),
    /// A feature of the format this reader does not support.
    #[error("unsupported: {}", message_text(.0))]
    Unsupported(String),
    /// The XML of a `.vtp` file is malformed.
    #[error("XML error at byte {position}: {message}", message = crate::error::message_text(.message))]
    Xml {
        /// Byte offset where the parser stopped.
        position: u64,
        /// The XML parser's message.
        message: String,
    },
    /// A size beyond what this importer accepts (protects against hostile headers).
    #[error("{what} is {count}, more than the limit of {limit}; split the mesh or decimate it", what = crate::error::message_text(.what))]
    TooLarge {
        /// What was counted.
        what: &'static str,
        /// The count found or claimed.
        count: u64,
        /// The limit.
        limit: u64,
    },
    /// Automatic unit detection could not decide.
    #[error("cannot tell the length unit: the mesh is {extent} file units across, which fits neither a foot or bone in metres ({m_lo}-{m_hi}) nor in millimetres ({mm_lo}-{mm_hi}); give the mesh's units (metres or millimetres)", m_lo = crate::units::AUTO_METRES.0, m_hi = crate::units::AUTO_METRES.1, mm_lo = crate::units::AUTO_MILLIMETRES.0, mm_hi = crate::units::AUTO_MILLIMETRES.1)]
    UnitsUndetermined {
        /// Largest bounding-box side in file units.
        extent: f64,
    },
    /// The unit given (or declared in the file) makes the mesh implausibly large or small.
    #[error("read as {unit} ({why}) the mesh is {extent_m} m across, outside the plausible {lo_m}-{hi_m} m for a foot or bone; {}", alternative.map_or_else(|| "neither metres nor millimetres gives a plausible size; check the file".to_owned(), |a| a.to_string()), unit = unit.name(), lo_m = crate::units::PLAUSIBLE_EXTENT_M.0, hi_m = crate::units::PLAUSIBLE_EXTENT_M.1, why = crate::error::message_text(.why))]
    UnitsImplausible {
        /// The unit used.
        unit: LengthUnit,
        /// Why that unit was used ("as given", "as the file declares").
        why: &'static str,
        /// Largest bounding-box side in metres under that unit.
        extent_m: f64,
        /// The other unit when it gives a plausible size; `None` when neither does.
        alternative: Option<UnitAlternative>,
    },
    /// A zero-area triangle, with the element it came from.
    #[error("triangle {triangle} (from {element}) is degenerate (area {area_m2:e} m2); remove it from the file or drop degenerate triangles on import")]
    Degenerate {
        /// Triangle index after triangulation.
        triangle: usize,
        /// The element of the file it came from.
        element: SourceElement,
        /// Its area, m2.
        area_m2: f64,
    },
    /// The mesh failed [`stancelab_core::geometry::TriMesh::validate`].
    #[error("{source}{}", element.map(|e| format!(" (triangle from {e})")).unwrap_or_default())]
    Invalid {
        /// The core's verdict.
        source: MeshError,
        /// The file element the offending triangle came from, when the error names a triangle.
        element: Option<SourceElement>,
    },
}

impl MeshIoErrorKind {
    /// Attaches the file name.
    pub(crate) fn in_file(self, file: &str) -> MeshIoError {
        MeshIoError {
            file: file.to_owned(),
            kind: self,
        }
    }
}

/// Cuts a token for an error message so hostile input cannot make huge messages.
pub(crate) fn cut(token: &str) -> String {
    token.chars().take(40).collect()
}

/// The most characters of a composed part of a message (a reader's detail, an XML error)
/// before it is cut.
pub const MESSAGE_PART_CHARS: usize = 600;

/// A composed part of a message, which may carry text from the file: on one printable line and
/// cut to [`MESSAGE_PART_CHARS`].
pub(crate) fn message_text(text: &str) -> String {
    stancelab_core::text::quote(text, MESSAGE_PART_CHARS)
}
