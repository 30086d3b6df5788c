//! The parametric two-segment foot sole (foot and toes joined at a metatarsophalangeal hinge).
//!
//! Frame (the foot frame): origin at the rearmost heel point projected to z = 0, x anterior
//! along the long axis (heel to second toe), z up, y = z x x (left). Right foot: medial is +y;
//! the left foot is its exact mirror (y -> -y, triangle winding flipped). The lowest sole point
//! is at z = 0. Triangles are counter-clockwise seen from outside: `(b - a) x (c - a)` points out
//! of the foot, so down on the plantar surface.
//!
//! The seed model (seed 000_fd93c816cbd773c1.txt, section 2.2) used a CT-derived sole of 1920 foot
//! and 848 toes triangles whose contact triangles averaged 0.20 +- 0.13 cm2; this sole is drawn
//! to about the same (1909 + 802, contact 0.18 +- 0.11 cm2 at refinement 1): a Delaunay plantar
//! patch (graded finer under the heads and toes) plus a rounded edge wrapping up the sides (heel
//! cup 26 mm high), meshed finer across than along. Like the seed's, one reference sole (0.27 m x
//! 0.10 m) is scaled to each foot, so every size has the same triangles at the same anatomical
//! places.

mod build;
mod outline;

pub use outline::{contains as ring_contains, ring_distance};
mod relief;
mod shape;
mod warp;

use glam::{DQuat, DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::geometry::TriMesh;

use relief::{Anatomy, REFERENCE_LENGTH_M, REFERENCE_WIDTH_M};
pub use shape::ReliefMap;
pub use warp::OutlineWarp;

/// Which foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Left foot: medial is -y in the foot frame.
    Left,
    /// Right foot: medial is +y in the foot frame.
    Right,
}

/// The rigid segment an element moves with (seed 000 section 2.2: 'foot mesh' and 'toes mesh').
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Segment {
    /// Calcaneus to metatarsal heads.
    Foot,
    /// Phalanges, distal of the MTP hinge.
    Toes,
}

/// Plantar region, for regional stiffness (seed 003 Table 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Region {
    /// Plantar heel pad.
    Heel,
    /// Midfoot (arch); seed 003's "rest".
    Midfoot,
    /// Metatarsal heads.
    Forefoot,
    /// Toes.
    Toes,
}

/// The three subareas of seed 000_fd93c816cbd773c1.txt (section 2.4, Fig. 3a, after Sawacha
/// et al. 2012) that plantar pressure is reported over; the toes belong to the forefoot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Subarea {
    /// Behind the malleoli (the heel).
    Hindfoot,
    /// Between the malleoli and the metatarsal heads (the arch).
    Midfoot,
    /// The metatarsal heads and the toes.
    Forefoot,
}

impl Subarea {
    /// The subarea a sole region lies in.
    #[must_use]
    pub fn of(region: Region) -> Self {
        match region {
            Region::Heel => Self::Hindfoot,
            Region::Midfoot => Self::Midfoot,
            Region::Forefoot | Region::Toes => Self::Forefoot,
        }
    }
}

/// Finer plantar region, for masks (the usual ten-region plantar pressure masks).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FineRegion {
    /// Medial half of the heel.
    MedialHeel,
    /// Lateral half of the heel.
    LateralHeel,
    /// Midfoot.
    Midfoot,
    /// Under the first metatarsal head.
    Mth1,
    /// Under the second metatarsal head.
    Mth2,
    /// Under the third metatarsal head.
    Mth3,
    /// Under the fourth metatarsal head.
    Mth4,
    /// Under the fifth metatarsal head.
    Mth5,
    /// Hallux.
    Hallux,
    /// Toes two to five.
    LesserToes,
}

impl FineRegion {
    /// Every fine region, heel to toes (medial before lateral).
    pub const ALL: [Self; 10] = [
        Self::MedialHeel,
        Self::LateralHeel,
        Self::Midfoot,
        Self::Mth1,
        Self::Mth2,
        Self::Mth3,
        Self::Mth4,
        Self::Mth5,
        Self::Hallux,
        Self::LesserToes,
    ];

