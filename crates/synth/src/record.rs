//! The measured parts of a synthetic trial built from the truth simulation: force plate,
//! foot markers and stance events.

use stancelab_core::geometry::{Region, Side, SoleMesh};
use stancelab_core::solve::StanceResult;
use stancelab_trial::kinetics::{ForcePlate, Markers, UNLOADED_BELOW_N};
use stancelab_trial::StanceEvents;

/// Rate of the simulated frames, Hz: the walking stance's frames are uniform over the stance.
pub(crate) fn simulation_rate_hz(t_s: &[f64]) -> f64 {
    match (t_s.first(), t_s.last()) {
        (Some(a), Some(b)) if t_s.len() > 1 && b > a => (t_s.len() - 1) as f64 / (b - a),
        _ => 1.0,
    }
}

/// The truth's ground reaction force and centre of pressure as one force plate sampled at the
/// simulated frames (NaN centre and free moment below [`UNLOADED_BELOW_N`], the trial
/// convention).
pub(crate) fn force_plate(stance: &StanceResult) -> ForcePlate {
    let mut plate = ForcePlate {
        name: "plate 1".to_owned(),
        rate_hz: simulation_rate_hz(&stance.t_s),
        t0_s: stance.t_s.first().copied().unwrap_or(0.0),
        force_n: Vec::with_capacity(stance.frames.len()),
        cop_m: Vec::with_capacity(stance.frames.len()),
        free_moment_nm: Vec::with_capacity(stance.frames.len()),
        corners_m: None,
    };
    for f in &stance.frames {
        plate.force_n.push(f.force_n.to_array());
        match f.cop_m {
            Some(c) if f.force_n.z >= UNLOADED_BELOW_N => {
                plate.cop_m.push([c.x, c.y, 0.0]);
                plate.free_moment_nm.push(f.free_moment_nm);
            }
            _ => {
                plate.cop_m.push([f64::NAN; 3]);
                plate.free_moment_nm.push(f64::NAN);
            }
        }
    }
    plate
}

/// Foot markers (calcaneus, malleoli, first and fifth metatarsal heads on the foot segment,
/// the toe on the toes segment) from the solved kinematics and the sole's landmarks, named as
/// the trial's marker finder reads them (`R_CAL`, `R_MMAL`, `R_LMAL`, `R_MT1`, `R_MT5`,
/// `R_TOE`; `L_` for the left foot).
pub(crate) fn markers(sole: &SoleMesh, stance: &StanceResult) -> Markers {
    let prefix = match sole.side {
        Side::Right => "R_",
        Side::Left => "L_",
    };
    let lm = &sole.landmarks;
    let on_foot = [
        ("CAL", lm.calcaneus),
        ("MMAL", lm.medial_malleolus),
        ("LMAL", lm.lateral_malleolus),
        ("MT1", lm.mth1),
        ("MT5", lm.mth5),
    ];
    let mut names: Vec<String> = on_foot
        .iter()
        .map(|(n, _)| format!("{prefix}{n}"))
        .collect();
    names.push(format!("{prefix}TOE"));
    let hinge = sole.hinge();
    let mut positions_m = Vec::with_capacity(stance.kinematics.len() * names.len());
    for k in &stance.kinematics {
        let poses = k.segment_poses(Some(&hinge));
        for (_, p) in &on_foot {
            positions_m.push(poses.foot.transform_point(*p).to_array());
        }
        positions_m.push(poses.toes.transform_point(lm.toe).to_array());
    }
    Markers {
        rate_hz: simulation_rate_hz(&stance.t_s),
        t0_s: stance.t_s.first().copied().unwrap_or(0.0),
        names,
        positions_m,
    }
}

/// Stance events from the truth (seed 000 section 2.3): IC at 1 % of stance, LR at the peak
/// of the hindfoot (heel elements') vertical force in the first half, PO at the peak of the
/// forefoot (heads and toes) force in the second half, MS at the lowest mean foot-marker
/// height between LR and PO.
pub(crate) fn events(
    sole: &SoleMesh,
    stance: &StanceResult,
    normal_n: &[f64],
    markers: &Markers,
) -> StanceEvents {
    let n = sole.region.len();
    let frames = stance.t_s.len();
    let (Some(&t0), Some(&t1)) = (stance.t_s.first(), stance.t_s.last()) else {
        return StanceEvents::default();
    };
    let force_in = |k: usize, keep: &dyn Fn(Region) -> bool| -> f64 {
        normal_n.get(k * n..(k + 1) * n).map_or(0.0, |f| {
            f.iter()
                .zip(&sole.region)
                .filter(|(_, r)| keep(**r))
                .map(|(f, _)| f)
                .sum()
        })
    };
    let argmax = |range: std::ops::Range<usize>, value: &dyn Fn(usize) -> f64| {
        range.max_by(|&a, &b| value(a).total_cmp(&value(b)))
    };
    let half = frames / 2;
    let lr = argmax(0..half, &|k| force_in(k, &|r| r == Region::Heel));
    let po = argmax(half..frames, &|k| {
        force_in(k, &|r| matches!(r, Region::Forefoot | Region::Toes))
    });
    let count = markers.marker_count().max(1);
    let height = |k: usize| -> f64 {
        markers
            .positions_m
            .get(k * count..(k + 1) * count)
            .map_or(f64::INFINITY, |p| {
                p.iter().map(|m| m[2]).sum::<f64>() / count as f64
            })
    };
    let ms = match (lr, po) {
        (Some(a), Some(b)) if a <= b => (a..=b).min_by(|&x, &y| height(x).total_cmp(&height(y))),
        _ => None,
    };
    let time = |k: Option<usize>| k.and_then(|k| stance.t_s.get(k).copied());
    StanceEvents {
        side: Some(sole.side),
        initial_contact_s: Some(t0 + 0.01 * (t1 - t0)),
        loading_response_s: time(lr),
        midstance_s: time(ms),
        push_off_s: time(po),
    }
}
