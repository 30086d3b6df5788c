//! Hind-, mid- and forefoot masks from landmark projection (seed 000_fd93c816cbd773c1.txt, Figure 3a,
//! after Sawacha et al. 2012), and a finer ten-region scheme, on a sensor grid.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::sole::FineRegion;
use stancelab_core::geometry::{Side, SoleMesh, SoleParams};

use crate::{CompareError, FootDimensions, FootFrame, MapSeries};

/// How far behind the head line (MTH1-MTH5) the forefoot starts, as a fraction of foot length: the head
/// pads lie under the heads, so a boundary through the head markers would split them. 6 % is the
/// forefoot boundary of core's sole regions (`geometry/sole/relief.rs`), about the plantar radius of a head.
pub const HEADS_PROXIMAL_FRACTION: f64 = 0.06;

/// How far distal of the head line the toes start, as a fraction of foot length: core's MTP cut
/// (`geometry/sole/relief.rs`, 7 %).
pub const TOES_DISTAL_FRACTION: f64 = 0.07;

/// Along the head line from MTH1 (0) to MTH5 (1), the toes medial of this fraction are the hallux.
pub const HALLUX_SPLIT_FRACTION: f64 = 0.2;

/// The three subareas of seed 000 (defined in the core with the sole's regions).
pub use stancelab_core::geometry::Subarea;

/// An area errors are computed over: the whole foot, a subarea or a fine region.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Area {
    /// Every sensor cell.
    Foot,
    /// A subarea of seed 000.
    Subarea(Subarea),
    /// A fine region.
    Fine(FineRegion),
}

impl Area {
    /// The four areas of seed 000's Table 2, in its row order: foot, forefoot, midfoot, hindfoot.
    pub const SEED_000: [Area; 4] = [
        Area::Foot,
        Area::Subarea(Subarea::Forefoot),
        Area::Subarea(Subarea::Midfoot),
        Area::Subarea(Subarea::Hindfoot),
    ];

    /// Short lower-case name (`foot`, `forefoot`, `medial_heel`, ...), as `shared/reference` tables use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Foot => "foot",
            Self::Subarea(Subarea::Hindfoot) => "hindfoot",
            Self::Subarea(Subarea::Midfoot) => "midfoot",
            Self::Subarea(Subarea::Forefoot) => "forefoot",
            Self::Fine(fine) => match fine {
                FineRegion::MedialHeel => "medial_heel",
                FineRegion::LateralHeel => "lateral_heel",
                FineRegion::Midfoot => "midfoot_fine",
                FineRegion::Mth1 => "mth1",
                FineRegion::Mth2 => "mth2",
                FineRegion::Mth3 => "mth3",
                FineRegion::Mth4 => "mth4",
                FineRegion::Mth5 => "mth5",
                FineRegion::Hallux => "hallux",
                FineRegion::LesserToes => "lesser_toes",
            },
        }
    }
}

/// The landmarks the masks are drawn from, projected on the floor, grid frame, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FloorLandmarks {
    /// Medial malleolus.
    pub medial_malleolus_m: DVec2,
    /// Lateral malleolus.
    pub lateral_malleolus_m: DVec2,
    /// First metatarsal head.
    pub mth1_m: DVec2,
    /// Fifth metatarsal head.
    pub mth5_m: DVec2,
}

impl FloorLandmarks {
    /// Landmarks at typical adult proportions when no markers were measured: core's reference sole
    /// landmarks (`SoleMesh::landmarks`, fractions of its length and width from the rearmost heel point)
    /// placed in `frame` scaled to `dims`.
    ///
    /// # Errors
    /// [`CompareError::Footprint`] if core cannot build its reference sole (it always can).
    pub fn typical(frame: &FootFrame, dims: &FootDimensions) -> Result<Self, CompareError> {
        let reference = SoleMesh::generate(&SoleParams::new(Side::Right, 0.27, 0.10))?;
        let (length, width) = (
            reference.params.foot_length_m,
            reference.params.foot_width_m,
        );
        // Right-foot frame: +y is medial, so (x, y) fractions are (anterior, medial).
        let place = |p: glam::DVec3| {
            frame.to_grid(DVec2::new(
                p.x / length * dims.length_m,
                p.y / width * dims.width_m,
            ))
        };
        let lm = &reference.landmarks;
        Ok(Self {
            medial_malleolus_m: place(lm.medial_malleolus),
            lateral_malleolus_m: place(lm.lateral_malleolus),
            mth1_m: place(lm.mth1),
            mth5_m: place(lm.mth5),
        })
    }
}

/// Region of every cell of a grid: `None` for cells without a sensor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionMasks {
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// Subarea per cell, row-major.
    pub subarea: Vec<Option<Subarea>>,
    /// Fine region per cell, row-major.
    pub fine: Vec<Option<FineRegion>>,
}