    /// The coarse region this fine region lies in.
    #[must_use]
    pub fn region(self) -> Region {
        match self {
            Self::MedialHeel | Self::LateralHeel => Region::Heel,
            Self::Midfoot => Region::Midfoot,
            Self::Mth1 | Self::Mth2 | Self::Mth3 | Self::Mth4 | Self::Mth5 => Region::Forefoot,
            Self::Hallux | Self::LesserToes => Region::Toes,
        }
    }
}

/// Target edge length on the heel and midfoot of the reference (0.27 m) sole at refinement 1,
/// m: gives the seed's triangle counts (seed 000 section 2.2). Other sizes are the reference
/// sole scaled, as the seed scaled its mesh with the model, so they have the same triangles.
pub const REFERENCE_EDGE_LENGTH_M: f64 = 0.0081;

/// How deep a flat foot is pressed into the ground when counting "contact" triangles, m: about
/// a fifth of the 18 mm heel pad. Chosen, not measured: with it the default sole's contact
/// outline matches the MUN104 mean footprint at 5 % of its peak (IoU 0.83, see
/// `tests/sole_footprint_mun104.rs`).
pub const FLAT_FOOT_CONTACT_DEPTH_M: f64 = 0.004;

/// Parameters of the parametric sole.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoleParams {
    /// Which foot.
    pub side: Side,
    /// Heel to longest toe, m.
    pub foot_length_m: f64,
    /// Widest forefoot breadth (across the long axis), m.
    pub foot_width_m: f64,
    /// Mesh refinement: edges are `refinement` times shorter than the seed-like default (about
    /// `refinement^2` times the triangles); 1 gives the seed's counts. See
    /// [`SoleParams::edge_length_m`].
    pub refinement: f64,
}

impl SoleParams {
    /// Parameters with the seed-000 resolution for a foot of the given size.
    #[must_use]
    pub fn new(side: Side, foot_length_m: f64, foot_width_m: f64) -> Self {
        Self {
            side,
            foot_length_m,
            foot_width_m,
            refinement: 1.0,
        }
    }

    /// The same parameters with edges `factor` times shorter (about `factor^2` times as many
    /// triangles).
    #[must_use]
    pub fn refined(mut self, factor: f64) -> Self {
        self.refinement *= factor;
        self
    }

    /// Target triangle edge length on the heel and midfoot, m (15 % finer under the heads, and
    /// finer across the rounded edge): [`REFERENCE_EDGE_LENGTH_M`] scaled with the foot length
    /// and divided by the refinement.
    #[must_use]
    pub fn edge_length_m(&self) -> f64 {
        REFERENCE_EDGE_LENGTH_M * self.foot_length_m / REFERENCE_LENGTH_M / self.refinement
    }

    /// Checks the ranges `SoleMesh::generate` accepts.
    ///
    /// # Errors
    /// [`InputError::Parameter`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), InputError> {
        let length = self.foot_length_m;
        if !(0.10..=0.40).contains(&length) {
            return Err(InputError::Parameter {
                name: "foot_length_m",
                value: length,
                expected: "a foot length between 0.10 and 0.40 m",
            });
        }
        let ratio = self.foot_width_m / length;
        if !(0.28..=0.50).contains(&ratio) {
            return Err(InputError::Parameter {
                name: "foot_width_m",
                value: self.foot_width_m,
                expected: "a width between 0.28 and 0.50 times the foot length",
            });
        }
        if !(0.4..=8.0).contains(&self.refinement) {
            return Err(InputError::Parameter {
                name: "refinement",
                value: self.refinement,
                expected:
                    "a refinement between 0.4 (coarse, about 450 triangles) and 8 (about 170 000)",
            });
        }
        Ok(())
    }
}

