//! The effect catalogue: physical effects a base model (seed 000 eq. 1 with a
//! uniform `k`) may be missing, each with its parameters, applied to one simulation.
//!
//! Stable names (CLI, page, tests; [`crate::Effect`] in `catalogue.rs` lists them with their
//! parameters): `damping`, `nonlinear-stiffness`, `regional-stiffness`,
//! `thickness-stiffness`, `geometry-offset`, `toe-flexion`, `sensor-blur`,
//! `sensor-saturation`. `damping` is the linear law's own dissipation `c` (seed 000 eq. 1); the
//! others are the optional fields of [`Effects`].

use serde::{Deserialize, Serialize};
use stancelab_compare::MapSeries;
use stancelab_core::geometry::{Region, SoleMesh};
use stancelab_core::laws::{LinearSpringDamper, NeptunePowerLaw, NormalLaw};
use stancelab_core::solve::{thickness_factors, LoadFrame};

use crate::error::PipelineError;
use stancelab_core::raster::gaussian_blur;

/// Reference indentation of [`NonlinearStiffness`], m: at 5 mm the power law and the linear
/// law with the same `k` give the same force.
pub const NONLINEAR_REFERENCE_DEPTH_M: f64 = 0.005;

/// Tissue stiffening with compression: `F = k d_ref (d / d_ref)^p A (1 + c d_dot)` per element,
/// a power law as seed 004_0e85f2c9b50cf357.txt eq. 3 (c2 = 2.2 for a shoe) with the area of
/// seed 000 eq. 1 instead of seed 004's eq. 4 scaling; `p = 1` is eq. 1 itself.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonlinearStiffness {
    /// Exponent `p` (>= 1; 1 = linear).
    pub exponent: f64,
}

/// Stiffness multipliers of the forefoot (metatarsal heads) and toes relative to the heel and
/// midfoot: seed 003_b8978b31d29a84d2.txt's regional moduli (heel 800, forefoot 700, toes 600
/// kPa); seed 000 section 4: the diabetic forefoot is stiffer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionalMultipliers {
    /// Multiplier of the metatarsal-head region's stiffness (1 = as the heel).
    pub forefoot: f64,
    /// Multiplier of the toes' stiffness.
    pub toes: f64,
}

/// Stiffness following local soft-tissue thickness: `k_i = k (h_mean / h_i)^beta`, seed
/// 002_e0727bf93a70e9fa.txt eq. 2 (`k = E (1-v) / ((1-2v)(1+v)) A / h`, so `beta = 1` for a
/// confined layer); thin tissue under bony prominences carries more load.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThicknessStiffness {
    /// Exponent `beta` (0 = uniform).
    pub exponent: f64,
}

/// The contact geometry shifted and turned relative to the foot (its markers): seed 000
/// section 2.2 calibrates "the contact geometry position with respect to the foot". In the sole
/// frame (x anterior, y to the left, origin at the heel).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeometryOffset {
    /// Shift along the sole's x (anterior), m.
    pub x_m: f64,
    /// Shift along the sole's y (left), m.
    pub y_m: f64,
    /// Rotation about the vertical through the sole origin, rad (counter-clockwise from above).
    pub yaw_rad: f64,
}

/// Toes dorsiflexed at the MTP joint by more than the markers say (or at all, without a toe
/// marker): seed 000 section 2.2's two-segment foot ("foot mesh" and "toes mesh").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToeFlexion {
    /// Added MTP dorsiflexion, rad (positive lifts the toes).
    pub extra_mtp_rad: f64,
}

/// The measuring system spreading each cell's load over its neighbours: a Gaussian of
/// `sigma_cells`, cut at 3 SD and normalised (the sensor crosstalk that synthetic trials model).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorBlur {
    /// Standard deviation, cells (0.05-20).
    pub sigma_cells: f64,
}

/// Readings clipping at a ceiling (a sensor's range).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSaturation {
    /// Ceiling, Pa.
    pub ceiling_pa: f64,
}

/// The catalogue's optional effects; all `None` is the base model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Effects {
    /// `nonlinear-stiffness`.
    pub nonlinear_stiffness: Option<NonlinearStiffness>,
    /// `regional-stiffness`.
    pub regional_multipliers: Option<RegionalMultipliers>,
    /// `thickness-stiffness`.
    pub thickness_stiffness: Option<ThicknessStiffness>,
    /// `geometry-offset`.
    pub geometry_offset: Option<GeometryOffset>,
    /// `toe-flexion`.
    pub toe_flexion: Option<ToeFlexion>,
    /// `sensor-blur`.
    pub sensor_blur: Option<SensorBlur>,
    /// `sensor-saturation`.
    pub sensor_saturation: Option<SensorSaturation>,
}

fn bad(reason: String) -> PipelineError {
    PipelineError::Model { reason }
}

fn check(name: &str, value: f64, ok: bool, expected: &str) -> Result<(), PipelineError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(bad(format!("effect {name} = {value}: expected {expected}")))
    }
}

