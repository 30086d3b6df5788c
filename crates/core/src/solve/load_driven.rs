//! Load-driven stance: per frame, find the foot's height, pitch and roll so that the simulated
//! vertical force and centre of pressure equal the measured ones.
//!
//! Seed 000 (section 2.2) drives its contact model by a tracked forward simulation; when only
//! loads are measured (a force plate, or a pressure plate's total load and load centroid) the
//! same three conditions fix the three out-of-plane degrees of freedom of the foot directly.
//!
//! The solve corrects the marker pose by a height and two tilts. The tilts turn about the
//! measured centre of pressure on the ground by default ([`TiltPivot`]): a correction about a
//! point above the ground also shifts the contact horizontally, and at push-off, where the
//! contact is a narrow strip under the metatarsal heads, shifting it by a few millimetres moves
//! the load between sensor cells far more than the tilt changes it.

use glam::{DMat3, DQuat, DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::geometry::ContactElements;
use crate::laws::ContactModel;
use crate::pose::{Hinge, Pose};
use crate::solve::element_forces::PerElement;
use crate::solve::frame::{Accumulator, ElementForces};
use crate::solve::pose_driven::{check_time_increases, ElementSeries, StanceFrame, StanceResult};

/// Measured load of one frame and the kinematics to start from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LoadFrame {
    /// Time, s.
    pub t_s: f64,
    /// Measured vertical ground reaction force, N (>= 0).
    pub vertical_force_n: f64,
    /// Measured centre of pressure on the ground, m (lab x, y); ignored without load.
    pub cop_m: DVec2,
    /// Start pose: the measured orientation and horizontal position of the foot; its height is
    /// only a first guess.
    pub start: Pose,
    /// MTP angle, rad, when known; the toes move with the foot otherwise.
    pub mtp_angle_rad: Option<f64>,
}

/// Settings of the load-driven solver.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadDrivenOptions {
    /// Below this vertical load (N) only the height is solved and the tilt is held from the
    /// previous frame: the centre of pressure of a near-zero load is noise.
    pub low_load_n: f64,
    /// Tolerance on the vertical force, relative to `max(load, low_load_n)`.
    pub force_tolerance: f64,
    /// Tolerance on the centre of pressure, m.
    pub cop_tolerance_m: f64,
    /// Iteration limit per frame.
    pub max_iterations: usize,
    /// What pitch and roll turn about.
    #[serde(default)]
    pub tilt_pivot: TiltPivot,
}

/// The point the load-driven solve's pitch and roll turn about.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TiltPivot {
    /// The measured centre of pressure on the ground (the last one measured under a load of at
    /// least `low_load_n`; the foot's origin before the first, and when the sole's plan does not
    /// reach over it): the correction tilts the foot about where it loads the ground, so the
    /// loaded region does not slide across the plate. The foot's horizontal position moves by
    /// the correction times the origin's height.
    #[default]
    CentreOfPressure,
    /// The foot's origin (the heel, from the markers): its measured horizontal position is kept
    /// exactly, and the loaded region slides with every correction, by the correction times
    /// the origin's height above the ground (at push-off, with the heel 0.13 m up, 2.3 mm per
    /// degree under the metatarsal heads).
    FootOrigin,
}

impl Default for LoadDrivenOptions {
    fn default() -> Self {
        Self {
            low_load_n: 20.0,
            force_tolerance: 1e-6,
            cop_tolerance_m: 1e-6,
            max_iterations: 40,
            tilt_pivot: TiltPivot::default(),
        }
    }
}

/// Solver state carried from frame to frame: height offset and the two tilt angles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Tilt {
    height_m: f64,
    pitch_rad: f64,
    roll_rad: f64,
}

/// One frame's geometry, precomputed once: element positions relative to the pivot, in the
/// elements' cluster order, and each cluster's bounding box in the same frame.
struct FrameGeometry {
    pivot: DVec3,
    long_axis: DVec3,
    lat_axis: DVec3,
    relative: Vec<DVec3>,
    /// Per cluster: (box centre relative to the pivot, half extents, slot range).
    boxes: Vec<(DVec3, DVec3, usize, usize)>,
}

