//! Foot markers of a trial: which are usable, and the foot pose they give.

use glam::{DMat3, DQuat, DVec3};
use stancelab_core::geometry::{Side, SoleMesh};
use stancelab_core::Pose;
use stancelab_trial::kinetics::{FootMarkers, Markers};
use stancelab_trial::Trial;

/// The foot markers of `side` when the heel and both metatarsal heads are there.
pub(crate) fn usable_markers(trial: &Trial, side: Side) -> Option<(&Markers, FootMarkers)> {
    let markers = trial.markers.as_ref()?;
    let feet = markers.foot_markers();
    let foot = match side {
        Side::Right => feet.right,
        Side::Left => feet.left,
    };
    (foot.heel.is_some()
        && foot.first_metatarsal_head.is_some()
        && foot.fifth_metatarsal_head.is_some())
    .then_some((markers, foot))
}

/// The marker frame nearest to `t_s`, clamped to the recording.
pub(crate) fn marker_frame(markers: &Markers, t_s: f64) -> usize {
    let k = ((t_s - markers.t0_s) * markers.rate_hz).round().max(0.0) as usize;
    k.min(markers.frame_count().saturating_sub(1))
}

/// Marker `index` at `frame`, when recorded and finite.
pub(crate) fn marker_at(markers: &Markers, frame: usize, index: Option<usize>) -> Option<DVec3> {
    let p = DVec3::from_array(markers.position(frame, index?)?);
    p.is_finite().then_some(p)
}

/// An orthonormal frame from heel and metatarsal heads: anterior, then up, then their cross.
fn landmark_basis(heel: DVec3, mth1: DVec3, mth5: DVec3) -> Option<DMat3> {
    let anterior = (0.5 * (mth1 + mth5) - heel).try_normalize()?;
    let across = mth1 - mth5;
    let up = anterior.cross(across).try_normalize()?;
    let up = if up.z < 0.0 { -up } else { up };
    Some(DMat3::from_cols(anterior, up.cross(anterior), up))
}

/// The foot pose (and MTP angle from the toe marker) that carries the sole's landmarks onto
/// the markers of one frame: the rigid transform of the heel/head triangle.
pub(crate) fn pose_from_markers(
    sole: &SoleMesh,
    markers: &Markers,
    foot: &FootMarkers,
    frame: usize,
) -> Option<(Pose, Option<f64>)> {
    let lm = &sole.landmarks;
    let heel = marker_at(markers, frame, foot.heel)?;
    let mth1 = marker_at(markers, frame, foot.first_metatarsal_head)?;
    let mth5 = marker_at(markers, frame, foot.fifth_metatarsal_head)?;
    let lab = landmark_basis(heel, mth1, mth5)?;
    let local = landmark_basis(lm.calcaneus, lm.mth1, lm.mth5)?;
    let rotation = DQuat::from_mat3(&(lab * local.transpose())).normalize();
    let position = heel - rotation * lm.calcaneus;
    let mtp = marker_at(markers, frame, foot.toe).map(|toe| {
        let hinge = sole.hinge();
        let in_foot = rotation.inverse() * (toe - position);
        let axis = hinge.axis.normalize();
        let flat = |v: DVec3| v - axis * v.dot(axis);
        let (a, b) = (flat(lm.toe - hinge.point_m), flat(in_foot - hinge.point_m));
        libm::atan2(axis.dot(a.cross(b)), a.dot(b))
    });
    Some((Pose::at_rest(position, rotation), mtp))
}
