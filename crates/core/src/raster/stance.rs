//! A simulated stance onto a sensor grid: each simulated frame rasterised, then the maps
//! interpolated linearly in time to the sensor's frame times.

use thiserror::Error;

use super::{rasterize, RasterError, RasterStats, SensorGrid};
use crate::geometry::SoleMesh;
use crate::solve::{StanceFrame, StanceResult};

/// Why a simulated stance could not be rasterised.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum StanceRasterError {
    /// The stance holds no element forces for a frame (it was solved without keeping them).
    #[error(
        "simulated frame {frame} has no element forces; simulate keeping the per-element series"
    )]
    NoElementForces {
        /// Zero-based simulated frame.
        frame: usize,
    },
    /// A frame the rasteriser refused.
    #[error("rasterising simulated frame {frame}: {source}")]
    Frame {
        /// Zero-based simulated frame.
        frame: usize,
        /// Why.
        source: RasterError,
    },
}

/// The maps of every simulated frame of a stance, before resampling in time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StanceMaps {
    /// Cells per map (the grid's).
    pub cells: usize,
    /// Maps, Pa: simulated frames x cells, row-major cells.
    pub maps_pa: Vec<f64>,
    /// Sum of the element normal forces per simulated frame, N.
    pub element_force_n: Vec<f64>,
    /// Force of each simulated frame that fell off the grid, N.
    pub force_outside_n: Vec<f64>,
}

/// Rasterises one simulated frame of `sole` (kinematics `kinematics`, element normal forces
/// `forces_n`, N) onto `grid` by exact area overlap ([`rasterize`]) into `out_pa`, Pa. The toes
/// turn about the sole's MTP hinge.
///
/// # Errors
/// [`RasterError`] as [`rasterize`].
pub fn rasterize_frame(
    sole: &SoleMesh,
    kinematics: &StanceFrame,
    forces_n: &[f64],
    grid: &SensorGrid,
    out_pa: &mut Vec<f64>,
) -> Result<RasterStats, RasterError> {
    let hinge = sole.hinge();
    rasterize(
        &sole.mesh,
        &sole.segment,
        &kinematics.segment_poses(Some(&hinge)),
        forces_n,
        grid,
        out_pa,
    )
}

/// Rasterises every simulated frame of `stance` (which kept its per-element series) onto
/// `grid`, force preserving.
///
/// # Errors
/// [`StanceRasterError::NoElementForces`] when the stance kept no element forces;
/// [`StanceRasterError::Frame`] naming a frame the rasteriser refused.
pub fn rasterize_stance(
    sole: &SoleMesh,
    stance: &StanceResult,
    grid: &SensorGrid,
) -> Result<StanceMaps, StanceRasterError> {
    let series = stance
        .elements
        .as_ref()
        .ok_or(StanceRasterError::NoElementForces { frame: 0 })?;
    let cells = grid.len();
    let frames = stance.kinematics.len();
    let mut out = StanceMaps {
        cells,
        maps_pa: Vec::with_capacity(frames * cells),
        element_force_n: Vec::with_capacity(frames),
        force_outside_n: Vec::with_capacity(frames),
    };
    let mut map = Vec::with_capacity(cells);
    for (k, kin) in stance.kinematics.iter().enumerate() {
        let forces = series
            .normal_frame(k)
            .ok_or(StanceRasterError::NoElementForces { frame: k })?;
        let stats = rasterize_frame(sole, kin, forces, grid, &mut map)
            .map_err(|source| StanceRasterError::Frame { frame: k, source })?;
        out.force_outside_n.push(stats.force_outside_n);
        out.element_force_n.push(forces.iter().sum::<f64>());
        out.maps_pa.extend_from_slice(&map);
    }
    Ok(out)
}

/// What a resampled frame outside the simulated time span holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutsideSpan {
    /// Zeros (nothing was simulated then: a measured recording longer than the stance).
    Zero,
    /// The nearest simulated frame (a sensor clock that runs a little past the simulation).
    Hold,
}