/// The previous frame's solved geometry: element positions are recomputed from it only where
/// needed (the indentation rate and slip of elements near the ground), not stored for all.
struct Previous {
    geometry: FrameGeometry,
    rotation: DMat3,
    height_m: f64,
}

impl Previous {
    fn new(geometry: FrameGeometry, t: &Tilt) -> Self {
        Self {
            rotation: geometry.rotation(t),
            geometry,
            height_m: t.height_m,
        }
    }

    /// Lab height of slot `k`, m.
    #[inline]
    fn z(&self, k: usize) -> f64 {
        self.geometry.pivot.z + self.height_m + self.rotation.row(2).dot(self.geometry.relative[k])
    }

    /// Lab position of slot `k`, m.
    fn position(&self, k: usize) -> DVec3 {
        self.geometry.pivot
            + self.rotation * self.geometry.relative[k]
            + DVec3::new(0.0, 0.0, self.height_m)
    }
}

/// Evaluated residual and Jacobian of one candidate `Tilt`.
struct Evaluation {
    force_n: f64,
    moment: DVec2,
    jacobian: [[f64; 3]; 3],
}

impl FrameGeometry {
    fn rotation(&self, t: &Tilt) -> DMat3 {
        DMat3::from_axis_angle(self.lat_axis, t.pitch_rad)
            * DMat3::from_axis_angle(self.long_axis, t.roll_rad)
    }

    /// Vertical force, moments of the vertical forces about the measured centre of pressure,
    /// and their derivatives with respect to (height, pitch, roll).
    fn evaluate(
        &self,
        model: &ContactModel,
        t: &Tilt,
        previous: Option<&Previous>,
        inv_dt: f64,
        cop: DVec2,
    ) -> Evaluation {
        let r = self.rotation(t);
        let lat = self.lat_axis;
        let long_rotated = DMat3::from_axis_angle(self.lat_axis, t.pitch_rad) * self.long_axis;
        let mut e = Evaluation {
            force_n: 0.0,
            moment: DVec2::ZERO,
            jacobian: [[0.0; 3]; 3],
        };
        let row = r.row(2);
        for &(center, half, start, end) in &self.boxes {
            let lowest = self.pivot.z + t.height_m + row.dot(center) - row.abs().dot(half);
            if lowest >= 0.0 {
                continue;
            }
            for (i, q) in self.relative[start..end]
                .iter()
                .enumerate()
                .map(|(j, q)| (start + j, q))
            {
                let s = r * *q;
                let z = self.pivot.z + s.z + t.height_m;
                if z >= 0.0 {
                    continue;
                }
                let x = self.pivot.x + s.x;
                let y = self.pivot.y + s.y;
                let d = -z;
                let d_dot = previous.map_or(0.0, |p| (p.z(i) - z) * inv_dt);
                let (f, df_dd, df_ddot) = model.slot_normal_force(i, d, d_dot);
                if f <= 0.0 {
                    continue;
                }
                let g = df_dd + df_ddot * inv_dt;
                // Position derivatives: height lifts, pitch and roll rotate about the pivot.
                let dp_pitch = lat.cross(s);
                let dp_roll = long_rotated.cross(s);
                let dz = [1.0, dp_pitch.z, dp_roll.z];
                let dx = [0.0, dp_pitch.x, dp_roll.x];
                let dy = [0.0, dp_pitch.y, dp_roll.y];
                let (ax, ay) = (x - cop.x, y - cop.y);
                e.force_n += f;
                e.moment.x += f * ax;
                e.moment.y += f * ay;
                for k in 0..3 {
                    let df = -g * dz[k];
                    e.jacobian[0][k] += df;
                    e.jacobian[1][k] += df * ax + f * dx[k];
                    e.jacobian[2][k] += df * ay + f * dy[k];
                }
            }
        }
        e
    }
}

