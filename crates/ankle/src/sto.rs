//! OpenSim joint-reaction output (`.sto`) as a stance curve, parsed from bytes.
//!
//! The JointReaction analysis writes a header ending in `endheader`, then a tab-separated table
//! with a `time` column and, per joint, `<joint>_on_<body>_in_<frame>_fx/_fy/_fz`. OpenSim is y
//! up, x anterior, z lateral for a right leg, so the ankle frame (x anterior, y medial, z up) is
//! `(fx, -fz, fy)`. The force "on the talus" is the tibia's push on it (inferior); the load that
//! drives the talus into the tibia is its negative, and a force "on the tibia" is used as is.
//! The ankle angle comes from a column `ankle_angle_r`/`ankle_angle_l`/`ankle_angle` (degrees,
//! as OpenSim writes when `inDegrees=yes`) merged into the same table, or from `angles_deg`.

use glam::DVec3;

use crate::curve::StancePoint;
use crate::error::AnkleError;

/// Reads the ankle force (and angle) of a joint-reaction `.sto`; stance percentages run from 0
/// at the first row to 100 at the last. `angles_deg`, when given, has one angle per row.
///
/// # Errors
/// [`AnkleError::Curve`] with the line: no `endheader`, no ankle force columns, a number that
/// does not parse, no angle column and no `angles_deg`, or a row-count mismatch.
pub fn parse_joint_reaction_sto(
    bytes: &[u8],
    file: &str,
    angles_deg: Option<&[f64]>,
) -> Result<Vec<StancePoint>, AnkleError> {
    let err = |line: usize, reason: String| AnkleError::Curve {
        file: file.to_owned(),
        line,
        reason,
    };
    let text = String::from_utf8_lossy(bytes);
    let mut lines = text.lines().enumerate();
    if !lines
        .by_ref()
        .any(|(_, l)| l.trim().eq_ignore_ascii_case("endheader"))
    {
        return Err(err(
            0,
            "no `endheader` line: not an OpenSim .sto file".into(),
        ));
    }
    let (header_no, header) = lines
        .by_ref()
        .find(|(_, l)| !l.trim().is_empty())
        .ok_or_else(|| err(0, "no column header after `endheader`".into()))?;
    let names: Vec<&str> = header.split('\t').map(str::trim).collect();
    let find = |suffix: &str| {
        names.iter().position(|n| {
            let n = n.to_ascii_lowercase();
            n.contains("ankle") && n.contains("_on_") && n.ends_with(suffix)
        })
    };
    let (Some(fx), Some(fy), Some(fz)) = (find("_fx"), find("_fy"), find("_fz")) else {
        return Err(err(
            header_no + 1,
            "no ankle force columns (`ankle_*_on_*_fx/_fy/_fz`): run the JointReaction analysis on the ankle joint".into(),
        ));
    };
    let on_talus = names
        .get(fx)
        .is_some_and(|n| n.to_ascii_lowercase().contains("_on_talus"));
    let angle_col = names.iter().position(|n| {
        matches!(
            n.to_ascii_lowercase().as_str(),
            "ankle_angle_r" | "ankle_angle_l" | "ankle_angle"
        )
    });
    let mut rows: Vec<(f64, DVec3)> = Vec::new();
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split('\t').map(str::trim).collect();
        let num = |c: usize| -> Result<f64, AnkleError> {
            let cell = cells.get(c).ok_or_else(|| {
                err(
                    n + 1,
                    format!("row has {} cells, expected {}", cells.len(), names.len()),
                )
            })?;
            cell.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    err(
                        n + 1,
                        format!(
                            "`{cell}` in column `{}` is not a number",
                            names.get(c).unwrap_or(&"?")
                        ),
                    )
                })
        };
        let f = DVec3::new(num(fx)?, -num(fz)?, num(fy)?);
        let angle = match angle_col {
            Some(c) => num(c)?,
            None => f64::NAN,
        };
        rows.push((angle, if on_talus { -f } else { f }));
    }
    if rows.is_empty() {
        return Err(err(0, "no data rows".into()));
    }
    let angles: Vec<f64> = match (angle_col, angles_deg) {
        (Some(_), _) => rows.iter().map(|r| r.0).collect(),
        (None, Some(a)) if a.len() == rows.len() => a.to_vec(),
        (None, Some(a)) => {
            return Err(err(
                0,
                format!("{} angles given for {} rows", a.len(), rows.len()),
            ));
        }
        (None, None) => {
            return Err(err(
                header_no + 1,
                "no `ankle_angle_r` column: merge the inverse-kinematics angle into the table or pass the angles".into(),
            ));
        }
    };
    let last = (rows.len() - 1).max(1) as f64;
    Ok(rows
        .iter()
        .zip(angles)
        .enumerate()
        .map(|(i, ((_, f), a))| StancePoint {
            stance_percent: 100.0 * i as f64 / last,
            angle_rad: a.to_radians(),
            force_n: *f,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const STO: &str = "JointReaction\nversion=1\ninDegrees=yes\nendheader\n\
time\tankle_angle_r\tankle_r_on_talus_r_in_talus_r_fx\tankle_r_on_talus_r_in_talus_r_fy\tankle_r_on_talus_r_in_talus_r_fz\n\
0.0\t2.0\t-10\t-500\t20\n0.01\t5.0\t-20\t-1500\t30\n";

    #[test]
    fn reads_force_on_talus_as_the_load_into_the_tibia() {
        let s = parse_joint_reaction_sto(STO.as_bytes(), "jr.sto", None).expect("valid");
        assert_eq!(s.len(), 2);
        // On the talus (-10, -500, 20) in OpenSim -> load (10, 20, 500) in the ankle frame.
        assert!((s[0].force_n - DVec3::new(10.0, 20.0, 500.0)).length() < 1e-12);
        assert!((s[1].angle_rad - 5f64.to_radians()).abs() < 1e-15);
        assert!((s[1].stance_percent - 100.0).abs() < 1e-12);
    }

    #[test]
    fn missing_angle_and_columns_are_explained() {
        let no_angle = STO.replace("ankle_angle_r", "knee_angle_r");
        let e = parse_joint_reaction_sto(no_angle.as_bytes(), "jr.sto", None).unwrap_err();
        assert!(e.to_string().contains("ankle_angle_r"), "{e}");
        let e = parse_joint_reaction_sto(b"time\tx\n0\t1\n", "jr.sto", None).unwrap_err();
        assert!(e.to_string().contains("endheader"), "{e}");
    }
}