impl Default for SoleParams {
    /// A right foot of 0.27 m x 0.10 m at the seed resolution.
    fn default() -> Self {
        Self::new(Side::Right, 0.27, 0.10)
    }
}

/// Anatomical landmarks in the foot frame, m.
///
/// Placed at typical adult proportions of the reference foot (not measured): calcaneus on the
/// posterior heel 12 % of the length up; medial malleolus at (21 %, 24 % of the width, 28 %),
/// lateral at (17 %, -26 %, 24 %), lateral lower and further back; head centres at hinge height;
/// the hallux tip 2 mm inside the outline's front, 20 mm up (y signs for the right foot).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Landmarks {
    /// Posterior calcaneus marker.
    pub calcaneus: DVec3,
    /// Medial malleolus.
    pub medial_malleolus: DVec3,
    /// Lateral malleolus.
    pub lateral_malleolus: DVec3,
    /// First metatarsal head (centre, at hinge height).
    pub mth1: DVec3,
    /// Fifth metatarsal head (centre, at hinge height).
    pub mth5: DVec3,
    /// Hallux tip.
    pub toe: DVec3,
}

/// A generated sole: mesh plus per-triangle attributes, all in the foot frame.
#[derive(Clone, Debug)]
pub struct SoleMesh {
    /// Triangles of both segments, m, outward normals towards the ground.
    pub mesh: TriMesh,
    /// Segment of each triangle.
    pub segment: Vec<Segment>,
    /// Region of each triangle.
    pub region: Vec<Region>,
    /// Fine region of each triangle.
    pub fine_region: Vec<FineRegion>,
    /// True for the triangles of the rounded edge that wraps up the sides; false for the
    /// plantar patch.
    pub rounded_edge: Vec<bool>,
    /// Soft-tissue thickness under each triangle, m.
    pub tissue_thickness_m: Vec<f64>,
    /// Which foot.
    pub side: Side,
    /// A point on the MTP hinge axis, m.
    pub mtp_axis_point: DVec3,
    /// Unit direction of the MTP hinge axis; positive rotation about it dorsiflexes the toes.
    pub mtp_axis_direction: DVec3,
    /// Landmarks, m.
    pub landmarks: Landmarks,
    /// Plan-view outline of the sole (its projection on z = 0), m, counter-clockwise seen from
    /// above.
    pub outline: Vec<DVec2>,
    /// Parameters it was generated from.
    pub params: SoleParams,
}

/// A closed (watertight) body around sole triangles, as OpenSim's ElasticFoundationForce needs.
#[derive(Clone, Debug)]
pub struct ClosedBody {
    /// The closed mesh, m; its first `sole_triangles.len()` triangles are sole triangles, the
    /// rest a vertical wall and a flat lid above the sole that never touch the ground.
    pub mesh: TriMesh,
    /// For each of the first triangles of `mesh`, its index in [`SoleMesh::mesh`].
    pub sole_triangles: Vec<usize>,
}

/// Clearance of the flat lid of a closed body above the highest sole point, m.
const LID_CLEARANCE_M: f64 = 0.01;

