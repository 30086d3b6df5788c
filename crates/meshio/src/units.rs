//! Length units of a mesh file: given, declared by the file, or detected from its size.
//!
//! Mesh files carry no standard unit field: OpenSim's bones are in metres, most CAD and scanner
//! exports in millimetres. A mesh read in the wrong unit is 1000 times too big or too small, which
//! a contact simulation would happily run, so the unit is checked against the size of what this
//! project meshes (feet, shoes and bones: 0.01-0.5 m across).

use crate::error::{MeshIoErrorKind, UnitAlternative};

/// Which unit the caller wants the file read in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Units {
    /// Numbers in the file are metres.
    Metres,
    /// Numbers in the file are millimetres.
    Millimetres,
    /// Use the unit the file declares, else decide from the bounding-box size.
    #[default]
    Auto,
}

/// A length unit a file's numbers are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LengthUnit {
    /// Metres (scale 1).
    Metres,
    /// Millimetres (scale 1e-3).
    Millimetres,
}

impl LengthUnit {
    /// Metres per file unit.
    #[must_use]
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Self::Metres => 1.0,
            Self::Millimetres => 1e-3,
        }
    }

    /// Name for messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Metres => "metres",
            Self::Millimetres => "millimetres",
        }
    }

    /// The unit's symbol: "m" or "mm".
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Metres => "m",
            Self::Millimetres => "mm",
        }
    }
}

/// How the unit of an imported mesh was decided.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UnitsDecision {
    /// The caller gave it.
    Given,
    /// The file declares it in a comment (e.g. `# units: mm`).
    Declared,
    /// [`Units::Auto`] and the file says nothing: decided from the largest bounding-box side.
    FromExtent {
        /// Largest bounding-box side in file units.
        extent: f64,
    },
}

/// Extent (largest bounding-box side) range, in file units, that [`Units::Auto`] reads as metres.
pub const AUTO_METRES: (f64, f64) = (0.01, 0.5);
/// Extent range, in file units, that [`Units::Auto`] reads as millimetres.
pub const AUTO_MILLIMETRES: (f64, f64) = (10.0, 500.0);
/// Extent range, m, accepted when the unit is given or declared. Wider than the auto ranges so a
/// toe cap or a force-plate mesh passes, narrow enough to catch the factor 1000 of a unit mix-up.
pub const PLAUSIBLE_EXTENT_M: (f64, f64) = (1e-3, 3.0);

fn within(x: f64, (lo, hi): (f64, f64)) -> bool {
    (lo..=hi).contains(&x)
}

/// Decides the unit of a mesh whose largest bounding-box side is `extent` file units.
///
/// Precedence: the caller's explicit unit, then the file's declaration, then the extent.
///
/// # Errors
/// [`MeshIoErrorKind::UnitsUndetermined`] when auto detection cannot decide;
/// [`MeshIoErrorKind::UnitsImplausible`] when a given or declared unit makes the mesh smaller
/// than 1 mm or larger than 3 m, with the other unit when that one fits.
pub fn decide(
    requested: Units,
    declared: Option<LengthUnit>,
    extent: f64,
) -> Result<(LengthUnit, UnitsDecision), MeshIoErrorKind> {
    let (unit, decision, why) = match (requested, declared) {
        (Units::Metres, _) => (LengthUnit::Metres, UnitsDecision::Given, "as given"),
        (Units::Millimetres, _) => (LengthUnit::Millimetres, UnitsDecision::Given, "as given"),
        (Units::Auto, Some(unit)) => (unit, UnitsDecision::Declared, "as the file declares"),
        (Units::Auto, None) => {
            return if within(extent, AUTO_METRES) {
                Ok((LengthUnit::Metres, UnitsDecision::FromExtent { extent }))
            } else if within(extent, AUTO_MILLIMETRES) {
                Ok((
                    LengthUnit::Millimetres,
                    UnitsDecision::FromExtent { extent },
                ))
            } else {
                Err(MeshIoErrorKind::UnitsUndetermined { extent })
            };
        }
    };
    let extent_m = extent * unit.metres_per_unit();
    if within(extent_m, PLAUSIBLE_EXTENT_M) {
        return Ok((unit, decision));
    }
    let other = match unit {
        LengthUnit::Metres => LengthUnit::Millimetres,
        LengthUnit::Millimetres => LengthUnit::Metres,
    };
    let other_m = extent * other.metres_per_unit();
    let alternative = within(other_m, PLAUSIBLE_EXTENT_M).then_some(UnitAlternative {
        unit: other,
        extent_m: other_m,
    });
    Err(MeshIoErrorKind::UnitsImplausible {
        unit,
        why,
        extent_m,
        alternative,
    })
}

/// Reads a unit declaration from a comment such as `units: mm`, `Units = millimeters` or
/// `unit m`. Returns `None` when the comment declares no unit (or one this crate does not know).
#[must_use]
pub fn declared_in_comment(comment: &str) -> Option<LengthUnit> {
    let lower = comment.to_ascii_lowercase();
    let mut words = lower
        .split(|c: char| c.is_whitespace() || c == ':' || c == '=' || c == '"' || c == '\'')
        .filter(|w| !w.is_empty());
    while let Some(word) = words.next() {
        if word == "units" || word == "unit" {
            return match words.next()? {
                "m" | "metre" | "metres" | "meter" | "meters" => Some(LengthUnit::Metres),
                "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => {
                    Some(LengthUnit::Millimetres)
                }
                _ => None,
            };
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comment_declarations() {
        assert_eq!(
            declared_in_comment(" units: mm"),
            Some(LengthUnit::Millimetres)
        );
        assert_eq!(
            declared_in_comment("Units = Meters"),
            Some(LengthUnit::Metres)
        );
        assert_eq!(declared_in_comment("unit m"), Some(LengthUnit::Metres));
        assert_eq!(declared_in_comment("units: inch"), None);
        assert_eq!(declared_in_comment("exported by Blender"), None);
        assert_eq!(declared_in_comment("units"), None);
    }
}
