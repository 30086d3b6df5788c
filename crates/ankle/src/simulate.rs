//! EDEM and DEM over a stance (seed 002, Methods: "Extended DEM implementation", "DEM
//! implementation", Fig. 3).
//!
//! At each time point the tibia is rotated to the ankle angle, a spring is cast from every
//! talar triangle, springs longer than the threshold are removed (the nominal region), eq. 2
//! gives each spring's stiffness from its length, and the talus translation is solved
//! ([`crate::equilibrium`]). EDEM keeps the talus where it ended and each spring's push-back
//! force for the next point (eq. 1); DEM starts every point from the original position with
//! unloaded springs (eq. 3).

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::curve::StancePoint;
use crate::equilibrium::{solve, EquilibriumProblem};
use crate::error::AnkleError;
use crate::geometry::AnkleGeometry;
use crate::ligaments::stiffness_matrix;
use crate::material::Cartilage;
use crate::springs::SpringBed;

/// Which contact model to run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Extended DEM: the talus translates and keeps its position and spring forces (eq. 1).
    #[default]
    Edem,
    /// Classic DEM: the talus never leaves its original position (eq. 3).
    Dem,
}

/// The frame the stance forces are expressed in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ForceFrame {
    /// The tibial anatomical frame (rotates with the tibia about the ankle axis): the force is
    /// turned by the ankle angle into the talar frame. Default: seed 002 Table 1 labels the
    /// components with the leg's anatomical directions and the load comes up the leg.
    #[default]
    Tibia,
    /// The talar (ankle) frame: used as given.
    Talus,
}

/// Solver settings (SI; serde defaults are the paper's values).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AnkleConfig {
    /// Contact model.
    pub model: ContactModel,
    /// Spring length threshold of the nominal contact region, m (seed 002: 3.5 mm).
    pub threshold_m: f64,
    /// Cartilage properties (eq. 2).
    pub cartilage: Cartilage,
    /// Ligament Young's modulus, Pa (seed 002: 255 MPa).
    pub ligament_modulus_pa: f64,
    /// Frame of the stance forces.
    pub force_frame: ForceFrame,
}

impl Default for AnkleConfig {
    fn default() -> Self {
        Self {
            model: ContactModel::Edem,
            threshold_m: 0.0035,
            cartilage: Cartilage::default(),
            ligament_modulus_pa: 255e6,
            force_frame: ForceFrame::Tibia,
        }
    }
}

impl AnkleConfig {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] naming the bad setting.
    pub fn validate(&self) -> Result<(), AnkleError> {
        self.cartilage.validate()?;
        if !(self.threshold_m.is_finite() && self.threshold_m > 0.0 && self.threshold_m < 0.05) {
            return Err(AnkleError::InvalidParameter {
                name: "spring length threshold (m)",
                value: self.threshold_m,
                expected: "a positive length below 0.05 m (seed 002: 0.0035)",
            });
        }
        if !(self.ligament_modulus_pa.is_finite() && self.ligament_modulus_pa >= 0.0) {
            return Err(AnkleError::InvalidParameter {
                name: "ligament Young's modulus (Pa)",
                value: self.ligament_modulus_pa,
                expected: "zero or a positive number (seed 002: 255e6)",
            });
        }
        Ok(())
    }
}

/// Results of one time point (SI, ankle frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointSummary {
    /// Percentage of stance.
    pub stance_percent: f64,
    /// Ankle angle, rad.
    pub angle_rad: f64,
    /// Applied force on the talus in the talar (ankle) frame, N.
    pub force_n: [f64; 3],
    /// Active contact area (compressed springs), m2.
    pub contact_area_m2: f64,
    /// Highest triangle pressure, Pa.
    pub peak_pressure_pa: f64,
    /// Talar triangle of the peak, if any spring is active.
    pub peak_triangle: Option<u32>,
    /// Centre of that triangle, m (talus at its original position).
    pub peak_location_m: Option<[f64; 3]>,
    /// Talus displacement from its original position, m (DEM: the trial displacement of eq. 3,
    /// never applied to the bone).
    pub talus_displacement_m: [f64; 3],
    /// Springs in the nominal region (shorter than the threshold).
    pub nominal_springs: usize,
    /// Compressed springs.
    pub active_springs: usize,
    /// Sum of the spring forces along their normals, N; the talus receives its negative.
    pub spring_force_n: [f64; 3],
    /// Ligament force balancing the rest, N.
    pub ligament_force_n: [f64; 3],
    /// Newton iterations.
    pub iterations: usize,
}