/// Solves a 3x3 system by Gaussian elimination with partial pivoting; `None` if singular.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let pivot = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..3 {
            let m = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (x, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= m * p;
            }
            b[row] -= m * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let mut s = b[row];
        for k in row + 1..3 {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Largest tilt change per iteration, rad: keeps Newton inside its basin.
const MAX_ANGLE_STEP_RAD: f64 = 0.1;
/// Largest height change per iteration, m.
const MAX_HEIGHT_STEP_M: f64 = 0.01;

/// The factor (>= 1) that brings a (height, pitch, roll) step within the step limits.
fn step_scale(step: &[f64; 3]) -> f64 {
    (step[0].abs() / MAX_HEIGHT_STEP_M)
        .max(step[1].abs() / MAX_ANGLE_STEP_RAD)
        .max(step[2].abs() / MAX_ANGLE_STEP_RAD)
        .max(1.0)
}

/// Simulates a stance driven by measured loads (load-driven mode).
///
/// Per frame, the foot starts at the frame's measured pose with the previous frame's height and
/// tilt corrections, and a damped Newton iteration on (height, pitch, roll) drives the simulated
/// vertical force to the measured one and the moments of the vertical element forces about the
/// measured centre of pressure to zero (so the simulated centre of pressure equals it). Pitch and
/// roll rotate about the lab axes across and along the foot's heading through the foot's origin,
/// so the measured horizontal position and heading of the foot are kept. The indentation rate of each element is the backward difference of its height
/// between solved frames, so damping laws see the solved motion.
///
/// Below `options.low_load_n` only the height is solved (the tilt is carried over); with no
/// load the foot is placed just touching the ground. Frames are solved in order, each from the
/// last, so the solution is continuous where the loads are.
///
/// # Errors
/// [`InputError`] for no frames, non-finite values, negative loads or times that do not
/// increase, naming the frame.
#[allow(clippy::needless_range_loop)] // slots index several arrays at once
pub fn simulate_load_driven(
    model: &ContactModel,
    elements: &ContactElements,
    hinge: Option<&Hinge>,
    frames: &[LoadFrame],
    options: &LoadDrivenOptions,
    per_element: PerElement,
) -> Result<StanceResult, InputError> {
    validate_load_frames(frames)?;
    let keep_elements = per_element.keeps();
    let n = elements.len();
    let mut series = keep_elements.then(|| ElementSeries::with_capacity(frames.len(), n));
    let mut buffer = ElementForces::zeros(n);
    let mut summaries = Vec::with_capacity(frames.len());
    let mut kinematics = Vec::with_capacity(frames.len());
    let mut tilt = Tilt::default();
    let mut previous: Option<Previous> = None;
    let mut last_cop: Option<DVec2> = None;
    let plan = plan_box(elements);
    let order = elements.cluster_order();
    let friction = !matches!(model.friction(), crate::laws::Friction::None);
    for (k, frame) in frames.iter().enumerate() {
        let stance_frame = StanceFrame {
            t_s: frame.t_s,
            foot: frame.start,
            mtp_angle_rad: frame.mtp_angle_rad.unwrap_or(0.0),
            mtp_rate_rad_s: 0.0,
        };
        let poses = stance_frame.segment_poses(hinge);
        let load = frame.vertical_force_n;
        if load >= options.low_load_n && frame.cop_m.is_finite() {
            last_cop = Some(frame.cop_m);
        }
        let pivot = match (options.tilt_pivot, last_cop) {
            (TiltPivot::CentreOfPressure, Some(cop)) => ground_pivot(&poses.foot, cop, plan),
            _ => poses.foot.position_m,
        };
        let geometry = frame_geometry(elements, &poses, pivot);
        let dt = if k > 0 {
            frame.t_s - frames[k - 1].t_s
        } else {
            1.0
        };
        // First frame: no rate (the rate term multiplies zero).
        let inv_dt = if previous.is_some() { 1.0 / dt } else { 0.0 };
        let prev = previous.as_ref();
        let problem = FrameProblem {
            g: &geometry,
            model,
            previous: prev,
            inv_dt,
            load_n: load,
            cop: frame.cop_m,
            options,
        };
        tilt = solve_frame(&problem, tilt);
        // Final evaluation with the same rates the solve used, over the clusters that reach
        // the ground (all elements' positions only when they are kept).
        let rotation = geometry.rotation(&tilt);
        let row = rotation.row(2);
        let lift = DVec3::new(0.0, 0.0, tilt.height_m);
        let mut acc = Accumulator::default();
        for &(center, half, start, end) in &geometry.boxes {
            let lowest = geometry.pivot.z + tilt.height_m + row.dot(center) - row.abs().dot(half);
            for slot in start..end {
                let i = order[slot] as usize;
                if lowest >= 0.0 && !keep_elements {
                    break;
                }
                let p = geometry.pivot + rotation * geometry.relative[slot] + lift;
                let xy = DVec2::new(p.x, p.y);
                if p.z >= 0.0 {
                    if keep_elements {
                        buffer.clear(i, xy);
                    }
                    continue;
                }
                let d_dot = prev.map_or(0.0, |q| (q.z(slot) - p.z) * inv_dt);
                let slip = match prev {
                    Some(q) if friction => (xy - q.position(slot).truncate()) / dt,
                    _ => DVec2::ZERO,
                };
                let out = if keep_elements {
                    Some(&mut buffer)
                } else {
                    None
                };
                acc.add(model, elements, i, p, d_dot, slip, out);
            }
        }
        summaries.push(acc.finish());
        if let Some(s) = series.as_mut() {
            s.push(&buffer, &elements.area_m2);
        }
        kinematics.push(StanceFrame {
            foot: solved_pose(&geometry, &tilt, &frame.start),
            ..stance_frame
        });
        previous = Some(Previous::new(geometry, &tilt));
    }
    fill_velocities(&mut kinematics);
    Ok(StanceResult {
        t_s: frames.iter().map(|f| f.t_s).collect(),
        frames: summaries,
        elements: series,
        kinematics,
    })
}

fn validate_load_frames(frames: &[LoadFrame]) -> Result<(), InputError> {
    if frames.is_empty() {
        return Err(InputError::NoFrames);
    }
    for (k, f) in frames.iter().enumerate() {
        let values = [
            ("t", f.t_s),
            ("vertical force", f.vertical_force_n),
            ("mtp angle", f.mtp_angle_rad.unwrap_or(0.0)),
        ];
        for (field, value) in values {
            if !value.is_finite() {
                return Err(InputError::NonFinite {
                    frame: k,
                    field,
                    value,
                });
            }
        }
        if f.vertical_force_n < 0.0 {
            return Err(InputError::Parameter {
                name: "vertical force",
                value: f.vertical_force_n,
                expected: "a load >= 0 N (ground reaction pushes up; check the sign convention)",
            });
        }
        if f.vertical_force_n > 0.0 && !f.cop_m.is_finite() {
            return Err(InputError::NonFinite {
                frame: k,
                field: "centre of pressure",
                value: if f.cop_m.x.is_finite() {
                    f.cop_m.y
                } else {
                    f.cop_m.x
                },
            });
        }
        f.start.validate(k)?;
        if k > 0 {
            check_time_increases(k, f.t_s, frames[k - 1].t_s)?;
        }
    }
    Ok(())
}

/// The plan bounding box `(lo, hi)` of the elements in the foot frame at rest, m.
fn plan_box(elements: &ContactElements) -> (DVec2, DVec2) {
    elements.centroid.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(c.truncate()), hi.max(c.truncate())),
    )
}

