//! Two small CSV tables read from bytes: the loads that drive a stance (`t,fz,cop_x,cop_y`
//! and optionally `mtp_deg`) and a pressure image (one line per row) for footprint fitting.

use glam::{DQuat, DVec2, DVec3};
use stancelab_core::solve::LoadFrame;
use stancelab_core::Pose;
use thiserror::Error;

/// Why a loads or image CSV could not be read. Lines are 1-based.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TableError {
    /// Bytes that are not UTF-8 text.
    #[error("{file}: not UTF-8 text")]
    NotText {
        /// The file.
        file: String,
    },
    /// A loads CSV without a header.
    #[error("{file}: empty; expected a header t,fz,cop_x,cop_y[,mtp_deg]")]
    Empty {
        /// The file.
        file: String,
    },
    /// A loads header that lacks a required column.
    #[error("{file}: header must name t, fz, cop_x and cop_y (found {found})", found = crate::error::quoted(.found))]
    MissingColumns {
        /// The file.
        file: String,
        /// The header's column names, comma-separated.
        found: String,
    },
    /// A field that is not a number.
    #[error("{file} line {line}: {what} `{text}` is not a number", what = crate::error::message_text(.what), text = crate::error::quoted(.text))]
    BadNumber {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// The column's name, or `cell N` (0-based) in an image.
        what: String,
        /// The text found.
        text: String,
    },
    /// An image row with another number of cells than the first.
    #[error("{file} line {line}: {cells} cells, expected {expected} like the first row")]
    RaggedRow {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// Cells found.
        cells: usize,
        /// Cells of the first row.
        expected: usize,
    },
}

fn text<'a>(bytes: &'a [u8], file: &str) -> Result<&'a str, TableError> {
    std::str::from_utf8(bytes).map_err(|_| TableError::NotText {
        file: file.to_owned(),
    })
}

/// Reads a loads CSV: a header naming `t`, `fz`, `cop_x`, `cop_y` and optionally `mtp_deg` (in
/// any order, any case; s, N, m, m, degrees), then one line per frame. Blank lines and lines
/// starting with `#` are skipped. Each frame starts flat, 1 cm up; the centre of pressure of an
/// unloaded frame (`fz <= 0`) is not read and set to the origin.
///
/// # Errors
/// [`TableError`] naming the file, line and column.
pub fn read_loads_csv(bytes: &[u8], file: &str) -> Result<Vec<LoadFrame>, TableError> {
    let mut lines = text(bytes, file)?
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Err(TableError::Empty {
            file: file.to_owned(),
        });
    };
    let names: Vec<String> = header
        .split(',')
        .map(|s| s.trim().to_ascii_lowercase())
        .collect();
    let col = |n: &str| names.iter().position(|x| x == n);
    let (Some(ct), Some(cf), Some(cx), Some(cy)) =
        (col("t"), col("fz"), col("cop_x"), col("cop_y"))
    else {
        return Err(TableError::MissingColumns {
            file: file.to_owned(),
            found: names.join(","),
        });
    };
    let cm = col("mtp_deg");
    let mut frames = Vec::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        let get = |c: usize, what: &str| -> Result<f64, TableError> {
            let s = fields.get(c).copied().unwrap_or("");
            s.parse::<f64>().map_err(|_| TableError::BadNumber {
                file: file.to_owned(),
                line: line + 1,
                what: what.to_owned(),
                text: s.to_owned(),
            })
        };
        let fz = get(cf, "fz")?;
        frames.push(LoadFrame {
            t_s: get(ct, "t")?,
            vertical_force_n: fz,
            cop_m: if fz > 0.0 {
                DVec2::new(get(cx, "cop_x")?, get(cy, "cop_y")?)
            } else {
                DVec2::ZERO
            },
            start: Pose::at_rest(DVec3::new(0.0, 0.0, 0.01), DQuat::IDENTITY),
            mtp_angle_rad: cm
                .map(|c| get(c, "mtp_deg").map(f64::to_radians))
                .transpose()?,
        });
    }
    Ok(frames)
}

