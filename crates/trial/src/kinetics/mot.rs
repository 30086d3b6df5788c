//! OpenSim storage files (`.mot`, `.sto`): a header ended by `endheader`, a line of column labels starting
//! with `time`, then whitespace-separated rows. Ground reaction files name each plate's columns
//! `<stem>force_v{x,y,z}`, `<stem>force_p{x,y,z}` and `<stem>torque_{x,y,z}` (the stem is `ground_` for the
//! first plate, `1_ground_` for the second); OpenSim ground is y up, mapped to the z-up lab by
//! [`y_up_to_z_up`](super::y_up_to_z_up).

use super::text::{decode, numbered_lines, parse_number, uniform_rate_hz};
use super::{y_up_to_z_up, ForcePlate, KineticsError, TimeSeriesTable, UNLOADED_BELOW_N};

/// Reads an OpenSim `.mot`/`.sto` file into its columns (values as written; see [`TimeSeriesTable`]).
///
/// `file` is a name hint used in error messages.
///
/// # Errors
/// No `endheader` line, no `time` column, a row with the wrong number of values or a non-number, or
/// `nRows`/`nColumns` in the header disagreeing with the data (a cut-short file).
pub fn read_mot(bytes: &[u8], file: &str) -> Result<TimeSeriesTable, KineticsError> {
    let text = decode(bytes);
    let mut lines = numbered_lines(&text);
    let header = read_header(&mut lines, file)?;
    let (title, in_degrees, n_rows, n_columns) = (
        header.title,
        header.in_degrees,
        header.n_rows,
        header.n_columns,
    );
    let Some((label_line, labels)) = lines.find(|(_, l)| !l.trim().is_empty()) else {
        return Err(KineticsError::Missing {
            file: file.to_owned(),
            what: "the column labels after `endheader`".to_owned(),
            hint: "the line after the header must list the columns, starting with `time`"
                .to_owned(),
        });
    };
    let labels: Vec<&str> = if labels.contains('\t') {
        labels
            .split('\t')
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect()
    } else {
        labels.split_whitespace().collect()
    };
    if !labels
        .first()
        .is_some_and(|l| l.eq_ignore_ascii_case("time"))
    {
        return Err(KineticsError::BadLine {
            file: file.to_owned(),
            line: label_line,
            detail: format!(
                "the first column is `{}`, expected `time`",
                labels.first().copied().unwrap_or("")
            ),
        });
    }
    if let Some((n, line)) = n_columns {
        if n != labels.len() {
            return Err(KineticsError::BadLine {
                file: file.to_owned(),
                line,
                detail: format!(
                    "nColumns={n} but line {label_line} has {} labels",
                    labels.len()
                ),
            });
        }
    }
    let names: Vec<String> = labels.iter().skip(1).map(|l| (*l).to_owned()).collect();
    let (time_s, columns) = read_rows(lines, file, &labels)?;
    if let Some((n, line)) = n_rows {
        if n != time_s.len() {
            return Err(KineticsError::Truncated {
                file: file.to_owned(),
                detail: format!(
                    "nRows={n} (line {line}) but {} data rows were found",
                    time_s.len()
                ),
            });
        }
    }
    Ok(TimeSeriesTable {
        title,
        in_degrees,
        names,
        time_s,
        columns,
    })
}

/// The header's title (line 1), `inDegrees`, and `nRows`/`nColumns` with their lines.
struct MotHeader {
    title: String,
    in_degrees: bool,
    n_rows: Option<(usize, usize)>,
    n_columns: Option<(usize, usize)>,
}

/// Reads the header up to and including `endheader`.
fn read_header<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    file: &str,
) -> Result<MotHeader, KineticsError> {
    let mut header = MotHeader {
        title: String::new(),
        in_degrees: false,
        n_rows: None,
        n_columns: None,
    };
    for (number, line) in lines.by_ref() {
        let line = line.trim();
        if line.eq_ignore_ascii_case("endheader") {
            return Ok(header);
        }
        let Some((key, value)) = line.split_once('=') else {
            if number == 1 {
                header.title = line.to_owned();
            }
            continue;
        };
        let value = value.trim();
        let count = || {
            value.parse::<usize>().map_err(|_| KineticsError::BadLine {
                file: file.to_owned(),
                line: number,
                detail: format!(
                    "`{}` must be a whole number",
                    crate::error::quoted(&format!("{key}={value}"))
                ),
            })
        };
        match key.trim() {
            "nRows" => header.n_rows = Some((count()?, number)),
            "nColumns" => header.n_columns = Some((count()?, number)),
            "inDegrees" => header.in_degrees = value.eq_ignore_ascii_case("yes"),
            _ => {}
        }
    }
    Err(KineticsError::Missing {
        file: file.to_owned(),
        what: "the `endheader` line".to_owned(),
        hint: "OpenSim .mot/.sto files end their header with a line `endheader`".to_owned(),
    })
}

