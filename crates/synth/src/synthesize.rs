//! From a truth model to a measured trial: simulate, rasterise, resample, read, record.

use serde::{Deserialize, Serialize};
use stancelab_core::geometry::{ContactElements, Region, SoleMesh};
use stancelab_core::laws::{ContactModel, NormalLaw};
use stancelab_core::raster::{rasterize_stance, resample_frames, OutsideSpan};
use stancelab_core::solve::{
    simulate_sole_stance, thickness_factors, PerElement, StanceResult, TiltPivot,
};
use stancelab_trial::{
    AnteriorDirection, GridPlacement, MeasuredPressure, Provenance, SensorLayout, Subject, Trial,
};

use crate::error::SynthError;
use crate::record;
use crate::rng::Rng;
use crate::subarea::{cell_subareas, outline_mask, subarea_peaks, Subarea, SubareaPeaks};
use crate::truth::{HiddenEffects, TruthModel};

/// A value per plantar region.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RegionValues {
    /// Heel.
    pub heel: f64,
    /// Midfoot.
    pub midfoot: f64,
    /// Metatarsal heads.
    pub forefoot: f64,
    /// Toes.
    pub toes: f64,
}

/// Per-frame totals and stance peaks of a series of maps at the sensor times.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MapSummary {
    /// Total force on the grid per frame (sum of pressure x cell area over sensors), N.
    pub force_n: Vec<f64>,
    /// Largest cell pressure per frame, Pa.
    pub peak_pressure_pa: Vec<f64>,
    /// Largest cell pressure over the stance per subarea (seed 000 Table 1), Pa.
    pub peaks: SubareaPeaks,
}

/// What the synthetic trial really was: the model, the seed and the noiseless maps' summary.
/// Kept apart from the [`Trial`] (write it with [`truth_json`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// The truth model.
    pub model: TruthModel,
    /// The noise seed.
    pub seed: u64,
    /// Area-weighted mean stiffness per unit area of each region's elements, Pa/m (linear law
    /// only).
    pub region_stiffness_pa_per_m: Option<RegionValues>,
    /// Sensor frame times, s.
    pub t_s: Vec<f64>,
    /// Sum of the element normal forces at each sensor time (linear in time between simulated
    /// frames), N: what a perfect sensor covering the foot reads.
    pub element_force_n: Vec<f64>,
    /// Largest force of any simulated frame that fell off the grid, N (0 when the grid
    /// covers the foot).
    pub max_force_off_grid_n: f64,
    /// The noiseless maps (rasterised and interpolated, before blur, noise, threshold,
    /// saturation and mask).
    pub noiseless: MapSummary,
    /// The maps as read (with every sensor effect), in `f64` before storage as `f32`.
    pub measured: MapSummary,
    /// Effects hidden beyond the model ([`crate::synthesize_hidden`]; none otherwise).
    #[serde(default)]
    pub hidden: HiddenEffects,
}

/// Everything [`synthesize_detailed`] makes.
#[derive(Clone, Debug)]
pub struct Synthesis {
    /// The measured trial.
    pub trial: Trial,
    /// The truth.
    pub truth: Truth,
    /// The truth simulation, with per-element series, at the simulated frames.
    pub stance: StanceResult,
    /// Noiseless maps at the sensor times, Pa, frames x rows x cols row-major.
    pub noiseless_pa: Vec<f64>,
    /// Readings at the sensor times, Pa, frames x rows x cols (the trial's frames before `f32`).
    pub reading_pa: Vec<f64>,
}

/// Serialises the truth as pretty JSON (the separate truth output of a synthetic trial).
#[must_use]
pub fn truth_json(truth: &Truth) -> String {
    // Serialising plain structs with string keys cannot fail; say so if it ever does.
    serde_json::to_string_pretty(truth)
        .unwrap_or_else(|e| format!("{{\"error\": \"truth could not be serialised: {e}\"}}"))
}

/// Synthesises a measured trial and its truth. See [`synthesize_detailed`].
///
/// # Errors
/// As [`synthesize_detailed`].
pub fn synthesize(model: &TruthModel, seed: u64) -> Result<(Trial, Truth), SynthError> {
    let s = synthesize_detailed(model, seed)?;
    Ok((s.trial, s.truth))
}

