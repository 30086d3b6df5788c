//! The forward model of the fit loop: the pipeline's simulation
//! ([`stancelab_pipeline::PreparedTrial::simulate`]: load-driven stance, rasterised onto the
//! measured grid and interpolated to the measured frame times) restricted to the frames a
//! residual needs, with the last contact simulation reused when only sensor effects change.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use stancelab_compare::MapSeries;
use stancelab_core::geometry::Segment;
use stancelab_core::raster::rasterize;
use stancelab_core::solve::{simulate_load_driven, LoadDrivenOptions};
use stancelab_pipeline::{time_bracket as bracket, ModelConfig, PipelineError, PreparedTrial};

use crate::error::DiagnoseError;

/// Element normal forces of simulated frame `k`, N, recomputed from the solved kinematics
/// exactly as the load-driven solver's final evaluation does (centroid depth below z = 0, rate
/// from the backward difference of the centroid heights, 0 at the first frame): the solver is
/// run without keeping its per-element series, which costs twice the solve itself.
fn element_forces(
    contact: &stancelab_core::laws::ContactModel,
    p: &PreparedTrial,
    result: &stancelab_core::solve::StanceResult,
    k: usize,
) -> Vec<f64> {
    let hinge = p.sole.hinge();
    let heights = |k: usize| -> Option<Vec<f64>> {
        let poses = result.kinematics.get(k)?.segment_poses(Some(&hinge));
        Some(
            p.elements
                .centroids()
                .iter()
                .zip(p.elements.segments())
                .map(|(c, s)| match s {
                    Segment::Foot => poses.foot.transform_point(*c).z,
                    Segment::Toes => poses.toes.transform_point(*c).z,
                })
                .collect(),
        )
    };
    let Some(z) = heights(k) else {
        return vec![0.0; p.elements.len()];
    };
    let previous = k
        .checked_sub(1)
        .and_then(|j| Some((heights(j)?, result.t_s.get(k)? - result.t_s.get(j)?)));
    z.iter()
        .enumerate()
        .map(|(i, &z)| {
            if z >= 0.0 {
                return 0.0;
            }
            let d_dot = match &previous {
                Some((zp, dt)) if *dt > 0.0 => (zp[i] - z) / dt,
                _ => 0.0,
            };
            contact.normal_force(i, -z, d_dot).0
        })
        .collect()
}

/// Contact simulations kept for sensor-only changes (a candidate's screening and the
/// parallel Jacobian columns of sensor parameters reuse them).
const CACHE_ENTRIES: usize = 8;

/// One cached contact simulation: the contact-only model, the frames and their maps.
type CacheEntry = (ModelConfig, Vec<usize>, MapSeries);

/// Simulates models of one prepared trial. Shared between threads: the cache of recent contact
/// simulations sits behind a lock and the count is atomic.
pub struct Forward<'a> {
    prepared: &'a PreparedTrial,
    cache: Mutex<Vec<CacheEntry>>,
    simulations: AtomicUsize,
}

impl<'a> Forward<'a> {
    /// A forward model of `prepared`.
    #[must_use]
    pub fn new(prepared: &'a PreparedTrial) -> Self {
        Self {
            prepared,
            cache: Mutex::new(Vec::with_capacity(CACHE_ENTRIES)),
            simulations: AtomicUsize::new(0),
        }
    }

    /// The prepared trial.
    #[must_use]
    pub fn prepared(&self) -> &'a PreparedTrial {
        self.prepared
    }

    /// Contact simulations run so far.
    #[must_use]
    pub fn simulations(&self) -> usize {
        self.simulations.load(Ordering::Relaxed)
    }

    /// The simulated maps of `model` at the measured `frames` (other frames are zero), Pa, on
    /// the measured grid; the same values as the pipeline's simulation at those frames.
    ///
    /// # Errors
    /// The pipeline's, for a model it cannot simulate.
    pub fn maps(&self, model: &ModelConfig, frames: &[usize]) -> Result<MapSeries, DiagnoseError> {
        let mut contact_only = model.clone();
        contact_only.effects = model.effects.without_sensor();
        let cached = self.cache.lock().ok().and_then(|c| {
            c.iter()
                .find(|(m, f, _)| *m == contact_only && f == frames)
                .map(|(_, _, maps)| maps.clone())
        });
        let mut maps = match cached {
            Some(maps) => maps,
            None => {
                let maps = self.simulate(&contact_only, frames)?;
                self.simulations.fetch_add(1, Ordering::Relaxed);
                if let Ok(mut c) = self.cache.lock() {
                    if c.len() >= CACHE_ENTRIES {
                        c.remove(0);
                    }
                    c.push((contact_only, frames.to_vec(), maps.clone()));
                }
                maps
            }
        };
        model.effects.apply_sensor(&mut maps);
        Ok(maps)
    }

    fn simulate(&self, model: &ModelConfig, frames: &[usize]) -> Result<MapSeries, DiagnoseError> {
        let p = self.prepared;
        let contact = model.contact_model(&p.sole, &p.elements)?;
        let hinge = p.sole.hinge();
        let result = simulate_load_driven(
            &contact,
            &p.elements,
            Some(&hinge),
            &model.effects.loads(&p.loads),
            &LoadDrivenOptions::default(),
            false,
        )
        .map_err(|e| PipelineError::Model {
            reason: format!("simulating the stance: {e}"),
        })?;
        let cells = p.grid.len();
        let mut out = p.measured.clone();
        out.frames_pa.iter_mut().for_each(|v| *v = 0.0);
        let mut rastered: Vec<Option<Vec<f64>>> = vec![None; result.kinematics.len()];
        for &f in frames {
            let Some((j, w)) = p.times_s.get(f).and_then(|&t| bracket(&result.t_s, t)) else {
                continue;
            };
            for k in [j, (j + 1).min(result.kinematics.len().saturating_sub(1))] {
                if rastered.get(k).is_some_and(Option::is_none) {
                    let Some(kin) = result.kinematics.get(k) else {
                        continue;
                    };
                    let forces = element_forces(&contact, p, &result, k);
                    let mut map = Vec::with_capacity(cells);
                    rasterize(
                        &p.sole.mesh,
                        &p.sole.segment,
                        &kin.segment_poses(Some(&hinge)),
                        &forces,
                        &p.grid,
                        &mut map,
                    )
                    .map_err(|e| PipelineError::Model {
                        reason: format!("rasterising simulated frame {k}: {e}"),
                    })?;
                    rastered[k] = Some(map);
                }
            }
            let a = rastered.get(j).and_then(Option::as_ref);
            let b = rastered.get(j + 1).and_then(Option::as_ref).or(a);
            if let (Some(a), Some(b), Some(dst)) =
                (a, b, out.frames_pa.get_mut(f * cells..(f + 1) * cells))
            {
                for ((d, x), y) in dst.iter_mut().zip(a).zip(b) {
                    *d = (1.0 - w) * x + w * y;
                }
            }
        }
        Ok(out)
    }
}