impl RegionMasks {
    /// Classifies every sensor cell of `maps` by its centre in the foot frame.
    ///
    /// # Behavior
    /// With `(a, m)` the cell centre's (anterior, medial) foot coordinates and `d` its signed distance
    /// distal of the head line through the projected MTH1 and MTH5 (seed 000 Figure 3a, Sawacha et al.
    /// 2012: the malleoli separate hind- from midfoot, the metatarsal heads mid- from forefoot):
    /// - forefoot when `d >= -HEADS_PROXIMAL_FRACTION * L` ([`HEADS_PROXIMAL_FRACTION`]); within it the
    ///   toes when `d > TOES_DISTAL_FRACTION * L` (hallux medial of [`HALLUX_SPLIT_FRACTION`] along the head
    ///   line, lesser toes lateral), else the head MTHk nearest along the head line (heads evenly spaced
    ///   from MTH1 to MTH5);
    /// - otherwise hindfoot when `a` is behind the midpoint of the projected malleoli (medial heel for
    ///   `m >= 0`, lateral heel below), else midfoot.
    ///
    /// Every sensor cell gets exactly one subarea and one fine region, so the masks partition the sensor
    /// grid and therefore any footprint on it.
    ///
    /// # Errors
    /// [`CompareError::Registration`] when the head landmarks coincide or a landmark is not finite.
    pub fn build(
        maps: &MapSeries,
        frame: &FootFrame,
        dims: &FootDimensions,
        landmarks: &FloorLandmarks,
    ) -> Result<Self, CompareError> {
        let to_foot = |p: DVec2| frame.to_foot(p);
        let (m1, m5) = (to_foot(landmarks.mth1_m), to_foot(landmarks.mth5_m));
        let malleoli =
            to_foot(0.5 * (landmarks.medial_malleolus_m + landmarks.lateral_malleolus_m));
        let head_span = m5 - m1;
        let along = head_span
            .try_normalize()
            .filter(|_| malleoli.is_finite())
            .ok_or_else(|| CompareError::Registration {
                detail: format!(
                    "metatarsal heads at {} and {} (foot frame) do not define a head line, or a malleolus is missing",
                    m1, m5
                ),
            })?;
        let distal = if along.perp().x >= 0.0 {
            along.perp()
        } else {
            -along.perp()
        };
        let span_m = head_span.length();
        let cells = maps.cells();
        let mut subarea = Vec::with_capacity(cells);
        let mut fine = Vec::with_capacity(cells);
        for cell in 0..cells {
            if !maps.sensor_mask.get(cell).copied().unwrap_or(false) {
                subarea.push(None);
                fine.push(None);
                continue;
            }
            let q = to_foot(maps.cell_centre_m(cell));
            let past_heads_m = (q - m1).dot(distal);
            let t = (q - m1).dot(along) / span_m;
            let (s, f) = if past_heads_m >= -HEADS_PROXIMAL_FRACTION * dims.length_m {
                let f = if past_heads_m > TOES_DISTAL_FRACTION * dims.length_m {
                    if t < HALLUX_SPLIT_FRACTION {
                        FineRegion::Hallux
                    } else {
                        FineRegion::LesserToes
                    }
                } else {
                    match (t * 4.0).round() {
                        k if k <= 0.0 => FineRegion::Mth1,
                        k if k <= 1.0 => FineRegion::Mth2,
                        k if k <= 2.0 => FineRegion::Mth3,
                        k if k <= 3.0 => FineRegion::Mth4,
                        _ => FineRegion::Mth5,
                    }
                };
                (Subarea::Forefoot, f)
            } else if q.x < malleoli.x {
                let f = if q.y >= 0.0 {
                    FineRegion::MedialHeel
                } else {
                    FineRegion::LateralHeel
                };
                (Subarea::Hindfoot, f)
            } else {
                (Subarea::Midfoot, FineRegion::Midfoot)
            };
            subarea.push(Some(s));
            fine.push(Some(f));
        }
        Ok(Self {
            rows: maps.rows,
            cols: maps.cols,
            subarea,
            fine,
        })
    }

    /// True when cell `cell` (row-major) is a sensor cell of `area`.
    #[must_use]
    pub fn contains(&self, area: Area, cell: usize) -> bool {
        match area {
            Area::Foot => self.subarea.get(cell).is_some_and(Option::is_some),
            Area::Subarea(s) => self.subarea.get(cell) == Some(&Some(s)),
            Area::Fine(f) => self.fine.get(cell) == Some(&Some(f)),
        }
    }

    /// The cells of `area`, row-major indices ascending.
    #[must_use]
    pub fn cells_of(&self, area: Area) -> Vec<usize> {
        (0..self.subarea.len())
            .filter(|&cell| self.contains(area, cell))
            .collect()
    }
}