/// The ground point the tilts turn about for a measured centre of pressure `cop`: the point
/// itself when the foot (at `foot`, its plan box `plan` in its own frame) reaches over it, else
/// the foot's origin, so that a centre of pressure the foot cannot reach does not swing the
/// foot towards it.
fn ground_pivot(foot: &Pose, cop: DVec2, (lo, hi): (DVec2, DVec2)) -> DVec3 {
    let p = foot.local_point(cop.extend(0.0)).truncate();
    if p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y {
        cop.extend(0.0)
    } else {
        foot.position_m
    }
}

/// Element positions relative to `pivot`, about which pitch and roll turn ([`TiltPivot`]).
fn frame_geometry(
    elements: &ContactElements,
    poses: &crate::solve::SegmentPoses,
    pivot: DVec3,
) -> FrameGeometry {
    let forward = poses.foot.orientation.normalize() * DVec3::X;
    let heading = DVec3::new(forward.x, forward.y, 0.0)
        .try_normalize()
        .unwrap_or(DVec3::X);
    let rotations = [poses.foot.rotation(), poses.toes.rotation()];
    let origins = [poses.foot.position_m, poses.toes.position_m];
    let order = elements.cluster_order();
    let relative = order
        .iter()
        .map(|&i| {
            let k = elements.segment[i as usize] as usize;
            rotations[k] * elements.centroid[i as usize] + origins[k] - pivot
        })
        .collect();
    let boxes = elements
        .clusters()
        .iter()
        .map(|c| {
            let k = c.segment as usize;
            let r = rotations[k];
            let abs = glam::DMat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
            (
                r * c.center + origins[k] - pivot,
                abs * c.half_extent,
                c.start,
                c.end,
            )
        })
        .collect();
    FrameGeometry {
        pivot,
        long_axis: heading,
        lat_axis: DVec3::Z.cross(heading),
        relative,
        boxes,
    }
}

