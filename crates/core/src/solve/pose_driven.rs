//! Pose-driven stance: given segment poses per frame, evaluate the contact forces.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::geometry::ContactElements;
use crate::laws::ContactModel;
use crate::pose::{Hinge, Pose};
use crate::solve::element_forces::PerElement;
use crate::solve::frame::{evaluate_frame, ElementForces, FrameSummary, SegmentPoses};

/// Kinematics of one frame: the foot's pose and the MTP hinge angle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StanceFrame {
    /// Time, s.
    pub t_s: f64,
    /// Pose and velocity of the foot segment.
    pub foot: Pose,
    /// MTP dorsiflexion angle, rad (0 = toes in line with the foot).
    pub mtp_angle_rad: f64,
    /// MTP angular rate, rad/s.
    pub mtp_rate_rad_s: f64,
}

impl StanceFrame {
    /// Segment poses of this frame; without a hinge the toes move with the foot.
    #[must_use]
    pub fn segment_poses(&self, hinge: Option<&Hinge>) -> SegmentPoses {
        match hinge {
            Some(h) => SegmentPoses {
                foot: self.foot,
                toes: h.child_pose(&self.foot, self.mtp_angle_rad, self.mtp_rate_rad_s),
            },
            None => SegmentPoses::rigid(self.foot),
        }
    }
}

/// Element results over a stance, row-major `frames x elements`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ElementSeries {
    /// Number of elements per frame.
    pub n_elements: usize,
    /// Normal force, N.
    pub normal_n: Vec<f64>,
    /// Pressure (normal force over element area), Pa.
    pub pressure_pa: Vec<f64>,
    /// Tangential force (x, y interleaved), N: `2 x elements` per frame.
    pub tangential_n: Vec<f64>,
    /// Indentation, m.
    pub indentation_m: Vec<f64>,
}

impl ElementSeries {
    pub(crate) fn with_capacity(frames: usize, n_elements: usize) -> Self {
        let n = frames * n_elements;
        Self {
            n_elements,
            normal_n: Vec::with_capacity(n),
            pressure_pa: Vec::with_capacity(n),
            tangential_n: Vec::with_capacity(2 * n),
            indentation_m: Vec::with_capacity(n),
        }
    }

    pub(crate) fn push(&mut self, forces: &ElementForces, area_m2: &[f64]) {
        self.normal_n.extend_from_slice(&forces.normal_n);
        self.pressure_pa
            .extend(forces.normal_n.iter().zip(area_m2).map(|(f, a)| f / a));
        self.tangential_n
            .extend(forces.tangential_n.iter().flat_map(|t| [t.x, t.y]));
        self.indentation_m.extend_from_slice(&forces.indentation_m);
    }

    /// Normal forces of frame `k`, N; `None` past the last frame.
    #[must_use]
    pub fn normal_frame(&self, k: usize) -> Option<&[f64]> {
        let n = self.n_elements;
        self.normal_n.get(k * n..(k + 1) * n)
    }

    /// Pressures of frame `k`, Pa; `None` past the last frame.
    #[must_use]
    pub fn pressure_frame(&self, k: usize) -> Option<&[f64]> {
        let n = self.n_elements;
        self.pressure_pa.get(k * n..(k + 1) * n)
    }
}

/// Results of a stance simulation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StanceResult {
    /// Frame times, s.
    pub t_s: Vec<f64>,
    /// Totals per frame.
    pub frames: Vec<FrameSummary>,
    /// Per-element series, when asked for.
    pub elements: Option<ElementSeries>,
    /// Kinematics used per frame (for load-driven runs, the solved poses).
    pub kinematics: Vec<StanceFrame>,
}

/// Frame `frame` at `t` (s) must come after the previous frame at `previous`.
pub(crate) fn check_time_increases(frame: usize, t: f64, previous: f64) -> Result<(), InputError> {
    if t > previous {
        Ok(())
    } else {
        Err(InputError::TimeNotIncreasing { frame, t, previous })
    }
}

/// Checks frame times and poses.
pub(crate) fn validate_frames(frames: &[StanceFrame]) -> Result<(), InputError> {
    if frames.is_empty() {
        return Err(InputError::NoFrames);
    }
    for (k, f) in frames.iter().enumerate() {
        if !f.t_s.is_finite() {
            return Err(InputError::NonFinite {
                frame: k,
                field: "t",
                value: f.t_s,
            });
        }
        for (field, value) in [
            ("mtp angle", f.mtp_angle_rad),
            ("mtp rate", f.mtp_rate_rad_s),
        ] {
            if !value.is_finite() {
                return Err(InputError::NonFinite {
                    frame: k,
                    field,
                    value,
                });
            }
        }
        f.foot.validate(k)?;
        if k > 0 {
            check_time_increases(k, f.t_s, frames[k - 1].t_s)?;
        }
    }
    Ok(())
}

/// Simulates a stance from prescribed kinematics (pose-driven mode).
///
/// # Errors
/// [`InputError`] for no frames, non-finite values, non-unit quaternions or times that do not
/// increase, naming the frame.
///
/// # Performance
/// One pass over the elements per frame; elements above the ground cost a rotation and a
/// comparison.
pub fn simulate_pose_driven(
    model: &ContactModel,
    elements: &ContactElements,
    hinge: Option<&Hinge>,
    frames: &[StanceFrame],
    per_element: PerElement,
) -> Result<StanceResult, InputError> {
    validate_frames(frames)?;
    let mut series = per_element
        .keeps()
        .then(|| ElementSeries::with_capacity(frames.len(), elements.len()));
    let mut buffer = ElementForces::zeros(elements.len());
    let mut summaries = Vec::with_capacity(frames.len());
    for f in frames {
        let poses = f.segment_poses(hinge);
        let out = series.is_some().then_some(&mut buffer);
        summaries.push(evaluate_frame(model, elements, &poses, out));
        if let Some(s) = series.as_mut() {
            s.push(&buffer, &elements.area_m2);
        }
    }
    Ok(StanceResult {
        t_s: frames.iter().map(|f| f.t_s).collect(),
        frames: summaries,
        elements: series,
        kinematics: frames.to_vec(),
    })
}
