//! Shared test inputs: a synthetic walking stance of core's default sole rasterised on a 5 mm grid, and
//! the real data files beside the repository.
#![allow(dead_code)] // each test binary uses a different subset

use glam::DVec2;
use stancelab_compare::{FloorLandmarks, FootDimensions, FootFrame, MapSeries};
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::{ContactElements, Side, SoleMesh, SoleParams};
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw,
};
use stancelab_core::raster::{rasterize, SensorGrid};
use stancelab_core::solve::{simulate_load_driven, LoadDrivenOptions, PerElement};

/// `shared/data/real/<relative>` (see SOURCES.md there).
pub fn real_data(relative: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/{relative}"))
}

/// Map pitch, m (an EMED plate's 5 mm).
pub const PITCH_M: f64 = 0.005;

/// The grid under the default stance: lab x (anterior) along columns, lab y (medial for the right foot)
/// along rows; the heel (lab origin) at grid (0.03, 0.08) m.
pub fn grid() -> SensorGrid {
    SensorGrid::aligned(32, 66, PITCH_M, PITCH_M, DVec2::new(-0.03, -0.08))
}

/// The synthetic stance: sole, its frames rasterised on [`grid`].
pub struct Synthetic {
    pub sole: SoleMesh,
    pub maps: MapSeries,
}

/// Core's default walking stance (60 frames over 0.65 s), load-driven on the default right sole with the
/// linear law of stiffness `stiffness_pa_per_m`, rasterised onto [`grid`].
pub fn synthetic(stiffness_pa_per_m: f64) -> Synthetic {
    let sole = SoleMesh::generate(&SoleParams::new(Side::Right, 0.27, 0.10)).expect("sole");
    let elements = ContactElements::from_sole(&sole).expect("elements");
    let law = NormalLaw::Linear(LinearSpringDamper {
        stiffness_pa_per_m,
        dissipation_s_per_m: 0.3,
    });
    let model = ContactModel::new(
        law,
        Friction::None,
        &elements,
        &ElementProperties::default(),
    )
    .expect("model");
    let walking = WalkingStance {
        frames: 60,
        ..WalkingStance::default()
    };
    let loads = walking.load_frames(&sole);
    let hinge = sole.hinge();
    let result = simulate_load_driven(
        &model,
        &elements,
        Some(&hinge),
        &loads,
        &LoadDrivenOptions::default(),
        PerElement::Keep,
    )
    .expect("stance");
    let series = result.elements.as_ref().expect("element series");
    let grid = grid();
    let n = series.n_elements;
    let mut frames_pa = Vec::new();
    let mut map = Vec::new();
    for (k, kin) in result.kinematics.iter().enumerate() {
        let forces = &series.normal_n[k * n..(k + 1) * n];
        rasterize(
            &sole.mesh,
            &sole.segment,
            &kin.segment_poses(Some(&hinge)),
            forces,
            &grid,
            &mut map,
        )
        .expect("raster");
        frames_pa.extend_from_slice(&map);
    }
    let rate_hz = (walking.frames - 1) as f64 / walking.duration_s;
    let maps = MapSeries::from_grid(&grid, rate_hz, 0.0, frames_pa).expect("maps");
    Synthetic { sole, maps }
}

/// The sole's markers projected on the grid: (frame, landmarks). Lab = foot frame for the flat foot
/// (heel at the origin, x anterior), so a landmark's grid position is its foot-frame xy minus the grid
/// origin.
pub fn marker_registration(sole: &SoleMesh) -> (FootFrame, FloorLandmarks) {
    let g = grid();
    let at = |p: glam::DVec3| g.to_local(p.truncate());
    let lm = &sole.landmarks;
    let frame = FootFrame::from_markers(at(lm.calcaneus), at(lm.mth1), at(lm.mth5), sole.side)
        .expect("frame");
    let landmarks = FloorLandmarks {
        medial_malleolus_m: at(lm.medial_malleolus),
        lateral_malleolus_m: at(lm.lateral_malleolus),
        mth1_m: at(lm.mth1),
        mth5_m: at(lm.mth5),
    };
    (frame, landmarks)
}

/// The sole's own size.
pub fn dims(sole: &SoleMesh) -> FootDimensions {
    FootDimensions::new(sole.params.foot_length_m, sole.params.foot_width_m).expect("dims")
}

/// Everything a comparison of the synthetic stance needs, registered from the sole's markers.
pub struct Setup {
    pub synthetic: Synthetic,
    pub frame: FootFrame,
    pub dims: FootDimensions,
    pub masks: stancelab_compare::RegionMasks,
    pub stance: stancelab_compare::StanceInterval,
    pub instants: stancelab_compare::StanceInstants,
}

/// Stance by the default thresholds on the total load, marker registration, masks, and instants from
/// the masks' hindfoot and forefoot forces.
pub fn setup(stiffness_pa_per_m: f64) -> Setup {
    use stancelab_compare::{
        area_force_series_n, detect_instants, detect_stances, Area, InstantInputs, RegionMasks,
        StanceThresholds, Subarea,
    };
    let synthetic = synthetic(stiffness_pa_per_m);
    let maps = &synthetic.maps;
    let (frame, landmarks) = marker_registration(&synthetic.sole);
    let dims = dims(&synthetic.sole);
    let masks = RegionMasks::build(maps, &frame, &dims, &landmarks).expect("masks");
    let total = area_force_series_n(maps, &masks, Area::Foot).expect("total");
    let stances = detect_stances(
        &total,
        maps.rate_hz,
        maps.start_time_s,
        &StanceThresholds::default(),
    )
    .expect("stances");
    assert_eq!(stances.len(), 1, "one synthetic stance: {stances:?}");
    let stance = stances[0];
    let hind = area_force_series_n(maps, &masks, Area::Subarea(Subarea::Hindfoot)).expect("hind");
    let fore = area_force_series_n(maps, &masks, Area::Subarea(Subarea::Forefoot)).expect("fore");
    let instants = detect_instants(
        &InstantInputs {
            total_force_n: &total,
            hindfoot_force_n: Some(&hind),
            forefoot_force_n: Some(&fore),
            foot_marker_height_m: None,
        },
        &stance,
    )
    .expect("instants");
    Setup {
        synthetic,
        frame,
        dims,
        masks,
        stance,
        instants,
    }
}