/// One frame's solve: its geometry, the contact model, the previous frame (for rates), the
/// measured load and centre of pressure, and the settings.
#[derive(Clone, Copy)]
struct FrameProblem<'a> {
    g: &'a FrameGeometry,
    model: &'a ContactModel,
    previous: Option<&'a Previous>,
    inv_dt: f64,
    load_n: f64,
    cop: DVec2,
    options: &'a LoadDrivenOptions,
}

impl FrameProblem<'_> {
    /// Force, moments about the measured centre of pressure and their Jacobian at `t`.
    fn evaluate(&self, t: &Tilt) -> Evaluation {
        self.g
            .evaluate(self.model, t, self.previous, self.inv_dt, self.cop)
    }
}

fn solve_frame(p: &FrameProblem<'_>, start: Tilt) -> Tilt {
    let (g, load_n, options) = (p.g, p.load_n, p.options);
    let mut t = start;
    // Height at which the lowest element just touches, for the current tilt.
    let touching = |t: &Tilt| {
        let r = g.rotation(t);
        let lowest = g
            .relative
            .iter()
            .map(|q| (r * *q).z)
            .fold(f64::INFINITY, f64::min);
        -(g.pivot.z + lowest)
    };
    if load_n <= 0.0 {
        t.height_m = touching(&t);
        return t;
    }
    let full_tilt = load_n >= options.low_load_n;
    // If the foot is out of contact, start from touching so the Jacobian is not zero.
    let mut e = p.evaluate(&t);
    if e.force_n <= 0.0 {
        t.height_m = touching(&t) - 1e-4;
        e = p.evaluate(&t);
    }
    // Phase 1: height alone (force is monotone in height) until the load is roughly right, so
    // the tilt Newton steps start with a well-developed contact patch.
    if !full_tilt || (e.force_n - load_n).abs() > 0.2 * load_n {
        newton(p, &mut t, &mut e, false, 1e-3);
    }
    newton(p, &mut t, &mut e, full_tilt, 0.0);
    if full_tilt && !converged(&e, load_n, options) {
        least_squares_cop(p, &mut t, &mut e);
    }
    t
}

/// Both tolerances of [`LoadDrivenOptions`] met.
fn converged(e: &Evaluation, load_n: f64, options: &LoadDrivenOptions) -> bool {
    let force_scale = load_n.max(options.low_load_n);
    (e.force_n - load_n).abs() <= options.force_tolerance * force_scale
        && e.force_n > 0.0
        && (e.moment / e.force_n).abs().max_element() <= options.cop_tolerance_m
}