impl SoleMesh {
    /// Generates the sole for `params`.
    ///
    /// # Errors
    /// [`InputError::Parameter`] when a parameter is outside [`SoleParams::validate`]'s ranges.
    pub fn generate(params: &SoleParams) -> Result<Self, InputError> {
        params.validate()?;
        // Built at the reference size and scaled (x by length, y by width, z by length), as the
        // seed scaled its mesh with the model (seed 000 section 2.2): every size has the same
        // triangles, each at the same anatomical place.
        let anatomy = Anatomy::new(REFERENCE_LENGTH_M, REFERENCE_WIDTH_M);
        let scale = DVec3::new(
            params.foot_length_m / REFERENCE_LENGTH_M,
            params.foot_width_m / REFERENCE_WIDTH_M,
            params.foot_length_m / REFERENCE_LENGTH_M,
        );
        let reference_edge_m = REFERENCE_EDGE_LENGTH_M / params.refinement;
        let surface =
            build::build(&anatomy, reference_edge_m).map_err(|e| InputError::Parameter {
                name: "refinement",
                value: params.refinement,
                expected: e.0,
            })?;
        let n = surface.triangles.len();
        let mut region = Vec::with_capacity(n);
        let mut fine_region = Vec::with_capacity(n);
        let mut tissue_thickness_m = Vec::with_capacity(n);
        for (t, seg) in surface.triangles.iter().zip(&surface.segment) {
            let c = t
                .iter()
                .map(|&v| surface.positions[v as usize].truncate())
                .sum::<DVec2>()
                / 3.0
                + DVec2::new(surface.x_shift_m, 0.0);
            let (r, f) = anatomy.regions(c, *seg);
            region.push(r);
            fine_region.push(f);
            tissue_thickness_m.push(anatomy.tissue_thickness_m(c) * scale.z);
        }
        let (l, w) = (REFERENCE_LENGTH_M, REFERENCE_WIDTH_M);
        let back = DVec3::new(surface.x_shift_m, 0.0, 0.0);
        let [h1, h5] = anatomy.hinge().map(|h| DVec3::from_array(h) - back);
        let tip = surface
            .outline
            .iter()
            .copied()
            .fold(
                surface.outline[0],
                |best, p| if p.x > best.x { p } else { best },
            );
        let landmarks = Landmarks {
            calcaneus: DVec3::new(0.01 * l, 0.0, 0.12 * l),
            medial_malleolus: DVec3::new(0.21 * l, 0.24 * w, 0.28 * l),
            lateral_malleolus: DVec3::new(0.17 * l, -0.26 * w, 0.24 * l),
            mth1: h1,
            mth5: h5,
            toe: DVec3::new(tip.x - 0.002, tip.y, 0.02),
        };
        let landmarks = Landmarks {
            calcaneus: landmarks.calcaneus * scale,
            medial_malleolus: landmarks.medial_malleolus * scale,
            lateral_malleolus: landmarks.lateral_malleolus * scale,
            mth1: landmarks.mth1 * scale,
            mth5: landmarks.mth5 * scale,
            toe: landmarks.toe * scale,
        };
        let positions = surface.positions.iter().map(|p| *p * scale).collect();
        let outline = surface
            .outline
            .iter()
            .map(|p| *p * scale.truncate())
            .collect();
        let (h1, h5) = (h1 * scale, h5 * scale);
        let mut sole = Self {
            mesh: TriMesh::new(positions, surface.triangles),
            segment: surface.segment,
            region,
            fine_region,
            rounded_edge: surface.rounded_edge,
            tissue_thickness_m,
            side: Side::Right,
            mtp_axis_point: h1,
            mtp_axis_direction: (h5 - h1).normalize(),
            landmarks,
            outline,
            params: params.clone(),
        };
        if params.side == Side::Left {
            sole.mirror();
        }
        Ok(sole)
    }

    /// Turns the right sole into the left one: y -> -y, windings flipped, the hinge direction
    /// negated so that positive rotation still dorsiflexes (a mirror flips axial vectors).
    fn mirror(&mut self) {
        let m = |p: DVec3| DVec3::new(p.x, -p.y, p.z);
        for p in &mut self.mesh.positions {
            *p = m(*p);
        }
        for t in &mut self.mesh.triangles {
            t.swap(1, 2);
        }
        let lm = &mut self.landmarks;
        for p in [
            &mut lm.calcaneus,
            &mut lm.medial_malleolus,
            &mut lm.lateral_malleolus,
            &mut lm.mth1,
            &mut lm.mth5,
            &mut lm.toe,
        ] {
            *p = m(*p);
        }
        self.mtp_axis_point = m(self.mtp_axis_point);
        self.mtp_axis_direction = -m(self.mtp_axis_direction);
        self.outline = self
            .outline
            .iter()
            .rev()
            .map(|p| DVec2::new(p.x, -p.y))
            .collect();
        self.side = Side::Left;
    }