/// A whole stance: summaries and per-triangle pressure (row-major points x talar triangles, Pa).
#[derive(Clone, Debug)]
pub struct StanceSolution {
    /// The model run.
    pub model: ContactModel,
    /// One summary per time point.
    pub points: Vec<PointSummary>,
    /// Pressure on each talar triangle at each point, Pa; `points.len() * triangles` values.
    pub pressures_pa: Vec<f64>,
    /// Number of talar triangles.
    pub triangles: usize,
}

impl StanceSolution {
    /// Pressures of point `i` (Pa), or `None` past the end.
    #[must_use]
    pub fn pressures_at(&self, i: usize) -> Option<&[f64]> {
        self.pressures_pa
            .get(i * self.triangles..(i + 1) * self.triangles)
    }

    /// Mean active contact area over stance, m2.
    #[must_use]
    pub fn mean_contact_area_m2(&self) -> f64 {
        let n = self.points.len().max(1) as f64;
        self.points.iter().map(|p| p.contact_area_m2).sum::<f64>() / n
    }

    /// The point with the highest peak pressure, if any.
    #[must_use]
    pub fn peak_point(&self) -> Option<&PointSummary> {
        self.points
            .iter()
            .max_by(|a, b| a.peak_pressure_pa.total_cmp(&b.peak_pressure_pa))
    }
}

/// One solved time point, as the stance loop hands it on.
struct SolvedPoint<'a> {
    stance: &'a StancePoint,
    load_n: DVec3,
    forces_n: &'a [f64],
    displacement_m: DVec3,
    ligament_reaction_n: DVec3,
    nominal: usize,
    iterations: usize,
}

/// An ankle ready to simulate: geometry plus the prepared springs (ray-casting hierarchy).
#[derive(Clone, Debug)]
pub struct AnkleModel {
    /// The geometry.
    pub geometry: AnkleGeometry,
    /// The springs.
    pub bed: SpringBed,
}

impl AnkleModel {
    /// Prepares `geometry`.
    ///
    /// # Errors
    /// [`AnkleError::BadMesh`] from [`SpringBed::new`].
    pub fn new(geometry: AnkleGeometry) -> Result<Self, AnkleError> {
        let bed = SpringBed::new(&geometry)?;
        Ok(Self { geometry, bed })
    }

    /// Runs `config.model` over `stance`.
    ///
    /// # Errors
    /// [`AnkleError`]: invalid settings, no overlap, no springs under the threshold, a load
    /// pulling the joint apart, or no convergence, naming the time point.
    pub fn simulate(
        &self,
        stance: &[StancePoint],
        config: &AnkleConfig,
    ) -> Result<StanceSolution, AnkleError> {
        let n = self.bed.len();
        let mut points = Vec::with_capacity(stance.len());
        let mut pressures_pa = Vec::with_capacity(stance.len() * n);
        self.run(stance, config, |point| {
            points.push(self.summarise(point));
            pressures_pa.extend(
                point
                    .forces_n
                    .iter()
                    .zip(&self.bed.areas_m2)
                    .map(|(f, a)| f / a),
            );
        })?;
        Ok(StanceSolution {
            model: config.model,
            points,
            pressures_pa,
            triangles: n,
        })
    }

