//! Simulated element forces onto the measured sensor grid, at the measured frame times: every
//! frame ([`rasterise_stance`]) or only the frames a residual needs ([`rasterise_frames`]).

use stancelab_compare::MapSeries;
use stancelab_core::geometry::{ContactElements, SoleMesh};
use stancelab_core::laws::ContactModel;
use stancelab_core::raster::{
    lerp_frames, rasterize_frame, rasterize_stance, resample_frames, time_bracket, OutsideSpan,
    SensorGrid, StanceRasterError,
};
use stancelab_core::solve::StanceResult;

use crate::error::{AtStage, Cause, PipelineError};

/// Rasterises every simulated frame onto `grid` (force-preserving area overlap) and
/// interpolates linearly to `times_s`; maps outside the simulated time span are zero. The
/// result has `like`'s grid, rate, start time and sensor mask.
///
/// # Errors
/// [`PipelineError::Model`] when the result kept no element forces; rasterisation errors
/// naming the frame.
pub fn rasterise_stance(
    sole: &SoleMesh,
    result: &StanceResult,
    grid: &SensorGrid,
    like: &MapSeries,
    times_s: &[f64],
) -> Result<MapSeries, PipelineError> {
    let maps = rasterize_stance(sole, result, grid).map_err(stance_raster_error)?;
    let mut simulated = like.clone();
    simulated.frames_pa = resample_frames(
        &maps.maps_pa,
        maps.cells,
        &result.t_s,
        times_s,
        OutsideSpan::Zero,
    );
    Ok(simulated)
}

/// The simulation's element forces and kinematics, for [`rasterise_frames`].
pub(crate) struct Solved<'a> {
    /// The sole the stance was solved on.
    pub sole: &'a SoleMesh,
    /// Its contact elements.
    pub elements: &'a ContactElements,
    /// The contact model it was solved with.
    pub contact: &'a ContactModel,
    /// The solved stance (with or without its per-element series).
    pub result: &'a StanceResult,
}

/// [`rasterise_stance`] at the measured `frames` only (indices into `times_s`; the other
/// frames of the result are zero): only the simulated frames around them are rasterised, their
/// element forces from [`StanceResult::element_normal_forces`].
///
/// # Errors
/// Rasterisation errors naming the simulated frame.
pub(crate) fn rasterise_frames(
    solved: &Solved<'_>,
    grid: &SensorGrid,
    like: &MapSeries,
    times_s: &[f64],
    frames: &[usize],
) -> Result<MapSeries, PipelineError> {
    let result = solved.result;
    let hinge = solved.sole.hinge();
    let cells = grid.len();
    let mut out = like.clone();
    out.frames_pa.iter_mut().for_each(|v| *v = 0.0);
    let mut rastered: Vec<Option<Vec<f64>>> = vec![None; result.kinematics.len()];
    for &f in frames {
        let Some((j, w)) = times_s.get(f).and_then(|&t| time_bracket(&result.t_s, t)) else {
            continue;
        };
        for k in [j, (j + 1).min(result.kinematics.len().saturating_sub(1))] {
            if rastered.get(k).is_some_and(Option::is_none) {
                let (Some(kin), Some(forces)) = (
                    result.kinematics.get(k),
                    result.element_normal_forces(solved.contact, solved.elements, Some(&hinge), k),
                ) else {
                    continue;
                };
                let mut map = Vec::with_capacity(cells);
                rasterize_frame(solved.sole, kin, &forces, grid, &mut map)
                    .at(&format!("rasterising simulated frame {k}"))?;
                rastered[k] = Some(map);
            }
        }
        let a = rastered.get(j).and_then(Option::as_ref);
        let b = rastered.get(j + 1).and_then(Option::as_ref).or(a);
        if let (Some(a), Some(b), Some(dst)) =
            (a, b, out.frames_pa.get_mut(f * cells..(f + 1) * cells))
        {
            for (d, v) in dst.iter_mut().zip(lerp_frames(a, b, w)) {
                *d = v;
            }
        }
    }
    Ok(out)
}

fn stance_raster_error(e: StanceRasterError) -> PipelineError {
    match e {
        StanceRasterError::NoElementForces { frame } => PipelineError::Model {
            reason: format!(
                "simulated frame {frame} has no element forces; simulate keeping the per-element series"
            ),
        },
        StanceRasterError::Frame { frame, source } => PipelineError::Step {
            stage: format!("rasterising simulated frame {frame}"),
            cause: Box::new(Cause::Raster(source)),
        },
    }
}