/// A pressure image read by [`read_image_csv`]: row-major values in the file's unit, NaN where
/// a cell is masked.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageCsv {
    /// `rows x cols` values, row-major.
    pub values: Vec<f64>,
    /// Rows (non-blank lines).
    pub rows: usize,
    /// Cells per row.
    pub cols: usize,
}

/// Reads a pressure image CSV: one line per row, comma-separated values in any unit; an empty
/// cell, or `NaN`, is masked. Blank lines are skipped; every row has the first row's cells.
///
/// # Errors
/// [`TableError`] naming the file, line and cell.
pub fn read_image_csv(bytes: &[u8], file: &str) -> Result<ImageCsv, TableError> {
    let mut image = ImageCsv {
        values: Vec::new(),
        rows: 0,
        cols: 0,
    };
    for (line, row) in text(bytes, file)?
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let cells: Vec<f64> = row
            .split(',')
            .enumerate()
            .map(|(cell, c)| match c.trim() {
                "" => Ok(f64::NAN),
                s => s.parse::<f64>().map_err(|_| TableError::BadNumber {
                    file: file.to_owned(),
                    line: line + 1,
                    what: format!("cell {cell}"),
                    text: s.to_owned(),
                }),
            })
            .collect::<Result<_, _>>()?;
        if image.rows == 0 {
            image.cols = cells.len();
        } else if cells.len() != image.cols {
            return Err(TableError::RaggedRow {
                file: file.to_owned(),
                line: line + 1,
                cells: cells.len(),
                expected: image.cols,
            });
        }
        image.values.extend(cells);
        image.rows += 1;
    }
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::{read_image_csv, read_loads_csv, TableError};

    #[test]
    fn loads_read_in_any_column_order_and_skip_the_cop_of_unloaded_frames() {
        let csv = "# a stance\nFZ,t,cop_y,cop_x,mtp_deg\n0,0,x,x,0\n500,0.01,0.02,0.1,90\n";
        let frames = read_loads_csv(csv.as_bytes(), "loads.csv").unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[0].cop_m.to_array(), [0.0, 0.0]);
        assert_eq!(frames[1].cop_m.to_array(), [0.1, 0.02]);
        assert_eq!(frames[1].t_s, 0.01);
        assert_eq!(frames[1].mtp_angle_rad, Some(90f64.to_radians()));
    }

    #[test]
    fn a_loads_header_without_a_column_names_what_it_found() {
        let err = read_loads_csv(b"t,fz,cop_x\n0,1,2\n", "l.csv").unwrap_err();
        assert_eq!(
            err.to_string(),
            "l.csv: header must name t, fz, cop_x and cop_y (found t,fz,cop_x)"
        );
        let err = read_loads_csv(b"t,fz,cop_x,cop_y\n0,ten,0,0\n", "l.csv").unwrap_err();
        assert_eq!(err.to_string(), "l.csv line 2: fz `ten` is not a number");
        assert!(matches!(
            read_loads_csv(b"\n# only a comment\n", "l.csv"),
            Err(TableError::Empty { .. })
        ));
    }

    #[test]
    fn an_image_masks_empty_cells_and_refuses_ragged_rows() {
        let image = read_image_csv(b"1,,3\n\n4,5,NaN\n", "i.csv").unwrap();
        assert_eq!((image.rows, image.cols), (2, 3));
        assert!(image.values[1].is_nan() && image.values[5].is_nan());
        assert_eq!(image.values[3], 4.0);
        let err = read_image_csv(b"1,2\n3\n", "i.csv").unwrap_err();
        assert_eq!(
            err.to_string(),
            "i.csv line 2: 1 cells, expected 2 like the first row"
        );
        assert!(matches!(
            read_image_csv(&[0xff, 0xfe], "i.csv"),
            Err(TableError::NotText { .. })
        ));
    }
}
