//! The results document's types: exactly what `crates/results/RESULTS.md` describes, in SI
//! units. Arrays follow the README's conventions: meshes are flat (`[x0, y0, z0, x1, ...]`,
//! zero-based index triples), maps are row-major `rows x cols`, one array per frame.

use serde::{Deserialize, Serialize};
use stancelab_compare::{StanceInstants, StanceInterval};
use stancelab_core::geometry::{Segment, Side};

/// The value of [`ResultsDocument::format`].
pub const FORMAT: &str = "stancelab-results";

/// The schema version this crate writes; readers reject any other.
pub const VERSION: u32 = 1;

/// One simulated stance of one trial with the measurement it is compared with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultsDocument {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`] for this crate.
    pub version: u32,
    /// Units of every number (always SI: m, s, N, Pa, rad).
    pub units: Units,
    /// Where the data came from.
    pub trial: TrialSection,
    /// The model, as `ModelConfig` JSON (pipeline crate) plus its short `name`.
    pub model: ModelSection,
    /// The simulated sole in the foot frame: the parametric sole with the model's personal
    /// relief added when it has one.
    pub sole: SoleSection,
    /// The exported simulation frames: times, poses, element pressure, forces.
    pub simulation: SimulationSection,
    /// The measured maps of the stance with their grid, and the simulated maps on that grid.
    pub maps: MapsSection,
    /// Gait instants of the stance (seed 000: IC, LR, MS, PO).
    pub instants: Vec<InstantEntry>,
    /// The ankle view, when it was computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ankle: Option<AnkleSection>,
}

/// Units of the document: fixed SI, stated so a reader need not guess.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Units {
    /// `m`.
    pub length: String,
    /// `s`.
    pub time: String,
    /// `N`.
    pub force: String,
    /// `Pa`.
    pub pressure: String,
    /// `rad`.
    pub angle: String,
}

impl Default for Units {
    fn default() -> Self {
        Self {
            length: "m".into(),
            time: "s".into(),
            force: "N".into(),
            pressure: "Pa".into(),
            angle: "rad".into(),
        }
    }
}

/// Which trial, subject and stance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialSection {
    /// The trial file as given.
    pub file: String,
    /// Subject id (the file stem when the trial names none).
    pub subject: String,
    /// Which foot.
    pub side: Side,
    /// Index of the stance among those detected (0-based).
    pub stance_index: usize,
    /// The stance, as samples and times of the measured series.
    pub stance: StanceInterval,
    /// `force_plate` or `pressure`: what drove the simulation.
    pub drive: String,
    /// `markers` or `footprint`: how the foot frame was found.
    pub registration: String,
    /// Why data present in the trial was not used.
    pub notes: Vec<String>,
}

/// The model configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSection {
    /// Short name for menus and tables (`dem`, `dem_regional`, `neptune`, `hyperelastic`).
    pub name: String,
    /// The full configuration (the pipeline's `ModelConfig` JSON, with its `relief` when the
    /// model has one).
    pub config: serde_json::Value,
}

/// The sole mesh, split so every vertex belongs to one segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoleSection {
    /// The segment names, in the order [`SoleSection::triangle_segment`] indexes them:
    /// `["foot", "toes"]`.
    pub segments: Vec<Segment>,
    /// Vertex positions in the foot frame at zero MTP angle, m, flat `[x0, y0, z0, ...]`.
    pub positions_m: Vec<f64>,
    /// Zero-based vertex indices, flat triples, counter-clockwise seen from the ground.
    pub triangles: Vec<u32>,
    /// Segment index (into `segments`) of each triangle; the element index is the triangle
    /// index.
    pub triangle_segment: Vec<u8>,
    /// Segment index of each vertex (a triangle's vertices all share its segment).
    pub vertex_segment: Vec<u8>,
    /// Area of each triangle (element), m2.
    pub triangle_area_m2: Vec<f64>,
}

/// The pose of one segment over the exported frames.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentTrack {
    /// Segment origin in the lab per frame, m, `[x, y, z]`.
    pub position_m: Vec<[f64; 3]>,
    /// Segment-to-lab unit quaternion per frame, `[w, x, y, z]` (a point p of the segment is at
    /// `q * p + position` in the lab).
    pub quaternion_wxyz: Vec<[f64; 4]>,
}

