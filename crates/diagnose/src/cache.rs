//! The forward model of the fit loop: the pipeline's frame-subset simulation
//! ([`stancelab_pipeline::PreparedTrial::simulate_frames`]) with the last contact simulations
//! reused when only sensor effects change.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use stancelab_compare::MapSeries;
use stancelab_pipeline::{ModelConfig, PreparedTrial, Simulation};

use crate::error::DiagnoseError;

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

    /// The full simulation of `model` (every frame, element forces and kinematics kept), not
    /// cached.
    ///
    /// # Errors
    /// The pipeline's, for a model it cannot simulate.
    pub fn simulation(&self, model: &ModelConfig) -> Result<Simulation, DiagnoseError> {
        let s = self.prepared.simulate(model)?;
        self.simulations.fetch_add(1, Ordering::Relaxed);
        Ok(s)
    }

    fn simulate(&self, model: &ModelConfig, frames: &[usize]) -> Result<MapSeries, DiagnoseError> {
        Ok(self.prepared.simulate_frames(model, frames)?)
    }
}