    /// The highest triangle pressure over `stance` (Pa, 0 with nothing active): the same
    /// solve as [`AnkleModel::simulate`] without storing the pressure maps or summaries (the
    /// sensitivity grid's node value).
    ///
    /// # Errors
    /// As [`AnkleModel::simulate`].
    pub fn peak_pressure_pa(
        &self,
        stance: &[StancePoint],
        config: &AnkleConfig,
    ) -> Result<f64, AnkleError> {
        self.peak_pressure_with_hints(stance, config, None)
    }

    /// [`AnkleModel::peak_pressure_pa`] with the ray-walk hints kept per time point in
    /// `hints` (from a neighbouring grid node: its talus was nearly where this one will be, so
    /// the walks start on the right triangle); filled from the initial hints when its length is
    /// not the stance's. The hints only pick where a walk starts, not what it finds.
    pub(crate) fn peak_pressure_with_hints(
        &self,
        stance: &[StancePoint],
        config: &AnkleConfig,
        hints: Option<&mut Vec<Vec<u32>>>,
    ) -> Result<f64, AnkleError> {
        let mut peak = 0.0f64;
        let hints = hints.map(|h| {
            if h.len() != stance.len() {
                *h = vec![self.bed.initial_hints(); stance.len()];
            }
            h
        });
        self.run_with(stance, config, hints, |point| {
            for (&f, &a) in point.forces_n.iter().zip(&self.bed.areas_m2) {
                if f > 0.0 && f / a > peak {
                    peak = f / a;
                }
            }
        })?;
        Ok(peak)
    }

