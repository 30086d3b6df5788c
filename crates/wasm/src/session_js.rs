//! The JavaScript face of [`SessionCore`]: a `Session` handle with typed-array views over its
//! maps, typed-array series and small plain objects.
//!
//! # View invalidation rule
//! A `*FrameView` is a `Float32Array` over wasm memory. It stays valid until the next call that
//! may allocate in wasm memory: `Trial.fromBytes`, `trial.addKinetics`, `new Session`,
//! `setModel`, `free`, and every method that returns a plain object, a string, a string array or
//! a new typed array. The `*FrameView`, `*FrameInto`, `maxKpa`, `maxAbsDifferenceKpa`,
//! `peakCell` calls and the number getters never allocate. A view made stale by memory growth
//! has a detached buffer: `length` 0, reads `undefined`.

use js_sys::Float32Array;
use stancelab_pipeline::{ModelConfig, PrepareOptions};
use wasm_bindgen::prelude::{wasm_bindgen, JsError, JsValue};

use crate::frames::Which;
use crate::js::{from_js, index, to_js};
use crate::session::{SessionCore, SessionError, SESSION_MAX_VALUES};
use crate::trial::Trial;

/// What `new Session(trial, options)` may be told.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SessionOptions {
    /// Which footprint to compare (0-based, as `trial.info().footprints` lists them); default:
    /// the first complete one.
    stance: Option<usize>,
    /// Where the loads come from (`"force_plate"` or `"pressure"`); default: the force plate
    /// when it covers the stance over the grid, else the maps.
    drive: Option<stancelab_pipeline::Drive>,
    /// Which foot (`"left"` or `"right"`), overriding the trial and the footprint's cues;
    /// default: the trial's, else the cues'.
    side: Option<stancelab_core::geometry::Side>,
    /// The model; default: [`ModelConfig::default`].
    model: ModelConfig,
}

/// How a `Session` and a `Simulator` of the page prepare a trial: the same options, so that a
/// simulator's maps fit its session, and the page's memory bound.
fn page_prepare_options(
    stance: Option<usize>,
    drive: Option<stancelab_pipeline::Drive>,
    side: Option<stancelab_core::geometry::Side>,
) -> PrepareOptions {
    PrepareOptions {
        stance,
        drive,
        side,
        max_prepared_values: Some(SESSION_MAX_VALUES),
    }
}

fn which(text: &str) -> Result<Which, SessionError> {
    Which::parse(text).ok_or_else(|| SessionError::Which(text.to_owned()))
}

/// A trial prepared, simulated and compared, kept in wasm memory. Free it with `.free()`.
///
/// Maps are kPa, rows x cols row-major, one per frame of the measured recording.
/// `*FrameView(f)` returns a `Float32Array` over wasm memory (no copy): valid until the next
/// call that may allocate (`Trial.fromBytes`, `addKinetics`, `new Session`, `setModel`, `free`,
/// and any method returning an object, string or new typed array); after memory growth a stale
/// view is detached (`length` 0). `*FrameInto(f, out)` copies into the caller's buffer.
#[derive(Debug)]
#[wasm_bindgen]
pub struct Session {
    core: SessionCore,
}

impl Session {
    fn frame(&self, which: Which, f: usize) -> Result<&[f32], JsError> {
        Ok(self.core.frame(which, f)?)
    }

    fn view(&self, which: Which, f: usize) -> Result<Float32Array, JsError> {
        let frame = self.frame(which, f)?;
        // SAFETY: the view aliases `frame` in wasm memory; the slice lives as long as `self`,
        // and the module documents that a view is valid only until the next allocating call
        // (the view invalidation rule above). No Rust code reads or writes through it.
        Ok(unsafe { Float32Array::view(frame) })
    }

    fn copy_into(&self, which: Which, f: usize, out: &Float32Array) -> Result<(), JsError> {
        let frame = self.frame(which, f)?;
        let len = out.length() as usize;
        if len != frame.len() {
            return Err(SessionError::Buffer {
                len,
                cells: frame.len(),
            }
            .into());
        }
        out.copy_from(frame);
        Ok(())
    }
}