/// Reads the data rows: the time column and one column per label after `time`.
fn read_rows<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    file: &str,
    labels: &[&str],
) -> Result<(Vec<f64>, Vec<Vec<f64>>), KineticsError> {
    let mut time_s = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); labels.len().saturating_sub(1)];
    for (number, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != labels.len() {
            return Err(KineticsError::BadLine {
                file: file.to_owned(),
                line: number,
                detail: format!(
                    "{} values, expected {} (one per column label)",
                    fields.len(),
                    labels.len()
                ),
            });
        }
        for (c, field) in fields.iter().enumerate() {
            let value = parse_number(field, file, number, &|| {
                format!("column `{}`", labels.get(c).copied().unwrap_or(""))
            })?;
            match c.checked_sub(1) {
                None => time_s.push(value),
                Some(k) => {
                    if let Some(col) = columns.get_mut(k) {
                        col.push(value);
                    }
                }
            }
        }
    }
    Ok((time_s, columns))
}

/// The force plates of an OpenSim ground reaction table (from [`read_mot`]): one per `<stem>force_vx` column,
/// named by the stem without its trailing `_` (`ground_force`, `1_ground_force`), in the z-up lab frame.
///
/// The file's points are the centre of pressure and its torques the free torque there; the lab-z component
/// of the torque is the free moment. Centre of pressure and free moment are NaN where the vertical force is
/// below [`UNLOADED_BELOW_N`] (OpenSim writes zeros or stale values there). Which foot each plate is under is
/// in the ExternalLoads file ([`read_external_loads`](super::read_external_loads)).
///
/// # Errors
/// No `*force_vx` column, a plate missing one of its nine columns, or times not uniformly spaced.
pub fn grf_force_plates(
    table: &TimeSeriesTable,
    file: &str,
) -> Result<Vec<ForcePlate>, KineticsError> {
    let column = |name: String| {
        table.column(&name).ok_or_else(|| KineticsError::Missing {
            file: file.to_owned(),
            what: format!("column `{}`", crate::error::quoted(&name)),
            hint: "each plate needs force_v{x,y,z}, force_p{x,y,z} and torque_{x,y,z} columns"
                .to_owned(),
        })
    };
    let stems: Vec<&str> = table
        .names
        .iter()
        .filter_map(|n| n.strip_suffix("force_vx"))
        .collect();
    if stems.is_empty() {
        return Err(KineticsError::Missing {
            file: file.to_owned(),
            what: "a `ground_force_vx` column".to_owned(),
            hint: "this is not an OpenSim ground reaction file (columns <stem>force_vx ...)"
                .to_owned(),
        });
    }
    let rate_hz = uniform_rate_hz(&table.time_s, file)?;
    let mut plates = Vec::with_capacity(stems.len());
    for stem in stems {
        let axes = |kind: &str| -> Result<[&[f64]; 3], KineticsError> {
            Ok([
                column(format!("{stem}{kind}x"))?,
                column(format!("{stem}{kind}y"))?,
                column(format!("{stem}{kind}z"))?,
            ])
        };
        let [vx, vy, vz] = axes("force_v")?;
        let [px, py, pz] = axes("force_p")?;
        let [tx, ty, tz] = axes("torque_")?;
        let n = table.time_s.len();
        let mut force_n = Vec::with_capacity(n);
        let mut cop_m = Vec::with_capacity(n);
        let mut free_moment_nm = Vec::with_capacity(n);
        let at = |c: &[f64], i: usize| c.get(i).copied().unwrap_or(f64::NAN);
        for i in 0..n {
            let force = y_up_to_z_up([at(vx, i), at(vy, i), at(vz, i)]);
            if force.iter().any(|v| !v.is_finite()) {
                return Err(KineticsError::Missing {
                    file: file.to_owned(),
                    what: format!(
                        "the force of `{stem}force` at sample {} (t = {} s)",
                        i + 1,
                        table.time_s.get(i).copied().unwrap_or(f64::NAN)
                    ),
                    hint: "every row needs a number in the force_v{x,y,z} columns (0 where no foot is on the plate)".to_owned(),
                });
            }
            let loaded = force[2] >= UNLOADED_BELOW_N;
            let cop = y_up_to_z_up([at(px, i), at(py, i), at(pz, i)]);
            let torque = y_up_to_z_up([at(tx, i), at(ty, i), at(tz, i)]);
            force_n.push(force);
            cop_m.push(if loaded { cop } else { [f64::NAN; 3] });
            free_moment_nm.push(if loaded { torque[2] } else { f64::NAN });
        }
        plates.push(ForcePlate {
            name: format!("{stem}force"),
            rate_hz,
            t0_s: table.time_s.first().copied().unwrap_or(0.0),
            force_n,
            cop_m,
            free_moment_nm,
            corners_m: None,
        });
    }
    Ok(plates)
}