/// Poses of both segments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseTracks {
    /// The foot segment.
    pub foot: SegmentTrack,
    /// The toes segment (rotated about the MTP hinge).
    pub toes: SegmentTrack,
}

/// Total force and centre of pressure per frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceTrack {
    /// Ground reaction force on the foot per frame, N, lab `[fx, fy, fz]` (measured: vertical
    /// only, `[0, 0, fz]`).
    pub force_n: Vec<[f64; 3]>,
    /// Centre of pressure on the ground per frame, m, lab `[x, y]`; `null` without load.
    pub cop_m: Vec<Option<[f64; 2]>>,
}

/// The exported simulation frames.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationSection {
    /// Frame times, s (the simulation's frames inside the stance, evenly thinned to at most
    /// the exporter's frame limit).
    pub times_s: Vec<f64>,
    /// Segment poses per frame.
    pub poses: PoseTracks,
    /// MTP dorsiflexion per frame, rad.
    pub mtp_angle_rad: Vec<f64>,
    /// Element (triangle) pressure per frame, Pa, rounded to 1 Pa: one array of
    /// `triangle_segment.len()` per frame.
    pub pressure_pa: Vec<Vec<f64>>,
    /// The simulated totals.
    pub simulated: ForceTrack,
    /// The measured load the simulation was driven with (`trial.drive`), at the same frames.
    pub measured: ForceTrack,
}

/// Placement of the sensor grid on the ground (README, Sensor grids).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridPlacement {
    /// Cells along grid-local y.
    pub rows: usize,
    /// Cells along grid-local x.
    pub cols: usize,
    /// Cell size along grid-local y, m.
    pub row_pitch_m: f64,
    /// Cell size along grid-local x, m.
    pub col_pitch_m: f64,
    /// Lab (x, y) of the outer corner of cell (0, 0), m.
    pub origin_m: [f64; 2],
    /// Rotation of the grid-local axes from the lab axes about +z, rad.
    pub angle_rad: f64,
}

/// Measured and simulated maps on the measured grid, at the measured frame times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapsSection {
    /// The grid.
    pub grid: GridPlacement,
    /// `true` where a sensor is, row-major.
    pub sensor_mask: Vec<bool>,
    /// Times of the measured frames of the stance, s.
    pub times_s: Vec<f64>,
    /// Measured pressure per frame, Pa, row-major `rows x cols`.
    pub measured_pa: Vec<Vec<f64>>,
    /// Simulated pressure rasterised onto the grid (force-preserving), Pa, same layout.
    pub simulated_pa: Vec<Vec<f64>>,
}

/// One gait instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InstantEntry {
    /// `IC`, `LR`, `MS` or `PO`.
    pub name: String,
    /// Time, s.
    pub t_s: f64,
    /// Index into [`MapsSection::times_s`].
    pub map_frame: usize,
    /// Index into [`SimulationSection::times_s`] of the nearest simulation frame.
    pub simulation_frame: usize,
}

impl InstantEntry {
    /// The four instants of `instants` (sample indices of the measured series).
    pub(crate) fn names(instants: &StanceInstants) -> [(&'static str, usize); 4] {
        [
            ("IC", instants.initial_contact),
            ("LR", instants.loading_response),
            ("MS", instants.midstance),
            ("PO", instants.push_off),
        ]
    }
}

/// The ankle view: the talus with cartilage contact pressure at a few stance times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AnkleSection {
    /// Talus vertex positions in the foot frame, m, flat `[x0, y0, z0, ...]` (it moves with the
    /// foot segment's pose).
    pub positions_m: Vec<f64>,
    /// Zero-based vertex indices, flat triples.
    pub triangles: Vec<u32>,
    /// The time points, s.
    pub times_s: Vec<f64>,
    /// Cartilage pressure per time point, Pa: one array of `triangles.len() / 3` per time.
    pub pressure_pa: Vec<Vec<f64>>,
}