/// Synthesises a measured trial whose truth is known.
///
/// # Behavior
/// 1. Generates the sole, binds the law with the stiffness map, and simulates the walking
///    stance load-driven (the synthetic walking loads drive height, pitch and roll; seed 000
///    section 2.2 drives its contact model by tracked motion) keeping every element's force.
/// 2. Rasterises each simulated frame by exact area overlap onto the sensor grid (force
///    preserving), and interpolates the maps linearly in time to the sensor's frame times.
/// 3. Reads each frame through the [`crate::SensorModel`] (blur, noise from `seed`, clip,
///    threshold, saturation, mask).
/// 4. Records a [`Trial`]: subject (size, mass, side), the pressure recording, a force plate
///    with the truth's ground reaction force and centre of pressure, foot markers from the
///    solved kinematics and the sole landmarks, and the stance events. Nothing else of the truth
///    (law, stiffness, sensor noise) goes into the trial.
///
/// The same model and seed give the same trial, bit for bit.
///
/// # Errors
/// [`SynthError`] for a bad truth or sensor model.
pub fn synthesize_detailed(model: &TruthModel, seed: u64) -> Result<Synthesis, SynthError> {
    synthesize_hidden(model, &HiddenEffects::default(), seed)
}

/// [`synthesize_detailed`] with [`HiddenEffects`] in the truth simulation: thickness-following
/// stiffness, a contact geometry offset from the foot, extra toe flexion. The markers are
/// recorded from the foot without the offset and the extra flexion, so the trial does not show
/// them.
///
/// # Errors
/// As [`synthesize_detailed`]; [`SynthError::Parameter`] for a non-finite hidden parameter.
pub fn synthesize_hidden(
    model: &TruthModel,
    hidden: &HiddenEffects,
    seed: u64,
) -> Result<Synthesis, SynthError> {
    model.validate()?;
    hidden_check(hidden)?;
    let mut sole = SoleMesh::generate(&model.foot.sole_params())?;
    if let Some(warp) = &hidden.outline {
        sole = sole.with_outline(warp);
    }
    if let Some(relief) = &hidden.relief {
        sole = sole.with_relief(relief);
    }
    let elements = ContactElements::from_sole(&sole)?;
    let mut props = model.stiffness.element_properties(&model.law, &sole)?;
    if let Some(beta) = hidden.thickness_exponent {
        let factor = thickness_factors(&sole, beta);
        match props.stiffness_pa_per_m.as_mut() {
            Some(k) => k.iter_mut().zip(&factor).for_each(|(k, f)| *k *= f),
            None => {
                let scale = props
                    .force_scale
                    .get_or_insert_with(|| vec![1.0; factor.len()]);
                scale.iter_mut().zip(&factor).for_each(|(s, f)| *s *= f);
            }
        }
    }
    let contact = ContactModel::new(model.law, model.friction, &elements, &props)?;
    let mut loads = model.walking.load_frames(&sole);
    for load in &mut loads {
        if let Some([x, y, yaw]) = hidden.geometry_offset {
            load.offset_contact_geometry(x, y, yaw);
        }
        if let Some(extra) = hidden.extra_mtp_rad {
            load.raise_mtp(extra);
        }
    }
    // The truth's foot keeps the horizontal position of its prescribed roll-over (the poses its
    // markers are drawn from): its tilts turn about the foot origin.
    let stance = simulate_sole_stance(
        &contact,
        &sole,
        &elements,
        &loads,
        TiltPivot::FootOrigin,
        PerElement::Keep,
    )?;
    let series = stance
        .elements
        .as_ref()
        .ok_or(SynthError::NoElementSeries)?;
    let sensor = &model.sensor;
    let grid = sensor.grid();
    let cells = grid.len();

    // Noiseless maps of the simulated frames, resampled to the sensor's times (a sensor time
    // past the last simulated frame reads the last one).
    let simulated = rasterize_stance(&sole, &stance, &grid)?;
    let max_off_grid = simulated
        .force_outside_n
        .iter()
        .fold(0.0f64, |m, f| m.max(*f));
    let t_s = sensor.sample_times(model.walking.duration_s);
    let noiseless = resample_frames(
        &simulated.maps_pa,
        cells,
        &stance.t_s,
        &t_s,
        OutsideSpan::Hold,
    );
    let element_force_n = resample_frames(
        &simulated.element_force_n,
        1,
        &stance.t_s,
        &t_s,
        OutsideSpan::Hold,
    );

    // Read through the sensor.
    let mask = if sensor.insole_mask {
        outline_mask(&sole, &grid)
    } else {
        vec![true; cells]
    };
    let mut reading = noiseless.clone();
    let mut rng = Rng::new(seed);
    let mut scratch = Vec::new();
    for frame in reading.chunks_exact_mut(cells) {
        sensor.read_frame(frame, &mask, &mut rng, &mut scratch);
    }

    let footprint = cell_subareas(&sole, &grid);
    let subareas: Vec<Option<Subarea>> = footprint
        .iter()
        .copied()
        .zip(&mask)
        .map(|(s, &m)| s.filter(|_| m))
        .collect();
    let all_mask = vec![true; cells];
    let truth = Truth {
        model: model.clone(),
        seed,
        region_stiffness_pa_per_m: region_stiffness(&model.law, &sole, &elements, &props),
        t_s: t_s.clone(),
        element_force_n,
        max_force_off_grid_n: max_off_grid,
        noiseless: summarise(&noiseless, &all_mask, grid.cell_area_m2(), &footprint),
        measured: summarise(&reading, &mask, grid.cell_area_m2(), &subareas),
        hidden: hidden.clone(),
    };
    let seen = without_hidden(&stance, hidden);
    let trial = record_trial(model, &sole, &seen, &series.normal_n, &reading, mask)?;
    Ok(Synthesis {
        trial,
        truth,
        stance,
        noiseless_pa: noiseless,
        reading_pa: reading,
    })
}

