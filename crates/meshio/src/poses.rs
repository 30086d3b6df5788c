//! The poses CSV of `stancelab contact --poses POSES.csv`: one foot pose per frame.
//!
//! Columns (header required, any order, names case-insensitive, extra columns ignored):
//! `t,x,y,z,qw,qx,qy,qz`, optionally `vx,vy,vz` and/or `wx,wy,wz`. Blank lines and lines
//! starting with `#` are skipped; fields may carry surrounding whitespace.
//!
//! Conventions: SI units (s, m, m/s, rad/s). Lab frame: ground plane z = 0, z up.
//! `x,y,z` is the foot frame's origin in the lab frame; `qw,qx,qy,qz` the unit quaternion that
//! rotates foot-frame vectors into the lab frame (`p_lab = position + q * p_foot`);
//! `vx,vy,vz` the origin's velocity in the lab frame; `wx,wy,wz` the foot's angular velocity
//! expressed in the lab (world) frame, not the body frame.

use glam::{DQuat, DVec3};
use thiserror::Error;

use crate::error::cut;

/// Required columns, in the order they are documented.
pub const REQUIRED_COLUMNS: [&str; 8] = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"];
/// Optional linear-velocity columns (all or none).
pub const LINEAR_VELOCITY_COLUMNS: [&str; 3] = ["vx", "vy", "vz"];
/// Optional angular-velocity columns (all or none).
pub const ANGULAR_VELOCITY_COLUMNS: [&str; 3] = ["wx", "wy", "wz"];
/// How far a quaternion's norm may be from 1 before it is rejected; within it, it is normalised.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// One frame of the poses file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseRow {
    /// Time, s.
    pub t_s: f64,
    /// Foot-frame origin in the lab frame, m.
    pub position_m: DVec3,
    /// Foot-to-lab rotation, normalised.
    pub orientation: DQuat,
    /// Origin velocity in the lab frame, m/s, when the file has `vx,vy,vz`.
    pub linear_velocity_m_s: Option<DVec3>,
    /// Angular velocity in the lab (world) frame, rad/s, when the file has `wx,wy,wz`.
    pub angular_velocity_rad_s: Option<DVec3>,
}

/// All frames of a poses file, in increasing time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Poses {
    /// Frame times, s (the same as each row's `t_s`).
    pub t: Vec<f64>,
    /// The frames.
    pub poses: Vec<PoseRow>,
}

/// A poses file that cannot be used. Lines are 1-based.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PoseError {
    /// No header line.
    #[error("the poses file is empty; it needs a header line {} and one line per frame", REQUIRED_COLUMNS.join(","))]
    Empty,
    /// A header but no frames.
    #[error("the poses file has a header but no frames; add one line per frame")]
    NoFrames,
    /// Required columns missing from the header.
    #[error("the header (line {line}) lacks column(s) {}; required: {} (optional: vx,vy,vz and wx,wy,wz), found: {}", missing.join(","), REQUIRED_COLUMNS.join(","), stancelab_core::text::quote(&found.join(","), 200))]
    MissingColumns {
        /// Header line.
        line: usize,
        /// The missing names.
        missing: Vec<&'static str>,
        /// The names found.
        found: Vec<String>,
    },
    /// A column named twice.
    #[error("the header (line {line}) names column {name:?} twice")]
    DuplicateColumn {
        /// Header line.
        line: usize,
        /// The repeated name.
        name: String,
    },
    /// Some but not all of a velocity triple.
    #[error("the header (line {line}) has {} of the {group} columns but lacks {}; give all three or none", present.join(","), missing.join(","))]
    PartialVelocity {
        /// Header line.
        line: usize,
        /// "linear velocity" or "angular velocity".
        group: &'static str,
        /// The names present.
        present: Vec<&'static str>,
        /// The names missing.
        missing: Vec<&'static str>,
    },
    /// A line with the wrong number of fields.
    #[error("line {line} has {got} fields but the header has {expected}")]
    FieldCount {
        /// Line number.
        line: usize,
        /// Fields found.
        got: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// A field that is not a number.
    #[error("line {line}, column {column}: {token:?} is not a number")]
    BadNumber {
        /// Line number.
        line: usize,
        /// Column name.
        column: String,
        /// The field as read (cut to 40 characters).
        token: String,
    },
    /// NaN or infinity.
    #[error("line {line}, column {column}: {value} is not finite; every pose value must be a finite number")]
    NonFinite {
        /// Line number.
        line: usize,
        /// Column name.
        column: String,
        /// The value read.
        value: f64,
    },
    /// A quaternion whose norm is not 1.
    #[error("line {line}: quaternion qw,qx,qy,qz has norm {norm:.6}, expected 1 within 1e-3; normalise it (or check the column order)")]
    NonUnitQuaternion {
        /// Line number.
        line: usize,
        /// Its norm.
        norm: f64,
    },
    /// Time not after the previous frame's.
    #[error("line {line}: time {t} s is not after the previous frame's {previous} s; frames must be in increasing time")]
    TimeNotIncreasing {
        /// Line number.
        line: usize,
        /// This frame's time, s.
        t: f64,
        /// The previous frame's time, s.
        previous: f64,
    },
}

/// Column positions of the header.
struct Layout {
    width: usize,
    required: [usize; 8],
    linear: Option<[usize; 3]>,
    angular: Option<[usize; 3]>,
    names: Vec<String>,
}

