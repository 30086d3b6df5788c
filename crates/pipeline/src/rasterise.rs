//! Simulated element forces onto the measured sensor grid, at the measured frame times.

use stancelab_compare::MapSeries;
use stancelab_core::geometry::SoleMesh;
use stancelab_core::raster::{rasterize, SensorGrid};
use stancelab_core::solve::StanceResult;

use crate::error::{AtStage, PipelineError};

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
    let Some(series) = result.elements.as_ref() else {
        return Err(PipelineError::Model {
            reason: "the simulation kept no element forces; simulate with keep_elements".into(),
        });
    };
    let cells = grid.len();
    let hinge = sole.hinge();
    let mut maps = Vec::with_capacity(result.kinematics.len() * cells);
    let mut map = Vec::with_capacity(cells);
    for (k, kin) in result.kinematics.iter().enumerate() {
        let forces = series.normal_frame(k).ok_or_else(|| PipelineError::Model {
            reason: format!("simulated frame {k} has no element forces"),
        })?;
        rasterize(
            &sole.mesh,
            &sole.segment,
            &kin.segment_poses(Some(&hinge)),
            forces,
            grid,
            &mut map,
        )
        .at(&format!("rasterising simulated frame {k}"))?;
        maps.extend_from_slice(&map);
    }
    let mut frames_pa = Vec::with_capacity(times_s.len() * cells);
    for &t in times_s {
        match time_bracket(&result.t_s, t) {
            Some((j, w)) => {
                let a = maps.get(j * cells..(j + 1) * cells).unwrap_or_default();
                let b = maps.get((j + 1) * cells..(j + 2) * cells).unwrap_or(a);
                frames_pa.extend(a.iter().zip(b).map(|(x, y)| (1.0 - w) * x + w * y));
            }
            None => frames_pa.extend(std::iter::repeat_n(0.0, cells)),
        }
    }
    let mut simulated = like.clone();
    simulated.frames_pa = frames_pa;
    Ok(simulated)
}

/// The simulated frame `j` at or before `t` and the weight of frame `j + 1`; `None` outside
/// the simulated span (1 ns slack).
pub fn time_bracket(times: &[f64], t: f64) -> Option<(usize, f64)> {
    let (first, last) = (*times.first()?, *times.last()?);
    let eps = 1e-9;
    if t < first - eps || t > last + eps {
        return None;
    }
    if times.len() < 2 {
        return Some((0, 0.0));
    }
    let j = times.partition_point(|&x| x <= t).clamp(1, times.len() - 1) - 1;
    let span = times[j + 1] - times[j];
    let w = if span > 0.0 {
        ((t - times[j]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some((j, w))
}

#[cfg(test)]
mod tests {
    use super::time_bracket as bracket;

    #[test]
    fn bracket_interpolates_inside_and_refuses_outside() {
        let t = [0.0, 0.1, 0.3];
        assert_eq!(bracket(&t, 0.0), Some((0, 0.0)));
        let (j, w) = bracket(&t, 0.2).unwrap();
        assert_eq!(j, 1);
        assert!((w - 0.5).abs() < 1e-12);
        assert_eq!(bracket(&t, 0.3), Some((1, 1.0)));
        assert_eq!(bracket(&t, 0.31), None);
        assert_eq!(bracket(&t, -0.01), None);
        assert_eq!(bracket(&[], 0.0), None);
        assert_eq!(bracket(&[0.5], 0.5), Some((0, 0.0)));
    }
}