#[wasm_bindgen]
impl Session {
    /// Prepares `trial` (stance, instants, foot frame, masks, sole, loads), simulates it with
    /// `options.model` and compares: `options` is `{stance?: number, drive?: "force_plate" | "pressure", model?: ModelConfig}`.
    /// The trial stays usable and may be freed independently.
    ///
    /// # Errors
    /// Throws an `Error` naming the step that failed and why.
    #[wasm_bindgen(constructor)]
    pub fn new(trial: &Trial, options: Option<JsValue>) -> Result<Session, JsError> {
        let options: SessionOptions = from_js(options, "session options")?;
        let core = SessionCore::new(
            trial.data(),
            trial.file(),
            &page_prepare_options(options.stance, options.drive, options.side),
            options.model,
        )?;
        Ok(Self { core })
    }

    /// Re-simulates and re-compares with `config` (a `ModelConfig` object; missing keys take
    /// their defaults). On an error the session keeps its model and results.
    ///
    /// # Errors
    /// Throws an `Error` for an unknown key, a bad parameter or a failed simulation.
    #[wasm_bindgen(js_name = setModel)]
    pub fn set_model(&mut self, config: JsValue) -> Result<(), JsError> {
        let model: ModelConfig = from_js(Some(config), "model")?;
        Ok(self.core.set_model(model)?)
    }

    /// Takes `framesPa` (what `simulator.simulate(config)` returned, for a `Simulator` of the
    /// same trial, stance and drive, typically in a worker) as this session's simulation of
    /// `config`, and re-compares: `setModel` without simulating, so the page's thread never
    /// waits for a simulation. On an error the session keeps its model and results.
    ///
    /// # Errors
    /// Throws an `Error` for an unknown key, maps of another size or with a negative or
    /// non-finite pressure.
    #[wasm_bindgen(js_name = adoptSimulation)]
    pub fn adopt_simulation(
        &mut self,
        config: JsValue,
        frames_pa: &js_sys::Float64Array,
    ) -> Result<(), JsError> {
        self.core.check_simulated_len(frames_pa.length() as usize)?;
        let model: ModelConfig = from_js(Some(config), "model")?;
        Ok(self.core.adopt(model, frames_pa.to_vec())?)
    }