fn summarise(
    maps_pa: &[f64],
    mask: &[bool],
    cell_area_m2: f64,
    subareas: &[Option<Subarea>],
) -> MapSummary {
    let cells = mask.len().max(1);
    let mut out = MapSummary {
        peaks: subarea_peaks(maps_pa, subareas),
        ..MapSummary::default()
    };
    for frame in maps_pa.chunks_exact(cells) {
        let inside = frame.iter().zip(mask).filter(|(_, &m)| m).map(|(p, _)| *p);
        out.force_n.push(inside.clone().sum::<f64>() * cell_area_m2);
        out.peak_pressure_pa.push(inside.fold(0.0, f64::max));
    }
    out
}

fn region_stiffness(
    law: &NormalLaw,
    sole: &SoleMesh,
    elements: &ContactElements,
    props: &stancelab_core::laws::ElementProperties,
) -> Option<RegionValues> {
    if !matches!(law, NormalLaw::Linear(_)) {
        return None;
    }
    let k = props.stiffness_pa_per_m.as_ref()?;
    let mut sums = [(0.0, 0.0); 4];
    for ((r, k), a) in sole.region.iter().zip(k).zip(elements.areas_m2()) {
        let slot = match r {
            Region::Heel => 0,
            Region::Midfoot => 1,
            Region::Forefoot => 2,
            Region::Toes => 3,
        };
        sums[slot].0 += k * a;
        sums[slot].1 += a;
    }
    let mean = |(ka, a): (f64, f64)| if a > 0.0 { ka / a } else { 0.0 };
    Some(RegionValues {
        heel: mean(sums[0]),
        midfoot: mean(sums[1]),
        forefoot: mean(sums[2]),
        toes: mean(sums[3]),
    })
}