/// Fallback for a frame whose centre of pressure the foot cannot reach from its measured pose
/// (Newton stalls): the vertical force is matched exactly at every trial tilt (height alone,
/// where the force is monotone) and the centre-of-pressure error `|M / F|` is minimised over
/// pitch and roll by Levenberg-Marquardt on the reduced system, with the height eliminated by
/// implicit differentiation (`dh/dq = -(dF/dq) / (dF/dh)`). It stops at a stationary point
/// rather than at an iteration count, so the solved pose is a smooth function of the model's
/// parameters: a calibration's finite differences see the model, not where a search gave up.
fn least_squares_cop(p: &FrameProblem<'_>, t: &mut Tilt, e: &mut Evaluation) {
    let options = p.options;
    let match_force = |t: &mut Tilt, e: &mut Evaluation| newton(p, t, e, false, 0.0);
    match_force(t, e);
    if e.force_n <= 0.0 {
        return;
    }
    // Reduced residual: the centre-of-pressure offset M / F, m, and its Jacobian over
    // (pitch, roll) with the height following the force constraint.
    let reduced = |e: &Evaluation| -> ([f64; 2], [[f64; 2]; 2], [f64; 2]) {
        let j = e.jacobian;
        let dfdh = j[0][0].min(-1e-9);
        let dh = [-j[0][1] / dfdh, -j[0][2] / dfdh];
        let r = [e.moment.x / e.force_n, e.moment.y / e.force_n];
        let mut jr = [[0.0; 2]; 2];
        for (row, jrow) in jr.iter_mut().enumerate() {
            for (q, v) in jrow.iter_mut().enumerate() {
                *v = (j[row + 1][q + 1] + j[row + 1][0] * dh[q]) / e.force_n;
            }
        }
        (r, jr, dh)
    };
    let merit = |r: &[f64; 2]| r[0] * r[0] + r[1] * r[1];
    let mut lambda = 1e-3;
    for _ in 0..4 * options.max_iterations {
        let (r, jr, dh) = reduced(e);
        let current = merit(&r);
        if r[0].abs().max(r[1].abs()) <= options.cop_tolerance_m {
            return;
        }
        // J^T J, J^T r.
        let mut a = [[0.0; 2]; 2];
        let mut b = [0.0; 2];
        for p in 0..2 {
            for q in 0..2 {
                a[p][q] = jr[0][p] * jr[0][q] + jr[1][p] * jr[1][q];
            }
            b[p] = -(jr[0][p] * r[0] + jr[1][p] * r[1]);
        }
        let gradient = b[0].abs().max(b[1].abs());
        if gradient <= 1e-12 * current.sqrt().max(1e-12) {
            return;
        }
        let mut accepted = false;
        while lambda < 1e12 {
            let m = [
                [a[0][0] * (1.0 + lambda) + 1e-300, a[0][1]],
                [a[1][0], a[1][1] * (1.0 + lambda) + 1e-300],
            ];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if det.abs() > 0.0 && det.is_finite() {
                let dp = (b[0] * m[1][1] - m[0][1] * b[1]) / det;
                let dr = (m[0][0] * b[1] - m[1][0] * b[0]) / det;
                let dz = dh[0] * dp + dh[1] * dr;
                let scale = step_scale(&[dz, dp, dr]);
                let mut candidate = Tilt {
                    height_m: t.height_m + dz / scale,
                    pitch_rad: t.pitch_rad + dp / scale,
                    roll_rad: t.roll_rad + dr / scale,
                };
                let mut ec = p.evaluate(&candidate);
                if ec.force_n > 0.0 {
                    match_force(&mut candidate, &mut ec);
                }
                if ec.force_n > 0.0 {
                    let (rc, _, _) = reduced(&ec);
                    if merit(&rc) < current {
                        let relative = (current - merit(&rc)) / current;
                        *t = candidate;
                        *e = ec;
                        lambda = (lambda / 3.0).max(1e-9);
                        accepted = true;
                        if relative < 1e-12 {
                            return;
                        }
                        break;
                    }
                }
            }
            lambda *= 4.0;
        }
        if !accepted {
            return;
        }
    }
}