    /// The current model with every default filled.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    pub fn model(&self) -> Result<JsValue, JsError> {
        to_js(self.core.model())
    }

    /// `dem`, `dem_regional`, `neptune` or `hyperelastic`.
    #[wasm_bindgen(getter, js_name = modelName)]
    pub fn model_name(&self) -> String {
        self.core.model().name().to_owned()
    }

    /// Frames the session holds: the compared footprint's stance and 3 frames either side
    /// (recording frames `firstFrame..firstFrame + frameCount`; the simulated maps have the
    /// same).
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> usize {
        self.core.maps().frame_count()
    }

    /// Grid rows.
    #[wasm_bindgen(getter)]
    pub fn rows(&self) -> usize {
        self.core.prepared().measured().rows
    }

    /// Grid columns.
    #[wasm_bindgen(getter)]
    pub fn cols(&self) -> usize {
        self.core.prepared().measured().cols
    }

    /// Cells per frame (rows x cols).
    #[wasm_bindgen(getter)]
    pub fn cells(&self) -> usize {
        self.core.maps().cells()
    }

    /// Distance between row centres, m.
    #[wasm_bindgen(getter, js_name = rowPitchM)]
    pub fn row_pitch_m(&self) -> f64 {
        self.core.prepared().measured().row_pitch_m
    }

    /// Distance between column centres, m.
    #[wasm_bindgen(getter, js_name = colPitchM)]
    pub fn col_pitch_m(&self) -> f64 {
        self.core.prepared().measured().col_pitch_m
    }

    /// Area one cell's pressure acts on, m2.
    #[wasm_bindgen(getter, js_name = cellAreaM2)]
    pub fn cell_area_m2(&self) -> f64 {
        self.core.prepared().measured().cell_area_m2
    }

    /// Frame rate, Hz.
    #[wasm_bindgen(getter, js_name = rateHz)]
    pub fn rate_hz(&self) -> f64 {
        self.core.prepared().measured().rate_hz
    }

    /// Time of frame 0, s.
    #[wasm_bindgen(getter, js_name = startTimeS)]
    pub fn start_time_s(&self) -> f64 {
        self.core.prepared().measured().start_time_s
    }

    /// `left` or `right`.
    #[wasm_bindgen(getter)]
    pub fn side(&self) -> String {
        match self.core.prepared().side() {
            stancelab_core::geometry::Side::Left => "left",
            stancelab_core::geometry::Side::Right => "right",
        }
        .to_owned()
    }

    /// `force_plate` or `pressure`: where the simulation's loads come from.
    #[wasm_bindgen(getter)]
    pub fn drive(&self) -> String {
        match self.core.prepared().drive() {
            stancelab_pipeline::Drive::ForcePlate => "force_plate",
            stancelab_pipeline::Drive::Pressure => "pressure",
        }
        .to_owned()
    }

    /// `markers` or `footprint`: how the foot frame was found.
    #[wasm_bindgen(getter)]
    pub fn registration(&self) -> String {
        match self.core.prepared().registration() {
            stancelab_pipeline::Registration::Markers => "markers",
            stancelab_pipeline::Registration::Footprint => "footprint",
        }
        .to_owned()
    }

    /// The recording frame of the session's frame 0: the session holds the compared
    /// footprint's frames only (its stance and 3 frames either side).
    #[wasm_bindgen(getter, js_name = firstFrame)]
    pub fn first_frame(&self) -> usize {
        self.core.prepared().first_frame()
    }

    /// Index of the compared footprint among `stances()` (frames of the recording).
    #[wasm_bindgen(getter, js_name = stanceIndex)]
    pub fn stance_index(&self) -> usize {
        self.core.prepared().stance_index()
    }

    /// Why markers or a plate present in the trial were not used.
    pub fn notes(&self) -> Vec<String> {
        self.core.prepared().notes().to_vec()
    }

    /// Time of every frame, s.
    #[wasm_bindgen(js_name = frameTimesS)]
    pub fn frame_times_s(&self) -> Vec<f64> {
        self.core.prepared().times_s().to_vec()
    }

    /// Per cell 1 where a sensor is, 0 where none is.
    #[wasm_bindgen(js_name = sensorMask)]
    pub fn sensor_mask(&self) -> Vec<u8> {
        let mask = &self.core.prepared().measured().sensor_mask;
        mask.iter().map(|&s| u8::from(s)).collect()
    }

    /// Every stance found: `{first, end, start_s, end_s, complete}[]`, `end` exclusive.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    pub fn stances(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.prepared().stances())
    }

    /// The compared stance: `{first, end, start_s, end_s, complete}`.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    pub fn stance(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.prepared().stance())
    }

    /// The four instants: `{name, frame, time_s, stance_fraction}[]`, IC, LR, MS, PO.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    pub fn instants(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.instants())
    }

    /// How the instants were found: `{peak_method, midstance_method}`.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    #[wasm_bindgen(js_name = instantMethods)]
    pub fn instant_methods(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.instant_methods())
    }

    /// Region names of `scheme` (`subarea` or `fine`), in mask order.
    ///
    /// # Errors
    /// Throws for another scheme.
    #[wasm_bindgen(js_name = regionNames)]
    pub fn region_names(&self, scheme: &str) -> Result<Vec<String>, JsError> {
        Ok(SessionCore::region_names(scheme)?
            .into_iter()
            .map(str::to_owned)
            .collect())
    }

    /// Per cell: 0 outside every region of `scheme`, k for `regionNames(scheme)[k - 1]`.
    ///
    /// # Errors
    /// Throws for another scheme.
    #[wasm_bindgen(js_name = regionMask)]
    pub fn region_mask(&self, scheme: &str) -> Result<Vec<u8>, JsError> {
        Ok(self.core.region_mask(scheme)?)
    }

    /// Measured frame `f`, kPa, as a view over wasm memory (see the invalidation rule).
    ///
    /// # Errors
    /// Throws past the last frame.
    #[wasm_bindgen(js_name = measuredFrameView)]
    pub fn measured_frame_view(&self, frame: f64) -> Result<Float32Array, JsError> {
        self.view(Which::Measured, index(frame, "frame")?)
    }

    /// Simulated frame `f`, kPa, as a view over wasm memory.
    ///
    /// # Errors
    /// Throws past the last frame.
    #[wasm_bindgen(js_name = simulatedFrameView)]
    pub fn simulated_frame_view(&self, frame: f64) -> Result<Float32Array, JsError> {
        self.view(Which::Simulated, index(frame, "frame")?)
    }

    /// Simulated minus measured frame `f`, kPa, as a view over wasm memory.
    ///
    /// # Errors
    /// Throws past the last frame.
    #[wasm_bindgen(js_name = differenceFrameView)]
    pub fn difference_frame_view(&self, frame: f64) -> Result<Float32Array, JsError> {
        self.view(Which::Difference, index(frame, "frame")?)
    }

    /// Copies measured frame `f`, kPa, into `out` (length `cells`).
    ///
    /// # Errors
    /// Throws past the last frame or for a buffer of another length.
    #[wasm_bindgen(js_name = measuredFrameInto)]
    pub fn measured_frame_into(&self, frame: f64, out: &Float32Array) -> Result<(), JsError> {
        self.copy_into(Which::Measured, index(frame, "frame")?, out)
    }

    /// Copies simulated frame `f`, kPa, into `out`.
    ///
    /// # Errors
    /// Throws past the last frame or for a buffer of another length.
    #[wasm_bindgen(js_name = simulatedFrameInto)]
    pub fn simulated_frame_into(&self, frame: f64, out: &Float32Array) -> Result<(), JsError> {
        self.copy_into(Which::Simulated, index(frame, "frame")?, out)
    }

    /// Copies simulated minus measured frame `f`, kPa, into `out`.
    ///
    /// # Errors
    /// Throws past the last frame or for a buffer of another length.
    #[wasm_bindgen(js_name = differenceFrameInto)]
    pub fn difference_frame_into(&self, frame: f64, out: &Float32Array) -> Result<(), JsError> {
        self.copy_into(Which::Difference, index(frame, "frame")?, out)
    }

    /// Largest measured or simulated value over every frame, kPa: the shared colour scale.
    #[wasm_bindgen(js_name = maxKpa)]
    pub fn max_kpa(&self) -> f32 {
        self.core.maps().max_kpa()
    }

    /// Largest |simulated - measured| over every frame, kPa.
    #[wasm_bindgen(js_name = maxAbsDifferenceKpa)]
    pub fn max_abs_difference_kpa(&self) -> f32 {
        self.core.maps().max_abs_difference_kpa()
    }

    /// Cell of frame `f`'s largest value of `which` (`measured`, `simulated`, or `difference`:
    /// largest magnitude); -1 when the frame is all zero.
    ///
    /// # Errors
    /// Throws for an unknown map or past the last frame.
    #[wasm_bindgen(js_name = peakCell)]
    pub fn peak_cell(&self, which_map: &str, frame: f64) -> Result<i32, JsError> {
        let f = index(frame, "frame")?;
        let w = which(which_map)?;
        self.frame(w, f)?;
        Ok(self
            .core
            .maps()
            .peak_cell(w, f)
            .and_then(|c| i32::try_from(c).ok())
            .unwrap_or(-1))
    }

    /// One value per frame of `quantity` (`force_n`, `peak_kpa`, `contact_area_cm2`, `cop_x_m`,
    /// `cop_y_m`, `cop_lab_x_m`, `cop_lab_y_m`) of the `measured` or `simulated` maps.
    ///
    /// # Errors
    /// Throws for an unknown quantity or map.
    pub fn series(&self, quantity: &str, which_map: &str) -> Result<Vec<f64>, JsError> {
        Ok(self.core.series(quantity, which_map)?)
    }

    /// Seed 000's foot frame in the grid frame: `{origin_m: [x, y], anterior: [ux, uy],
    /// medial: [vx, vy], length_m, width_m}` (m, unit vectors).
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    #[wasm_bindgen(js_name = footFrame)]
    pub fn foot_frame(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.foot_axes())
    }

    /// The whole `stancelab compare --json` document (per-frame arrays included) as a JSON
    /// string, for export; `trial` is the file name given to `Trial.fromBytes`.
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    #[wasm_bindgen(js_name = resultsJson)]
    pub fn results_json(&self) -> Result<String, JsError> {
        Ok(self.core.results_json()?.to_string())
    }

    /// Seed 000's metrics (the `comparison` of `stancelab compare --json` without its per-frame
    /// arrays; each entry has its `area_name`).
    ///
    /// # Errors
    /// Throws if it cannot be converted (it always can).
    pub fn statistics(&self) -> Result<JsValue, JsError> {
        to_js(&self.core.statistics_json()?)
    }

    /// The comparison's per-frame series of one area over the compared stance: `area`
    /// (`foot`, `forefoot`, `midfoot`, `hindfoot`), `which` (`measured`, `simulated`),
    /// `quantity` (`peak_kpa`, `force_n`, `contact_area_cm2`).
    ///
    /// # Errors
    /// Throws for an unknown name.
    #[wasm_bindgen(js_name = areaSeries)]
    pub fn area_series(
        &self,
        area: &str,
        which_map: &str,
        quantity: &str,
    ) -> Result<Vec<f64>, JsError> {
        Ok(self.core.area_series(area, which_map, quantity)?)
    }
}