fn record_trial(
    model: &TruthModel,
    sole: &SoleMesh,
    stance: &StanceResult,
    normal_n: &[f64],
    reading_pa: &[f64],
    mask: Vec<bool>,
) -> Result<Trial, SynthError> {
    let sensor = &model.sensor;
    let side = model.foot.side;
    // The grid direction closest to the lab's anterior (+x), which is (cos, -sin) in the grid.
    let (sin, cos) = libm::sincos(sensor.grid.angle_rad);
    let anterior = if cos.abs() >= sin.abs() {
        if cos >= 0.0 {
            AnteriorDirection::PlusX
        } else {
            AnteriorDirection::MinusX
        }
    } else if sin >= 0.0 {
        AnteriorDirection::MinusY
    } else {
        AnteriorDirection::PlusY
    };
    let pressure = MeasuredPressure {
        rows: sensor.grid.rows,
        cols: sensor.grid.cols,
        layout: SensorLayout::Grid {
            row_pitch_m: sensor.grid.row_pitch_m,
            col_pitch_m: sensor.grid.col_pitch_m,
            sensor_area_m2: sensor.grid.row_pitch_m * sensor.grid.col_pitch_m,
        },
        placement: GridPlacement {
            origin_m: sensor.grid.origin_m.to_array(),
            angle_rad: sensor.grid.angle_rad,
            anterior,
        },
        rate_hz: sensor.rate_hz,
        start_time_s: 0.0,
        frames_pa: reading_pa.iter().map(|&p| p as f32).collect(),
        mask,
        original_units: "Pa".to_owned(),
        foot: Some(side),
    };
    let markers = record::markers(sole, stance);
    let events = record::events(sole, stance, normal_n, &markers);
    let mut provenance = Provenance::new(
        &format!("synthetic:{}", model.subject.id),
        "stancelab-synth",
    );
    provenance.importer_version =
        concat!(env!("CARGO_PKG_NAME"), " ", env!("CARGO_PKG_VERSION")).to_owned();
    provenance.notes.push(
        "synthetic trial: simulated pressure, loads and markers; the truth is kept apart"
            .to_owned(),
    );
    let trial = Trial {
        subject: Some(Subject {
            id: model.subject.id.clone(),
            group: model.subject.group.clone(),
            body_mass_kg: Some(model.walking.body_mass_kg),
            foot_length_m: Some(model.foot.foot_length_m),
            foot_width_m: Some(model.foot.foot_width_m),
            side: Some(side),
        }),
        pressure: vec![pressure],
        force_plates: vec![record::force_plate(stance)],
        markers: Some(markers),
        events: vec![events],
        provenance: vec![provenance],
    };
    trial.validate()?;
    Ok(trial)
}

fn hidden_check(hidden: &HiddenEffects) -> Result<(), SynthError> {
    let values = hidden
        .thickness_exponent
        .into_iter()
        .chain(hidden.geometry_offset.into_iter().flatten())
        .chain(hidden.extra_mtp_rad);
    if let Some(relief) = &hidden.relief {
        relief.validate().map_err(|_| {
            crate::error::parameter(
                "hidden relief",
                f64::NAN,
                "a relief raster within +-0.02 m (ReliefMap::validate)",
            )
        })?;
    }
    if let Some(warp) = &hidden.outline {
        warp.validate().map_err(|_| {
            crate::error::parameter(
                "hidden outline",
                f64::NAN,
                "an outline warp with scales within 0.5-2 and shifts within +-0.03 m (OutlineWarp::validate)",
            )
        })?;
    }
    for v in values {
        if !v.is_finite() {
            return Err(crate::error::parameter(
                "hidden",
                v,
                "finite hidden-effect parameters",
            ));
        }
    }
    Ok(())
}

/// The stance as the markers see it: the foot without the geometry offset and the toes without
/// the extra flexion (the loads, plate and maps keep them).
fn without_hidden(stance: &StanceResult, hidden: &HiddenEffects) -> StanceResult {
    let mut seen = stance.clone();
    for k in &mut seen.kinematics {
        if let Some([x, y, yaw]) = hidden.geometry_offset {
            let q = (k.foot.orientation * glam::DQuat::from_rotation_z(-yaw)).normalize();
            k.foot.position_m -= q * glam::DVec3::new(x, y, 0.0);
            k.foot.orientation = q;
        }
        if let Some(extra) = hidden.extra_mtp_rad {
            k.mtp_angle_rad -= extra;
        }
    }
    seen
}
