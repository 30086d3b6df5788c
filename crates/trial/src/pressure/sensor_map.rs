//! A user-supplied pedar sensor map: where each numbered insole sensor is and how large it is.
//!
//! Novel does not put the sensor layout in the ASCII export, and the layout depends on the insole size, so the
//! user supplies it as CSV:
//!
//! ```text
//! sensor,x_mm,y_mm,area_mm2[,foot]
//! 1,12.5,240.0,190.0
//! 2,...
//! ```
//!
//! - `sensor`: the sensor number as in the export's column header, 1 to N, each exactly once per foot.
//! - `x_mm`, `y_mm`: sensor centre viewed from above, mm, `y` anterior (heel to toes), `x` towards the subject's
//!   right.
//! - `area_mm2`: sensor area, mm2.
//! - `foot` (optional column): `left` or `right`. Without it the rows describe the left insole and the right
//!   insole is its mirror image (`x -> -x`), as left and right pedar insoles are.
//!
//! Lines starting with `#` and blank lines are ignored. Values are converted to m and m2.

use super::geometry::SensorSite;
use super::text::{numbered_lines, text_of};
use crate::error::TrialError;

/// Sensor centres, m, and areas, m2, of a left and a right pedar insole, indexed by sensor number - 1.
#[derive(Clone, Debug, PartialEq)]
pub struct PedarSensorMap {
    /// Left insole sites; `left[i]` is sensor `i + 1`.
    pub left: Vec<SensorSite>,
    /// Right insole sites; `right[i]` is sensor `i + 1`.
    pub right: Vec<SensorSite>,
}

/// The most sensors a map may have (pedar insoles have 99; 1024 leaves room without inviting huge tables).
const MAX_SENSORS: usize = 1024;

impl PedarSensorMap {
    /// Parses the CSV described in the module documentation. `file` names it in errors.
    ///
    /// # Errors
    /// [`TrialError::Malformed`] for a missing or wrong header, a bad number, a sensor number out of range,
    /// repeated or missing; [`TrialError::BadNumber`] for a value that does not parse.
    pub fn from_csv(bytes: &[u8], file: &str) -> Result<Self, TrialError> {
        let text = text_of(bytes);
        let mut lines = numbered_lines(&text).filter(|(_, line)| {
            let line = line.trim();
            !line.is_empty() && !line.starts_with('#')
        });
        let Some((_, header)) = lines.next() else {
            return Err(TrialError::malformed(
                file,
                "the sensor map is empty; expected `sensor,x_mm,y_mm,area_mm2`",
            ));
        };
        let columns: Vec<String> = header
            .split(',')
            .map(|name| name.trim().to_ascii_lowercase())
            .collect();
        let has_foot = match columns.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
            ["sensor", "x_mm", "y_mm", "area_mm2"] => false,
            ["sensor", "x_mm", "y_mm", "area_mm2", "foot"] => true,
            _ => {
                return Err(TrialError::malformed(
                    file,
                    format!("sensor map header is `{header}`; expected `sensor,x_mm,y_mm,area_mm2` (optionally `,foot`)"),
                ))
            }
        };
        let mut left: Vec<Option<SensorSite>> = Vec::new();
        let mut right: Vec<Option<SensorSite>> = Vec::new();
        for (line_number, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                return Err(TrialError::malformed(
                    file,
                    format!(
                        "line {line_number} has {} fields, expected {}",
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            let (sensor, site) = read_site(&fields, line_number, file)?;
            let target = match fields.get(4).map(|foot| foot.to_ascii_lowercase()) {
                None => &mut left,
                Some(foot) if foot == "left" => &mut left,
                Some(foot) if foot == "right" => &mut right,
                Some(foot) => {
                    return Err(TrialError::malformed(
                        file,
                        format!("line {line_number}: foot is `{foot}`, expected `left` or `right`"),
                    ))
                }
            };
            if target.len() < sensor {
                target.resize(sensor, None);
            }
            if let Some(slot) = target.get_mut(sensor - 1) {
                if slot.replace(site).is_some() {
                    return Err(TrialError::malformed(
                        file,
                        format!("line {line_number}: sensor {sensor} appears twice"),
                    ));
                }
            }
        }
        let complete =
            |sites: Vec<Option<SensorSite>>, foot: &str| -> Result<Vec<SensorSite>, TrialError> {
                if let Some(missing) = sites.iter().position(Option::is_none) {
                    return Err(TrialError::malformed(
                        file,
                        format!("{foot} sensor {} is missing from the map", missing + 1),
                    ));
                }
                Ok(sites.into_iter().flatten().collect())
            };
        let left = complete(left, "left")?;
        let right = if has_foot {
            complete(right, "right")?
        } else {
            left.iter()
                .map(|site| SensorSite {
                    x_m: -site.x_m,
                    ..*site
                })
                .collect()
        };
        if left.is_empty() || right.is_empty() {
            return Err(TrialError::malformed(file, "the sensor map must list the sensors of both feet (or of the left only, without a foot column)"));
        }
        Ok(Self { left, right })
    }
}

/// One map line's sensor number and site (position m, area m2).
fn read_site(
    fields: &[&str],
    line_number: usize,
    file: &str,
) -> Result<(usize, SensorSite), TrialError> {
    let number = |index: usize| -> Result<f64, TrialError> {
        let text = fields.get(index).copied().unwrap_or_default();
        text.parse::<f64>()
            .ok()
            .filter(|value| value.is_finite())
            .ok_or_else(|| TrialError::BadNumber {
                file: file.to_owned(),
                line: line_number,
                frame: 0,
                cell: index,
                text: text.to_owned(),
                hint: "",
            })
    };
    let sensor = fields
        .first()
        .and_then(|text| text.parse::<usize>().ok())
        .filter(|n| (1..=MAX_SENSORS).contains(n));
    let Some(sensor) = sensor else {
        return Err(TrialError::malformed(
            file,
            format!(
                "line {line_number}: sensor number must be a whole number from 1 to {MAX_SENSORS}"
            ),
        ));
    };
    let (x_mm, y_mm, area_mm2) = (number(1)?, number(2)?, number(3)?);
    if area_mm2 <= 0.0 {
        return Err(TrialError::malformed(
            file,
            format!("line {line_number}: area_mm2 must be positive"),
        ));
    }
    let site = SensorSite {
        x_m: x_mm * 1e-3,
        y_m: y_mm * 1e-3,
        area_m2: area_mm2 * 1e-6,
    };
    Ok((sensor, site))
}