/// The model with every default filled: the linear law (`kind` `linear` or omitted),
/// `neptune` (seed 004 Table II) or `hyperelastic` (Cheung et al. 2005), no friction.
///
/// # Errors
/// Throws for another kind.
#[wasm_bindgen(js_name = defaultModel)]
pub fn default_model(kind: Option<String>) -> Result<JsValue, JsError> {
    to_js(&crate::model::default_model(
        kind.as_deref().unwrap_or("linear"),
    )?)
}

/// What `new Simulator(trial, options)` may be told: the `Session` options that decide what is
/// simulated.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SimulatorOptions {
    /// Which footprint (0-based); default: the first complete one.
    stance: Option<usize>,
    /// Where the loads come from (`"force_plate"` or `"pressure"`); default as `Session`'s.
    drive: Option<stancelab_pipeline::Drive>,
    /// Which foot (`"left"` or `"right"`); default as `Session`'s.
    side: Option<stancelab_core::geometry::Side>,
}

/// A trial prepared for simulation alone: what a worker holds to simulate models for a
/// page's `Session` (same trial, stance and drive), which adopts the maps with
/// `adoptSimulation`. Preparing does not simulate. Free it with `.free()`.
#[derive(Debug)]
#[wasm_bindgen]
pub struct Simulator {
    prepared: stancelab_pipeline::PreparedTrial,
}

