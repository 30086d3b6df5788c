//! Where pressure cells are: the sensor layout in the grid frame and the grid's placement in the lab.

use serde::{Deserialize, Serialize};

/// One sensor of an irregular layout (a pedar insole): centre in the grid frame, m, and area, m2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorSite {
    /// Centre, grid-frame x, m.
    pub x_m: f64,
    /// Centre, grid-frame y, m.
    pub y_m: f64,
    /// Active area, m2.
    pub area_m2: f64,
}

/// The cells' positions and areas in the grid frame.
///
/// Grid frame (for [`SensorLayout::Grid`]): x along increasing column index, y along increasing row index,
/// origin at the outer corner of cell (0, 0); the centre of cell `(r, c)` is
/// `((c + 0.5) col_pitch_m, (r + 0.5) row_pitch_m)`. Sensor lists (`rows == 1`) use the sensor map's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorLayout {
    /// A regular grid (Tekscan, emed, NumPy, CSV).
    Grid {
        /// Distance between row centres (along grid y), m.
        row_pitch_m: f64,
        /// Distance between column centres (along grid x), m.
        col_pitch_m: f64,
        /// Active area of one cell, m2 (Tekscan SENSEL_AREA; the pitch product when not given).
        sensor_area_m2: f64,
    },
    /// Sensors at given positions, one per column of a 1-row recording (a pedar insole with a sensor map).
    Sites(Vec<SensorSite>),
    /// A sensor list whose positions and areas are unknown (a pedar insole imported without a map):
    /// time series per sensor only; forces and centroids return [`crate::TrialError::NoSensorGeometry`].
    Unmapped,
}

impl SensorLayout {
    /// `grid`, `sites` or `unmapped`, as `stancelab info` and the wasm `info()` name it.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Grid { .. } => "grid",
            Self::Sites(_) => "sites",
            Self::Unmapped => "unmapped",
        }
    }

    /// Row pitch (m), column pitch (m) and sensor area (m2) of a grid; `None` for site lists and
    /// unmapped sensors.
    #[must_use]
    pub fn grid_m(&self) -> Option<(f64, f64, f64)> {
        match *self {
            Self::Grid {
                row_pitch_m,
                col_pitch_m,
                sensor_area_m2,
            } => Some((row_pitch_m, col_pitch_m, sensor_area_m2)),
            _ => None,
        }
    }

    /// Row pitch (mm), column pitch (mm) and sensor area (mm2) of a grid, as people read them;
    /// `None` for site lists and unmapped sensors.
    #[must_use]
    pub fn grid_mm(&self) -> Option<(f64, f64, f64)> {
        self.grid_m()
            .map(|(row, col, area)| (row * 1e3, col * 1e3, area * 1e6))
    }

    /// Area of cell `cell` (row-major index), m2; `None` for an unmapped list or an index past a site list.
    #[must_use]
    pub fn cell_area_m2(&self, cell: usize) -> Option<f64> {
        match self {
            Self::Grid { sensor_area_m2, .. } => Some(*sensor_area_m2),
            Self::Sites(sites) => sites.get(cell).map(|site| site.area_m2),
            Self::Unmapped => None,
        }
    }

    /// Centre of cell `cell` (row-major index, grids of `cols` columns) in the grid frame, m.
    #[must_use]
    pub fn cell_position_m(&self, cell: usize, cols: usize) -> Option<[f64; 2]> {
        match self {
            Self::Grid {
                row_pitch_m,
                col_pitch_m,
                ..
            } => {
                let (row, col) = (cell.checked_div(cols)?, cell.checked_rem(cols)?);
                Some([
                    (col as f64 + 0.5) * col_pitch_m,
                    (row as f64 + 0.5) * row_pitch_m,
                ])
            }
            Self::Sites(sites) => sites.get(cell).map(|site| [site.x_m, site.y_m]),
            Self::Unmapped => None,
        }
    }

    /// Checks finite positive pitches and areas, and one site per cell.
    pub(crate) fn validate(&self, rows: usize, cols: usize) -> Result<(), String> {
        let positive = |name: &str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} is {value}; it must be finite and positive"))
            }
        };
        match self {
            Self::Grid {
                row_pitch_m,
                col_pitch_m,
                sensor_area_m2,
            } => {
                positive("row_pitch_m", *row_pitch_m)?;
                positive("col_pitch_m", *col_pitch_m)?;
                positive("sensor_area_m2", *sensor_area_m2)
            }
            Self::Sites(sites) => {
                if rows != 1 || sites.len() != cols {
                    return Err(format!(
                        "a site layout needs a 1-row recording with one site per column; got {rows} x {cols} cells and {} sites",
                        sites.len()
                    ));
                }
                for (index, site) in sites.iter().enumerate() {
                    if !(site.x_m.is_finite() && site.y_m.is_finite()) {
                        return Err(format!("sensor site {index} has a non-finite position"));
                    }
                    positive(&format!("sensor site {index} area_m2"), site.area_m2)?;
                }
                Ok(())
            }
            Self::Unmapped => Ok(()),
        }
    }
}

/// Which grid direction points anterior (heel to toes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnteriorDirection {
    /// Towards increasing grid x (increasing column).
    PlusX,
    /// Towards decreasing grid x.
    MinusX,
    /// Towards increasing grid y (increasing row).
    PlusY,
    /// Towards decreasing grid y (row 0 at the toes: Tekscan F-Scan exports).
    MinusY,
}

impl AnteriorDirection {
    /// The anterior unit vector in the grid frame.
    #[must_use]
    pub fn unit_grid(self) -> [f64; 2] {
        match self {
            Self::PlusX => [1.0, 0.0],
            Self::MinusX => [-1.0, 0.0],
            Self::PlusY => [0.0, 1.0],
            Self::MinusY => [0.0, -1.0],
        }
    }
}

/// The grid's placement in the lab (or plate) frame, 2-D in the floor plane:
/// `p_lab = origin_m + R(angle_rad) p_grid`, R the counter-clockwise rotation, lengths in m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridPlacement {
    /// Lab position of the grid-frame origin, m.
    pub origin_m: [f64; 2],
    /// Rotation from grid to lab axes, rad, counter-clockwise.
    pub angle_rad: f64,
    /// Which grid direction points anterior.
    pub anterior: AnteriorDirection,
}

impl GridPlacement {
    /// The identity placement (grid frame = lab frame) with the given anterior direction.
    #[must_use]
    pub fn unplaced(anterior: AnteriorDirection) -> Self {
        Self {
            origin_m: [0.0, 0.0],
            angle_rad: 0.0,
            anterior,
        }
    }

    /// Maps a grid-frame point, m, to the lab frame, m.
    #[must_use]
    pub fn to_lab_m(&self, grid_m: [f64; 2]) -> [f64; 2] {
        let (sin, cos) = libm::sincos(self.angle_rad);
        [
            self.origin_m[0] + cos * grid_m[0] - sin * grid_m[1],
            self.origin_m[1] + sin * grid_m[0] + cos * grid_m[1],
        ]
    }

    pub(crate) fn validate(&self) -> Result<(), String> {
        if self
            .origin_m
            .iter()
            .chain([&self.angle_rad])
            .all(|value| value.is_finite())
        {
            Ok(())
        } else {
            Err(format!(
                "placement {:?} has a non-finite origin or angle",
                self
            ))
        }
    }
}