/// Damped Newton iterations on (height) or (height, pitch, roll) with backtracking on the
/// scaled residual. Stops at the tolerances, at `loose_force_tolerance` on the force when that
/// is not zero, or when no step improves.
fn newton(
    p: &FrameProblem<'_>,
    t: &mut Tilt,
    e: &mut Evaluation,
    tilt: bool,
    loose_force_tolerance: f64,
) {
    let (load_n, options) = (p.load_n, p.options);
    let lever_m = 0.1;
    let force_scale = load_n.max(options.low_load_n);
    let force_tolerance = if loose_force_tolerance > 0.0 {
        loose_force_tolerance
    } else {
        options.force_tolerance
    };
    let merit = |e: &Evaluation| {
        let rf = (e.force_n - load_n) / force_scale;
        if tilt {
            let m = e.moment / (force_scale * lever_m);
            rf * rf + m.length_squared()
        } else {
            rf * rf
        }
    };
    for _ in 0..options.max_iterations {
        let r_force = e.force_n - load_n;
        let force_ok = r_force.abs() <= force_tolerance * force_scale;
        let cop_ok = !tilt
            || (e.force_n > 0.0
                && (e.moment / e.force_n).abs().max_element() <= options.cop_tolerance_m);
        if force_ok && cop_ok {
            return;
        }
        let dfdz = e.jacobian[0][0];
        let height_step = [-r_force / dfdz.min(-1e-9), 0.0, 0.0];
        let step = if tilt {
            let j = e.jacobian;
            // Rows scaled to comparable size: force in units of the load, moments per lever.
            let w = [
                1.0 / force_scale,
                1.0 / (force_scale * lever_m),
                1.0 / (force_scale * lever_m),
            ];
            let mut a = [[0.0; 3]; 3];
            for (row, wr) in w.iter().enumerate() {
                for col in 0..3 {
                    a[row][col] = j[row][col] * wr;
                }
            }
            let b = [-r_force * w[0], -e.moment.x * w[1], -e.moment.y * w[2]];
            solve3(a, b).unwrap_or(height_step)
        } else {
            height_step
        };
        let current = merit(e);
        let mut accepted = false;
        'search: for candidate_step in [step, height_step] {
            // Scale the whole step (not each component) into the step limits: it keeps
            // Newton's direction, which is a descent direction of the merit.
            let mut fraction = 1.0 / step_scale(&candidate_step);
            for _ in 0..16 {
                let candidate = Tilt {
                    height_m: t.height_m + fraction * candidate_step[0],
                    pitch_rad: t.pitch_rad + fraction * candidate_step[1],
                    roll_rad: t.roll_rad + fraction * candidate_step[2],
                };
                let ec = p.evaluate(&candidate);
                if ec.force_n > 0.0 && merit(&ec) < current {
                    *t = candidate;
                    *e = ec;
                    accepted = true;
                    break 'search;
                }
                fraction *= 0.5;
            }
        }
        if !accepted {
            return;
        }
    }
}

/// The foot pose after the tilt and height correction about the pivot.
fn solved_pose(g: &FrameGeometry, t: &Tilt, start: &Pose) -> Pose {
    let q = DQuat::from_axis_angle(g.lat_axis, t.pitch_rad)
        * DQuat::from_axis_angle(g.long_axis, t.roll_rad);
    let position = g.pivot + q * (start.position_m - g.pivot) + DVec3::new(0.0, 0.0, t.height_m);
    Pose::at_rest(position, (q * start.orientation.normalize()).normalize())
}

fn fill_velocities(frames: &mut [StanceFrame]) {
    let t: Vec<f64> = frames.iter().map(|f| f.t_s).collect();
    let mut poses: Vec<Pose> = frames.iter().map(|f| f.foot).collect();
    crate::pose::differentiate_poses(&t, &mut poses);
    for (f, p) in frames.iter_mut().zip(poses) {
        f.foot = p;
    }
}