    /// The stance loop shared by [`AnkleModel::simulate`] and [`AnkleModel::peak_pressure_pa`]:
    /// `record` sees every solved time point.
    fn run(
        &self,
        stance: &[StancePoint],
        config: &AnkleConfig,
        record: impl FnMut(&SolvedPoint<'_>),
    ) -> Result<(), AnkleError> {
        self.run_with(stance, config, None, record)
    }

    /// [`AnkleModel::run`] with optional per-point walk hints (else carried point to point).
    fn run_with(
        &self,
        stance: &[StancePoint],
        config: &AnkleConfig,
        mut per_point: Option<&mut Vec<Vec<u32>>>,
        mut record: impl FnMut(&SolvedPoint<'_>),
    ) -> Result<(), AnkleError> {
        config.validate()?;
        let n = self.bed.len();
        let edem = config.model == ContactModel::Edem;
        let mut lengths = vec![0.0; n];
        let mut hints = self.bed.initial_hints();
        let mut stiffness = vec![0.0; n];
        let mut previous = vec![0.0; n];
        let mut forces = vec![0.0; n];
        let mut position = DVec3::ZERO;
        // Eq. 2 as (E' A) / h with E' A per spring computed once: the same operations in the
        // same order as Cartilage::spring_stiffness_n_per_m, one division per spring and point.
        let modulus_pa = config.cartilage.aggregate_modulus_pa();
        let modulus_area: Vec<f64> = self.bed.areas_m2.iter().map(|a| modulus_pa * a).collect();
        for (t, sp) in stance.iter().enumerate() {
            if !(sp.angle_rad.is_finite() && sp.force_n.is_finite()) {
                return Err(AnkleError::InvalidParameter {
                    name: "stance point angle or force",
                    value: f64::NAN,
                    expected: "finite numbers at every time point",
                });
            }
            let offset = if edem { position } else { DVec3::ZERO };
            let walk_hints = match per_point.as_deref_mut().and_then(|h| h.get_mut(t)) {
                Some(h) if h.len() == n => h,
                _ => &mut hints,
            };
            self.bed.lengths(
                sp.angle_rad,
                offset,
                config.threshold_m,
                &mut lengths,
                walk_hints,
            );
            let mut nominal = 0usize;
            for i in 0..n {
                let h = lengths[i];
                if h.is_finite() && h > 0.0 {
                    stiffness[i] = modulus_area[i] / h;
                    nominal += 1;
                } else {
                    stiffness[i] = 0.0;
                }
                // Eq. 1: push-back only for springs still in the nominal region; DEM: none.
                previous[i] = if edem && stiffness[i] > 0.0 {
                    forces[i]
                } else {
                    0.0
                };
            }
            if nominal == 0 {
                return Err(self.why_no_springs(t, sp, offset, config));
            }
            let load_n = match config.force_frame {
                ForceFrame::Tibia => {
                    DQuat::from_axis_angle(self.bed_axis(), sp.angle_rad) * sp.force_n
                }
                ForceFrame::Talus => sp.force_n,
            };
            let k_lig = stiffness_matrix(
                &self.geometry.ligaments,
                config.ligament_modulus_pa,
                self.geometry.axis_point_m,
                self.bed_axis(),
                sp.angle_rad,
            );
            let problem = EquilibriumProblem {
                normals: &self.bed.normals,
                stiffness_n_per_m: &stiffness,
                previous_force_n: &previous,
                ligament_stiffness: k_lig,
                ligament_offset_m: offset,
                load_n,
                point: t,
            };
            let eq = solve(&problem, &mut forces)?;
            let displacement = offset + eq.translation_m;
            if edem {
                position = displacement;
            }
            record(&SolvedPoint {
                stance: sp,
                load_n,
                forces_n: &forces,
                displacement_m: displacement,
                ligament_reaction_n: k_lig * displacement,
                nominal,
                iterations: eq.iterations,
            });
        }
        Ok(())
    }

    fn bed_axis(&self) -> DVec3 {
        self.geometry.axis_direction.normalize_or_zero()
    }

    fn why_no_springs(
        &self,
        t: usize,
        sp: &StancePoint,
        offset: DVec3,
        config: &AnkleConfig,
    ) -> AnkleError {
        // Look 5 cm out to tell "too short a threshold" from "the surfaces do not face".
        let mut far = vec![0.0; self.bed.len()];
        let mut hints = self.bed.initial_hints();
        self.bed
            .lengths(sp.angle_rad, offset, 0.05, &mut far, &mut hints);
        let shortest = far
            .iter()
            .copied()
            .filter(|h| h.is_finite())
            .fold(f64::INFINITY, f64::min);
        if shortest.is_finite() {
            AnkleError::NoSprings {
                point: t,
                threshold_mm: config.threshold_m * 1e3,
                shortest_mm: shortest * 1e3,
            }
        } else {
            AnkleError::NoOverlap { point: t }
        }
    }

    fn summarise(&self, point: &SolvedPoint<'_>) -> PointSummary {
        let SolvedPoint {
            stance: sp,
            load_n,
            forces_n: forces,
            displacement_m: displacement,
            ligament_reaction_n: ligament_reaction,
            nominal,
            iterations,
        } = *point;
        let mut area = 0.0;
        let mut active = 0;
        let mut peak = (0.0f64, None::<usize>);
        let mut total = DVec3::ZERO;
        for (i, &f) in forces.iter().enumerate() {
            if f > 0.0 {
                let a = self.bed.areas_m2[i];
                area += a;
                active += 1;
                total += self.bed.normals[i] * f;
                if f / a > peak.0 {
                    peak = (f / a, Some(i));
                }
            }
        }
        PointSummary {
            stance_percent: sp.stance_percent,
            angle_rad: sp.angle_rad,
            force_n: load_n.to_array(),
            contact_area_m2: area,
            peak_pressure_pa: peak.0,
            peak_triangle: peak.1.map(|i| i as u32),
            peak_location_m: peak.1.map(|i| self.bed.centres_m[i].to_array()),
            talus_displacement_m: displacement.to_array(),
            nominal_springs: nominal,
            active_springs: active,
            spring_force_n: total.to_array(),
            ligament_force_n: (-ligament_reaction).to_array(),
            iterations,
        }
    }
}
