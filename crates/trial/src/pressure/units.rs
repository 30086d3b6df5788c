//! Pressure, length and area units found in pressure files, and their factors to SI.

use serde::{Deserialize, Serialize};

use crate::error::TrialError;

/// A pressure unit a file may use. Values are converted to Pa on import.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PressureUnit {
    /// Pascal.
    Pa,
    /// Kilopascal (F-Scan `KPa`, pedar `kPa`).
    KPa,
    /// Megapascal.
    MPa,
    /// Newton per square centimetre (emed `N/cm2`).
    NPerCm2,
    /// Pound-force per square inch (F-Scan `PSI`).
    Psi,
    /// Millimetre of mercury.
    MmHg,
    /// Kilogram-force per square centimetre (F-Scan `Kg/cm2`).
    KgfPerCm2,
    /// Bar.
    Bar,
}

/// Spellings [`PressureUnit::parse`] accepts (case-insensitive).
pub const PRESSURE_UNITS_ACCEPTED: &str = "Pa, kPa, MPa, N/cm2, PSI, mmHg, kg/cm2 (kgf/cm2), bar";

impl PressureUnit {
    /// Parses a unit as files write it, case-insensitively (`KPa`, `kPa`, `psi`, `N/cm^2`, ...); `None` if unknown.
    #[must_use]
    pub fn parse(text: &str) -> Option<Self> {
        let unit = text
            .trim()
            .to_ascii_lowercase()
            .replace(['^', ' '], "")
            .replace('²', "2");
        Some(match unit.as_str() {
            "pa" => Self::Pa,
            "kpa" => Self::KPa,
            "mpa" => Self::MPa,
            "n/cm2" | "ncm2" | "ncm-2" => Self::NPerCm2,
            "psi" | "lbf/in2" => Self::Psi,
            "mmhg" => Self::MmHg,
            "kg/cm2" | "kgf/cm2" => Self::KgfPerCm2,
            "bar" => Self::Bar,
            _ => return None,
        })
    }

    /// Parses `text`, or returns [`TrialError::UnknownUnits`] naming the file and line.
    pub(crate) fn parse_or_error(text: &str, file: &str, line: usize) -> Result<Self, TrialError> {
        Self::parse(text).ok_or_else(|| TrialError::UnknownUnits {
            file: file.to_owned(),
            line,
            quantity: "pressure",
            units: text.trim().to_owned(),
            accepted: PRESSURE_UNITS_ACCEPTED,
        })
    }

    /// Pa per unit (exact where the unit is defined exactly: psi from the international pound and inch,
    /// mmHg = 133.322387415 Pa, kgf = 9.80665 N).
    #[must_use]
    pub fn pa_per_unit(self) -> f64 {
        match self {
            Self::Pa => 1.0,
            Self::KPa => 1.0e3,
            Self::MPa => 1.0e6,
            Self::NPerCm2 => 1.0e4,
            Self::Psi => 6_894.757_293_168_361,
            Self::MmHg => 133.322_387_415,
            Self::KgfPerCm2 => 98_066.5,
            Self::Bar => 1.0e5,
        }
    }

    /// The canonical spelling (what [`PressureUnit::parse`] reads back).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Pa => "Pa",
            Self::KPa => "kPa",
            Self::MPa => "MPa",
            Self::NPerCm2 => "N/cm2",
            Self::Psi => "psi",
            Self::MmHg => "mmHg",
            Self::KgfPerCm2 => "kgf/cm2",
            Self::Bar => "bar",
        }
    }
}

/// A pressure in Pa as a recording stores it (f32), or `None` beyond f32's range (about
/// 3.4e38 Pa): no sensor reads near that, so such a number is corrupt.
pub(crate) fn stored_pa(pa: f64) -> Option<f32> {
    let stored = pa as f32;
    stored.is_finite().then_some(stored)
}

/// Spellings of length units accepted in headers.
pub(crate) const LENGTH_UNITS_ACCEPTED: &str = "mm, cm, m, in (e.g. `5.08 mm`)";
/// Spellings of area units accepted in headers.
pub(crate) const AREA_UNITS_ACCEPTED: &str = "mm2, cm2, m2, in2 (e.g. `25.8064 mm2`)";

/// m per length unit, for `mm`, `cm`, `m`, `in`/`inch`/`inches`.
pub(crate) fn metres_per(unit: &str) -> Option<f64> {
    Some(match unit.trim().to_ascii_lowercase().as_str() {
        "mm" => 1.0e-3,
        "cm" => 1.0e-2,
        "m" => 1.0,
        "in" | "inch" | "inches" => 0.0254,
        _ => return None,
    })
}

/// m2 per area unit, for `mm2`, `cm2`, `m2`, `in2` (also `mm^2`, `sq in`).
pub(crate) fn square_metres_per(unit: &str) -> Option<f64> {
    let unit = unit
        .trim()
        .to_ascii_lowercase()
        .replace(['^', ' '], "")
        .replace('²', "2");
    Some(match unit.as_str() {
        "mm2" | "sqmm" => 1.0e-6,
        "cm2" | "sqcm" => 1.0e-4,
        "m2" | "sqm" => 1.0,
        "in2" | "sqin" => 0.0254 * 0.0254,
        _ => return None,
    })
}