/// The simulated frame `j` at or before `t` and the weight of frame `j + 1`, in `[0, 1]`;
/// `None` outside the simulated span `times` (s, increasing; 1 ns slack).
#[must_use]
pub fn time_bracket(times: &[f64], t: f64) -> Option<(usize, f64)> {
    let (first, last) = (*times.first()?, *times.last()?);
    let eps = 1e-9;
    if t < first - eps || t > last + eps {
        return None;
    }
    time_bracket_held(times, t)
}

/// [`time_bracket`] that holds the first frame before the span and the last after it (`j` at
/// most the second last, the weight clamped); `None` only without frames.
#[must_use]
pub fn time_bracket_held(times: &[f64], t: f64) -> Option<(usize, f64)> {
    if times.is_empty() {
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

/// `(1 - w) a + w b`, element by element: the linear interpolation between two frames.
pub fn lerp_frames<'a>(a: &'a [f64], b: &'a [f64], w: f64) -> impl Iterator<Item = f64> + 'a {
    a.iter().zip(b).map(move |(x, y)| (1.0 - w) * x + w * y)
}

/// Frames of `width` values at simulated times `sim_times_s` (s), interpolated linearly to
/// `times_s` ([`time_bracket`], [`lerp_frames`]); `outside` says what a time outside the
/// simulated span gets. `width` 1 resamples a per-frame scalar series.
#[must_use]
pub fn resample_frames(
    frames: &[f64],
    width: usize,
    sim_times_s: &[f64],
    times_s: &[f64],
    outside: OutsideSpan,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(times_s.len() * width);
    for &t in times_s {
        let bracket = match outside {
            OutsideSpan::Zero => time_bracket(sim_times_s, t),
            OutsideSpan::Hold => time_bracket_held(sim_times_s, t),
        };
        match bracket {
            Some((j, w)) => {
                let a = frames.get(j * width..(j + 1) * width).unwrap_or_default();
                let b = frames.get((j + 1) * width..(j + 2) * width).unwrap_or(a);
                out.extend(lerp_frames(a, b, w));
            }
            None => out.extend(std::iter::repeat_n(0.0, width)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bracket_interpolates_inside_and_refuses_outside() {
        let t = [0.0, 0.1, 0.3];
        assert_eq!(time_bracket(&t, 0.0), Some((0, 0.0)));
        let (j, w) = time_bracket(&t, 0.2).unwrap();
        assert_eq!(j, 1);
        assert!((w - 0.5).abs() < 1e-12);
        assert_eq!(time_bracket(&t, 0.3), Some((1, 1.0)));
        assert_eq!(time_bracket(&t, 0.31), None);
        assert_eq!(time_bracket(&t, -0.01), None);
        assert_eq!(time_bracket(&[], 0.0), None);
        assert_eq!(time_bracket(&[0.5], 0.5), Some((0, 0.0)));
    }

    #[test]
    fn held_bracket_holds_the_ends() {
        let t = [0.0, 0.1, 0.3];
        assert_eq!(time_bracket_held(&t, -1.0), Some((0, 0.0)));
        assert_eq!(time_bracket_held(&t, 2.0), Some((1, 1.0)));
        assert_eq!(time_bracket_held(&[], 0.0), None);
    }

    #[test]
    fn resampling_interpolates_and_fills_outside() {
        let frames = [0.0, 10.0, 2.0, 20.0];
        let sim = [0.0, 1.0];
        let zero = resample_frames(&frames, 2, &sim, &[0.5, 2.0], OutsideSpan::Zero);
        assert_eq!(zero, vec![1.0, 15.0, 0.0, 0.0]);
        let held = resample_frames(&frames, 2, &sim, &[-1.0, 2.0], OutsideSpan::Hold);
        assert_eq!(held, vec![0.0, 10.0, 2.0, 20.0]);
    }
}