    /// Pose of the toes segment for an MTP angle (rad, positive = dorsiflexion, toes tip up):
    /// a toes-frame point `p` is at `q * p + t` in the foot frame. The toes frame coincides with
    /// the foot frame at angle 0.
    #[must_use]
    pub fn toes_transform(&self, mtp_angle_rad: f64) -> (DQuat, DVec3) {
        let q = DQuat::from_axis_angle(self.mtp_axis_direction, mtp_angle_rad);
        (q, self.mtp_axis_point - q * self.mtp_axis_point)
    }

    /// Indices of the triangles on `segment`, ascending.
    #[must_use]
    pub fn segment_triangles(&self, segment: Segment) -> Vec<usize> {
        (0..self.segment.len())
            .filter(|&i| self.segment[i] == segment)
            .collect()
    }

    /// Indices of the triangles a flat foot pressed `depth_m` into the ground touches (centroid
    /// below `depth_m`), ascending.
    #[must_use]
    pub fn contact_triangles(&self, depth_m: f64) -> Vec<usize> {
        (0..self.mesh.len())
            .filter(|&i| self.mesh.centroid(i).z < depth_m)
            .collect()
    }

    /// The whole sole (both segments) closed by a wall and a flat lid above it.
    #[must_use]
    pub fn closed_body(&self) -> ClosedBody {
        self.close((0..self.mesh.len()).collect())
    }

    /// One segment's sole triangles closed by a wall and a flat lid: one closed mesh per body,
    /// as OpenSim attaches one ElasticFoundationForce mesh to each of calcn and toes.
    #[must_use]
    pub fn closed_segment(&self, segment: Segment) -> ClosedBody {
        self.close(self.segment_triangles(segment))
    }

    /// Closes the surface made of `sole` triangles: a lid is the same triangles lifted to a flat
    /// height and reversed (the sole is a height field over its plan, so its plan triangulation
    /// tiles the lid), and a vertical wall joins each boundary edge to its lifted copy.
    fn close(&self, sole: Vec<usize>) -> ClosedBody {
        let mut local = vec![u32::MAX; self.mesh.positions.len()];
        let mut positions = Vec::new();
        let mut triangles = Vec::with_capacity(sole.len() * 2 + 256);
        for &i in &sole {
            let t = self.mesh.triangles[i].map(|v| {
                let slot = &mut local[v as usize];
                if *slot == u32::MAX {
                    *slot = positions.len() as u32;
                    positions.push(self.mesh.positions[v as usize]);
                }
                *slot
            });
            triangles.push(t);
        }
        let count = positions.len() as u32;
        let top = positions.iter().fold(0.0f64, |m, p| m.max(p.z)) + LID_CLEARANCE_M;
        let lifted: Vec<DVec3> = positions
            .iter()
            .map(|p| DVec3::new(p.x, p.y, top))
            .collect();
        positions.extend(lifted);
        for k in 0..sole.len() {
            let [a, b, c] = triangles[k];
            triangles.push([a + count, c + count, b + count]);
        }
        // Boundary edges: directed edges whose reverse no sole triangle has.
        let mut directed = std::collections::HashSet::with_capacity(sole.len() * 3);
        for t in &triangles[..sole.len()] {
            for k in 0..3 {
                directed.insert((t[k], t[(k + 1) % 3]));
            }
        }
        let mut boundary: Vec<(u32, u32)> = directed
            .iter()
            .copied()
            .filter(|&(a, b)| !directed.contains(&(b, a)))
            .collect();
        boundary.sort_unstable();
        for (a, b) in boundary {
            triangles.push([b, a, a + count]);
            triangles.push([b, a + count, b + count]);
        }
        ClosedBody {
            mesh: TriMesh::new(positions, triangles),
            sole_triangles: sole,
        }
    }
}