#[wasm_bindgen]
impl Simulator {
    /// Prepares `trial` (it is not borrowed) with `options` (`{ stance, drive, side }`, as
    /// `Session`'s).
    ///
    /// # Errors
    /// Throws an `Error` naming the step that failed (as `new Session`).
    #[wasm_bindgen(constructor)]
    pub fn new(trial: &Trial, options: Option<JsValue>) -> Result<Simulator, JsError> {
        let options: SimulatorOptions = from_js(options, "simulator options")?;
        let prepared = stancelab_pipeline::prepare(
            trial.data(),
            &page_prepare_options(options.stance, options.drive, options.side),
        )
        .map_err(SessionError::from)?;
        Ok(Self { prepared })
    }

    /// The simulated maps of `config` (a `ModelConfig` object), Pa, frames x rows x cols over
    /// the prepared frames, as a new `Float64Array`.
    ///
    /// # Errors
    /// Throws an `Error` for an unknown key, a bad parameter or a failed simulation.
    pub fn simulate(&self, config: JsValue) -> Result<js_sys::Float64Array, JsError> {
        let model: ModelConfig = from_js(Some(config), "model")?;
        let simulation = self.prepared.simulate(&model).map_err(SessionError::from)?;
        Ok(js_sys::Float64Array::from(
            simulation.simulated.frames_pa.as_slice(),
        ))
    }
}