impl Effects {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`PipelineError::Model`] naming the parameter and its valid range.
    pub fn validate(&self) -> Result<(), PipelineError> {
        if let Some(n) = self.nonlinear_stiffness {
            check(
                "nonlinear-stiffness.exponent",
                n.exponent,
                (1.0..=4.0).contains(&n.exponent),
                "1 to 4 (1 = linear)",
            )?;
        }
        if let Some(r) = self.regional_multipliers {
            for (name, v) in [
                ("regional-stiffness.forefoot", r.forefoot),
                ("regional-stiffness.toes", r.toes),
            ] {
                check(name, v, v > 0.0 && v <= 20.0, "a multiplier in (0, 20]")?;
            }
        }
        if let Some(t) = self.thickness_stiffness {
            check(
                "thickness-stiffness.exponent",
                t.exponent,
                t.exponent.abs() <= 4.0,
                "-4 to 4 (1 = confined layer, seed 002 eq. 2)",
            )?;
        }
        if let Some(g) = self.geometry_offset {
            for (name, v, limit) in [
                ("geometry-offset.x_m", g.x_m, 0.05),
                ("geometry-offset.y_m", g.y_m, 0.05),
                ("geometry-offset.yaw_rad", g.yaw_rad, 0.5),
            ] {
                check(name, v, v.abs() <= limit, &format!("|value| <= {limit}"))?;
            }
        }
        if let Some(t) = self.toe_flexion {
            check(
                "toe-flexion.extra_mtp_rad",
                t.extra_mtp_rad,
                t.extra_mtp_rad.abs() <= 1.0,
                "|angle| <= 1 rad",
            )?;
        }
        if let Some(b) = self.sensor_blur {
            check(
                "sensor-blur.sigma_cells",
                b.sigma_cells,
                (0.05..=20.0).contains(&b.sigma_cells),
                "0.05 to 20 cells",
            )?;
        }
        if let Some(s) = self.sensor_saturation {
            check(
                "sensor-saturation.ceiling_pa",
                s.ceiling_pa,
                s.ceiling_pa > 0.0,
                "a ceiling > 0 Pa",
            )?;
        }
        Ok(())
    }

    /// The law to simulate: the linear law itself, or with [`NonlinearStiffness`] the power law
    /// in seed 004's form with `w = 0` and `A_pend = 1 m2` (so `area(i) = A_i`),
    /// `c1 = k d_ref^(1-p)`, `c2 = c4 = p`, `c3 = -c1 c`, `c5 = 1`: exactly
    /// `k d_ref (d/d_ref)^p A (1 + c d_dot)`.
    ///
    /// # Errors
    /// [`PipelineError::NonlinearNeedsLinearLaw`] for nonlinear stiffness on another base law.
    pub fn normal_law(&self, law: &NormalLaw) -> Result<NormalLaw, PipelineError> {
        let Some(n) = self.nonlinear_stiffness else {
            return Ok(*law);
        };
        let NormalLaw::Linear(LinearSpringDamper {
            stiffness_pa_per_m: k,
            dissipation_s_per_m: c,
        }) = *law
        else {
            return Err(PipelineError::NonlinearNeedsLinearLaw);
        };
        let p = n.exponent;
        let c1 = k * libm::pow(NONLINEAR_REFERENCE_DEPTH_M, 1.0 - p);
        Ok(NormalLaw::Neptune(NeptunePowerLaw {
            c1,
            c2: p,
            c3: -(c1 * c),
            c4: p,
            c5: 1.0,
            w_m: 0.0,
            a_pend_m2: 1.0,
        }))
    }

    /// Per-element force multipliers of [`RegionalMultipliers`] and [`ThicknessStiffness`]
    /// (`None` when neither is on).
    #[must_use]
    pub fn force_scale(&self, sole: &SoleMesh) -> Option<Vec<f64>> {
        if self.regional_multipliers.is_none() && self.thickness_stiffness.is_none() {
            return None;
        }
        let thickness = self
            .thickness_stiffness
            .map(|t| thickness_factors(sole, t.exponent));
        Some(
            sole.region
                .iter()
                .enumerate()
                .map(|(i, region)| {
                    let regional = match (self.regional_multipliers, region) {
                        (Some(r), Region::Forefoot) => r.forefoot,
                        (Some(r), Region::Toes) => r.toes,
                        _ => 1.0,
                    };
                    let thickness = thickness
                        .as_ref()
                        .and_then(|f| f.get(i).copied())
                        .unwrap_or(1.0);
                    regional * thickness
                })
                .collect(),
        )
    }

    /// The loads with [`GeometryOffset`] (start poses moved by the offset in the foot frame)
    /// and [`ToeFlexion`] (MTP angles raised) applied.
    #[must_use]
    pub fn loads(&self, loads: &[LoadFrame]) -> Vec<LoadFrame> {
        let mut out = loads.to_vec();
        for load in &mut out {
            if let Some(g) = self.geometry_offset {
                load.offset_contact_geometry(g.x_m, g.y_m, g.yaw_rad);
            }
            if let Some(t) = self.toe_flexion {
                load.raise_mtp(t.extra_mtp_rad);
            }
        }
        out
    }

    /// Whether the loads or the contact model differ from the base (a new simulation is
    /// needed), as opposed to only the sensor effects.
    #[must_use]
    pub fn without_sensor(&self) -> Self {
        Self {
            sensor_blur: None,
            sensor_saturation: None,
            ..*self
        }
    }

    /// Reads simulated maps through [`SensorBlur`] then [`SensorSaturation`], in place (the
    /// order of the synthetic sensor, `stancelab_synth::SensorModel`).
    pub fn apply_sensor(&self, maps: &mut MapSeries) {
        let cells = maps.rows * maps.cols;
        if cells == 0 {
            return;
        }
        if let Some(b) = self.sensor_blur {
            let mut scratch = Vec::new();
            for frame in maps.frames_pa.chunks_exact_mut(cells) {
                gaussian_blur(frame, maps.rows, maps.cols, b.sigma_cells, &mut scratch);
            }
        }
        if let Some(s) = self.sensor_saturation {
            for v in &mut maps.frames_pa {
                *v = v.min(s.ceiling_pa);
            }
        }
    }
}
