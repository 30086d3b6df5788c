//! The forward model of the fit loop: the pipeline's frame-subset simulation
//! ([`stancelab_pipeline::PreparedTrial::simulate_frames`]) with the last contact simulations
//! reused when only sensor effects change.
//!
//! Work run side by side (the screening of candidates, the refits of finalists) runs on
//! [`Forward::fork`]s: each sees the cache as it was at the fork and fills its own, and
//! [`Forward::join`] takes their simulations back in the order of the work, not of the threads.
//! So which simulations are reused, and how many are run, is the same at any thread count and
//! in wasm.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use stancelab_compare::MapSeries;
use stancelab_pipeline::{ModelConfig, PreparedTrial, Simulation};

use crate::error::DiagnoseError;

/// Contact simulations kept for sensor-only changes (a candidate's screening and the
/// parallel Jacobian columns of sensor parameters reuse them).
const CACHE_ENTRIES: usize = 8;

/// One cached contact simulation: the contact-only model, the frames and their maps.
type CacheEntry = Arc<(ModelConfig, Vec<usize>, MapSeries)>;

/// Simulates models of one prepared trial. Shared between threads: the cache of recent contact
/// simulations sits behind a lock and the count is atomic.
pub struct Forward<'a> {
    prepared: &'a PreparedTrial,
    /// The last [`CACHE_ENTRIES`] contact simulations, oldest first.
    cache: Mutex<VecDeque<CacheEntry>>,
    /// The simulations this forward model ran itself, oldest first (the last
    /// [`CACHE_ENTRIES`]), for [`Forward::join`].
    ran: Mutex<VecDeque<CacheEntry>>,
    simulations: AtomicUsize,
}

/// Appends `entry` to `queue`, dropping the oldest beyond [`CACHE_ENTRIES`].
fn push_bounded(queue: &mut VecDeque<CacheEntry>, entry: CacheEntry) {
    if queue.len() >= CACHE_ENTRIES {
        queue.pop_front();
    }
    queue.push_back(entry);
}

impl<'a> Forward<'a> {
    /// A forward model of `prepared`.
    #[must_use]
    pub fn new(prepared: &'a PreparedTrial) -> Self {
        Self {
            prepared,
            cache: Mutex::new(VecDeque::with_capacity(CACHE_ENTRIES)),
            ran: Mutex::new(VecDeque::with_capacity(CACHE_ENTRIES)),
            simulations: AtomicUsize::new(0),
        }
    }

    /// A forward model of the same trial for one piece of work run beside others: it starts
    /// from this cache as it is now and counts its own simulations. Give it back with
    /// [`Forward::join`].
    #[must_use]
    pub fn fork(&self) -> Self {
        let cache = self.cache.lock().map(|c| c.clone()).unwrap_or_default();
        Self {
            prepared: self.prepared,
            cache: Mutex::new(cache),
            ran: Mutex::new(VecDeque::with_capacity(CACHE_ENTRIES)),
            simulations: AtomicUsize::new(0),
        }
    }

    /// Takes back `forks` (in the order of the work they did): their simulations are counted
    /// here and the ones they ran enter this cache, the last fork's last.
    pub fn join(&self, forks: Vec<Self>) {
        for fork in forks {
            self.simulations
                .fetch_add(fork.simulations(), Ordering::Relaxed);
            let ran = fork.ran.into_inner().unwrap_or_default();
            if let (Ok(mut cache), Ok(mut mine)) = (self.cache.lock(), self.ran.lock()) {
                for entry in ran {
                    push_bounded(&mut cache, Arc::clone(&entry));
                    push_bounded(&mut mine, entry);
                }
            }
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
                .find(|e| e.0 == contact_only && e.1 == frames)
                .map(|e| e.2.clone())
        });
        let mut maps = match cached {
            Some(maps) => maps,
            None => {
                let maps = self.simulate(&contact_only, frames)?;
                self.simulations.fetch_add(1, Ordering::Relaxed);
                let entry = Arc::new((contact_only, frames.to_vec(), maps.clone()));
                if let (Ok(mut cache), Ok(mut ran)) = (self.cache.lock(), self.ran.lock()) {
                    push_bounded(&mut cache, Arc::clone(&entry));
                    push_bounded(&mut ran, entry);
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
