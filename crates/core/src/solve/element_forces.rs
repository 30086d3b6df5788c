//! Per-element normal forces of a solved stance: kept by the solver, or recomputed from its
//! kinematics for the few frames a caller needs.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use crate::geometry::{ContactElements, Segment};
use crate::laws::ContactModel;
use crate::pose::Hinge;
use crate::solve::pose_driven::StanceResult;

/// Whether a stance solver keeps every element's forces for every frame
/// ([`StanceResult::elements`]). Keeping them visits every element of every frame; dropping
/// them lets the solver skip the clusters above the ground, about half the cost of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PerElement {
    /// Keep the per-element series (force, pressure, indentation of every element).
    Keep,
    /// Keep only the per-frame totals and the kinematics.
    #[default]
    Drop,
}

impl PerElement {
    /// Whether the series is kept.
    #[must_use]
    pub fn keeps(self) -> bool {
        self == Self::Keep
    }

    /// [`PerElement::Keep`] when `keep` (a front end's on/off switch), else
    /// [`PerElement::Drop`].
    #[must_use]
    pub fn when(keep: bool) -> Self {
        if keep {
            Self::Keep
        } else {
            Self::Drop
        }
    }
}

impl StanceResult {
    /// Element normal forces of frame `k`, N (one per element of `elements`).
    ///
    /// The kept series' frame when the solve kept it ([`PerElement::Keep`]); otherwise
    /// recomputed from the solved kinematics as the load-driven solver's final evaluation
    /// computes them (seed 000 eq. 1 through `model`): each element's depth is its centroid's
    /// height below z = 0 in the frame's segment poses, its indentation rate the backward
    /// difference of that height from frame `k - 1` (0 at the first frame). The two agree to
    /// rounding (the solver composes the same poses in another order).
    ///
    /// `None` past the last frame.
    #[must_use]
    pub fn element_normal_forces(
        &self,
        model: &ContactModel,
        elements: &ContactElements,
        hinge: Option<&Hinge>,
        k: usize,
    ) -> Option<Cow<'_, [f64]>> {
        if let Some(series) = &self.elements {
            return series.normal_frame(k).map(Cow::Borrowed);
        }
        let z = self.centroid_heights_m(elements, hinge, k)?;
        let previous = k.checked_sub(1).and_then(|j| {
            Some((
                self.centroid_heights_m(elements, hinge, j)?,
                self.t_s.get(k)? - self.t_s.get(j)?,
            ))
        });
        let forces = z
            .iter()
            .enumerate()
            .map(|(i, &z)| {
                if z >= 0.0 {
                    return 0.0;
                }
                let d_dot = match &previous {
                    Some((zp, dt)) if *dt > 0.0 => (zp[i] - z) / dt,
                    _ => 0.0,
                };
                model.normal_force(i, -z, d_dot).0
            })
            .collect();
        Some(Cow::Owned(forces))
    }

    /// Lab heights of the element centroids in frame `k`, m; `None` past the last frame.
    fn centroid_heights_m(
        &self,
        elements: &ContactElements,
        hinge: Option<&Hinge>,
        k: usize,
    ) -> Option<Vec<f64>> {
        let poses = self.kinematics.get(k)?.segment_poses(hinge);
        Some(
            elements
                .centroids()
                .iter()
                .zip(elements.segments())
                .map(|(c, s)| match s {
                    Segment::Foot => poses.foot.transform_point(*c).z,
                    Segment::Toes => poses.toes.transform_point(*c).z,
                })
                .collect(),
        )
    }
}