fn layout(header: &str, line: usize) -> Result<Layout, PoseError> {
    let names: Vec<String> = header
        .split(',')
        .map(|n| n.trim().to_ascii_lowercase())
        .collect();
    for (i, n) in names.iter().enumerate() {
        if !n.is_empty() && names[..i].contains(n) {
            return Err(PoseError::DuplicateColumn { line, name: cut(n) });
        }
    }
    let find = |name: &str| names.iter().position(|n| n == name);
    let missing: Vec<&'static str> = REQUIRED_COLUMNS
        .iter()
        .copied()
        .filter(|n| find(n).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(PoseError::MissingColumns {
            line,
            missing,
            found: names.iter().map(|n| cut(n)).collect(),
        });
    }
    let required = REQUIRED_COLUMNS.map(|n| find(n).unwrap_or_default());
    let group = |cols: [&'static str; 3], group: &'static str| {
        let at = cols.map(find);
        match at {
            [Some(a), Some(b), Some(c)] => Ok(Some([a, b, c])),
            [None, None, None] => Ok(None),
            _ => Err(PoseError::PartialVelocity {
                line,
                group,
                present: cols
                    .iter()
                    .zip(at)
                    .filter(|(_, a)| a.is_some())
                    .map(|(n, _)| *n)
                    .collect(),
                missing: cols
                    .iter()
                    .zip(at)
                    .filter(|(_, a)| a.is_none())
                    .map(|(n, _)| *n)
                    .collect(),
            }),
        }
    };
    Ok(Layout {
        width: names.len(),
        required,
        linear: group(LINEAR_VELOCITY_COLUMNS, "linear velocity")?,
        angular: group(ANGULAR_VELOCITY_COLUMNS, "angular velocity")?,
        names,
    })
}

impl Layout {
    fn value(&self, fields: &[&str], column: usize, line: usize) -> Result<f64, PoseError> {
        let name = || self.names.get(column).cloned().unwrap_or_default();
        let token = fields.get(column).copied().unwrap_or_default();
        let value: f64 = token.parse().map_err(|_| PoseError::BadNumber {
            line,
            column: name(),
            token: cut(token),
        })?;
        if !value.is_finite() {
            return Err(PoseError::NonFinite {
                line,
                column: name(),
                value,
            });
        }
        Ok(value)
    }

    fn vector(&self, fields: &[&str], cols: [usize; 3], line: usize) -> Result<DVec3, PoseError> {
        Ok(DVec3::new(
            self.value(fields, cols[0], line)?,
            self.value(fields, cols[1], line)?,
            self.value(fields, cols[2], line)?,
        ))
    }

    fn row(&self, fields: &[&str], line: usize) -> Result<PoseRow, PoseError> {
        if fields.len() != self.width {
            return Err(PoseError::FieldCount {
                line,
                got: fields.len(),
                expected: self.width,
            });
        }
        let v = |k: usize| self.value(fields, self.required[k], line);
        let [t, x, y, z, qw, qx, qy, qz] = [v(0)?, v(1)?, v(2)?, v(3)?, v(4)?, v(5)?, v(6)?, v(7)?];
        let q = DQuat::from_xyzw(qx, qy, qz, qw);
        let norm = q.length();
        if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(PoseError::NonUnitQuaternion { line, norm });
        }
        Ok(PoseRow {
            t_s: t,
            position_m: DVec3::new(x, y, z),
            orientation: q / norm,
            linear_velocity_m_s: self
                .linear
                .map(|c| self.vector(fields, c, line))
                .transpose()?,
            angular_velocity_rad_s: self
                .angular
                .map(|c| self.vector(fields, c, line))
                .transpose()?,
        })
    }
}

/// Parses a poses CSV.
///
/// # Errors
/// [`PoseError`] with the line (and column) at fault; see its variants.
pub fn read_poses(bytes: &[u8]) -> Result<Poses, PoseError> {
    let text = String::from_utf8_lossy(bytes);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_start_matches('\u{feff}').trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or(PoseError::Empty)?;
    let layout = layout(header, header_line)?;
    let mut poses = Poses::default();
    for (line, l) in lines {
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        let row = layout.row(&fields, line)?;
        if let Some(&previous) = poses.t.last() {
            if row.t_s.partial_cmp(&previous) != Some(std::cmp::Ordering::Greater) {
                return Err(PoseError::TimeNotIncreasing {
                    line,
                    t: row.t_s,
                    previous,
                });
            }
        }
        poses.t.push(row.t_s);
        poses.poses.push(row);
    }
    if poses.poses.is_empty() {
        return Err(PoseError::NoFrames);
    }
    Ok(poses)
}

impl Poses {
    /// Stance frames of the foot segment (toes rigid, MTP angle 0). Missing velocity columns
    /// are filled by finite differences of the poses
    /// ([`stancelab_core::pose::differentiate_poses`]), each group separately.
    #[must_use]
    pub fn stance_frames(&self) -> Vec<stancelab_core::solve::StanceFrame> {
        use stancelab_core::Pose;
        let mut poses: Vec<Pose> = self
            .poses
            .iter()
            .map(|r| Pose::at_rest(r.position_m, r.orientation))
            .collect();
        let linear = self.poses.iter().all(|r| r.linear_velocity_m_s.is_some());
        let angular = self
            .poses
            .iter()
            .all(|r| r.angular_velocity_rad_s.is_some());
        if !(linear && angular) {
            stancelab_core::pose::differentiate_poses(&self.t, &mut poses);
        }
        for (p, r) in poses.iter_mut().zip(&self.poses) {
            if let Some(v) = r.linear_velocity_m_s {
                p.linear_velocity_m_s = v;
            }
            if let Some(w) = r.angular_velocity_rad_s {
                p.angular_velocity_rad_s = w;
            }
        }
        self.t
            .iter()
            .zip(poses)
            .map(|(&t_s, foot)| stancelab_core::solve::StanceFrame {
                t_s,
                foot,
                ..Default::default()
            })
            .collect()
    }
}
