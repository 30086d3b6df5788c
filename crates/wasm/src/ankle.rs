//! The ankle cartilage solver (seed 002, stancelab-ankle) for JavaScript: an `AnkleStance`
//! holding the model and both EDEM and DEM stances, pressure per talar triangle as a
//! `Float32Array`, and the threshold x ligament-modulus sensitivity sweep for a Web Worker
//! (stepwise, or with a progress callback).
//!
//! Options are a small JSON object (all optional, people's units):
//! `{ "threshold_mm": 3.5, "ligament_mpa": 255, "curve_csv": "<Table 1 columns>", "points": 65 }`.

use serde::Deserialize;
use stancelab_ankle::{
    default_stance, parse_curve_csv, AnkleConfig, AnkleError, AnkleModel, ContactModel,
    ParametricAnkle, SensitivityGrid, SensitivityRun, StancePoint, StanceSolution,
};
use thiserror::Error;
use wasm_bindgen::prelude::{wasm_bindgen, JsError, JsValue};

/// Why an ankle call failed.
#[derive(Debug, Error)]
pub enum AnkleCallError {
    /// The options JSON.
    #[error("ankle options: {0} (expected e.g. {{\"threshold_mm\": 3.5, \"ligament_mpa\": 255}})")]
    Options(String),
    /// The solver.
    #[error(transparent)]
    Solver(#[from] AnkleError),
    /// A model name other than edem or dem.
    #[error("model `{0}` is neither `edem` nor `dem`")]
    Model(String),
    /// A time point past the end.
    #[error("stance point {point} does not exist: the stance has {points} points")]
    Point {
        /// Requested point.
        point: usize,
        /// Number of points.
        points: usize,
    },
}

#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Options {
    threshold_mm: Option<f64>,
    ligament_mpa: Option<f64>,
    curve_csv: Option<String>,
    points: Option<usize>,
}

/// The model, stance and settings of an options object (plain Rust, testable natively).
pub struct AnkleSetup {
    /// Prepared ankle.
    pub model: AnkleModel,
    /// Stance curve.
    pub stance: Vec<StancePoint>,
    /// Settings (model field ignored: both are run).
    pub config: AnkleConfig,
}

impl AnkleSetup {
    /// Parses `options_json` ("" or "{}" for the defaults) and builds the default ankle.
    ///
    /// # Errors
    /// [`AnkleCallError`] for bad JSON, a bad curve or bad settings.
    pub fn new(options_json: &str) -> Result<Self, AnkleCallError> {
        let options: Options = if options_json.trim().is_empty() {
            Options::default()
        } else {
            serde_json::from_str(options_json)
                .map_err(|e| AnkleCallError::Options(e.to_string()))?
        };
        let stance = match &options.curve_csv {
            Some(csv) => parse_curve_csv(csv.as_bytes(), "curve_csv")?,
            None => default_stance(options.points.unwrap_or(65).clamp(2, 1000)),
        };
        let config = AnkleConfig {
            threshold_m: options.threshold_mm.unwrap_or(3.5) * 1e-3,
            ligament_modulus_pa: options.ligament_mpa.unwrap_or(255.0) * 1e6,
            ..AnkleConfig::default()
        };
        config.validate()?;
        Ok(Self {
            model: AnkleModel::new(ParametricAnkle::default().build()?)?,
            stance,
            config,
        })
    }

    /// Runs one model.
    ///
    /// # Errors
    /// The solver's [`AnkleError`].
    pub fn run(&self, model: ContactModel) -> Result<StanceSolution, AnkleCallError> {
        let config = AnkleConfig {
            model,
            ..self.config
        };
        Ok(self.model.simulate(&self.stance, &config)?)
    }
}

fn parse_model(name: &str) -> Result<ContactModel, AnkleCallError> {
    match name.to_ascii_lowercase().as_str() {
        "edem" => Ok(ContactModel::Edem),
        "dem" => Ok(ContactModel::Dem),
        _ => Err(AnkleCallError::Model(name.to_owned())),
    }
}

/// EDEM and DEM over one stance, kept in wasm memory; JS reads summaries and pressure rows.
#[wasm_bindgen]
pub struct AnkleStance {
    setup: AnkleSetup,
    edem: StanceSolution,
    dem: StanceSolution,
}

impl AnkleStance {
    /// Builds and runs both models (plain Rust).
    ///
    /// # Errors
    /// [`AnkleCallError`].
    pub fn try_new(options_json: &str) -> Result<Self, AnkleCallError> {
        let setup = AnkleSetup::new(options_json)?;
        let edem = setup.run(ContactModel::Edem)?;
        let dem = setup.run(ContactModel::Dem)?;
        Ok(Self { setup, edem, dem })
    }

    fn solution(&self, model: &str) -> Result<&StanceSolution, AnkleCallError> {
        Ok(match parse_model(model)? {
            ContactModel::Edem => &self.edem,
            ContactModel::Dem => &self.dem,
        })
    }

    /// Pressure of every talar triangle at `point`, Pa (plain Rust).
    ///
    /// # Errors
    /// A bad model name or a point past the end.
    pub fn try_pressure_pa(&self, model: &str, point: usize) -> Result<Vec<f32>, AnkleCallError> {
        let s = self.solution(model)?;
        let row = s.pressures_at(point).ok_or(AnkleCallError::Point {
            point,
            points: s.points.len(),
        })?;
        Ok(row.iter().map(|&p| p as f32).collect())
    }

    /// Per-point summaries as JSON (plain Rust).
    ///
    /// # Errors
    /// A bad model name.
    pub fn try_summaries_json(&self, model: &str) -> Result<String, AnkleCallError> {
        serde_json::to_string(&self.solution(model)?.points)
            .map_err(|e| AnkleCallError::Options(e.to_string()))
    }
}

#[wasm_bindgen]
impl AnkleStance {
    /// Runs EDEM and DEM on the default parametric ankle with `optionsJson` (see the module doc).
    ///
    /// # Errors
    /// A JS `Error` saying what was wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(options_json: &str) -> Result<AnkleStance, JsError> {
        Self::try_new(options_json).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Number of stance points.
    #[must_use]
    pub fn points(&self) -> usize {
        self.edem.points.len()
    }

    /// Number of talar triangles.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.edem.triangles
    }

    /// Per-point summaries (SI) of `model` ("edem" or "dem") as a JSON array.
    ///
    /// # Errors
    /// A bad model name.
    #[wasm_bindgen(js_name = summariesJson)]
    pub fn summaries_json(&self, model: &str) -> Result<String, JsError> {
        self.try_summaries_json(model)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Active contact area at each point, m2 (for the EDEM vs DEM curves).
    ///
    /// # Errors
    /// A bad model name.
    #[wasm_bindgen(js_name = contactAreasM2)]
    pub fn contact_areas_m2(&self, model: &str) -> Result<Vec<f64>, JsError> {
        let s = self
            .solution(model)
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(s.points.iter().map(|p| p.contact_area_m2).collect())
    }

    /// Stance percentage of each point.
    #[wasm_bindgen(js_name = stancePercent)]
    #[must_use]
    pub fn stance_percent(&self) -> Vec<f64> {
        self.edem.points.iter().map(|p| p.stance_percent).collect()
    }

    /// Pressure of every talar triangle at `point`, Pa, as a fresh `Float32Array`.
    ///
    /// # Errors
    /// A bad model name or a point past the end.
    #[wasm_bindgen(js_name = pressurePa)]
    pub fn pressure_pa(&self, model: &str, point: f64) -> Result<Vec<f32>, JsError> {
        self.try_pressure_pa(model, crate::js::index(point, "point")?)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Talar vertex positions, m, `[x0, y0, z0, ...]` (ankle frame: x anterior, y medial, z up).
    #[wasm_bindgen(js_name = talusPositionsM)]
    #[must_use]
    pub fn talus_positions_m(&self) -> Vec<f64> {
        self.setup
            .model
            .geometry
            .talus
            .positions
            .iter()
            .flat_map(|p| p.to_array())
            .collect()
    }

    /// Talar triangles, zero-based vertex-index triples.
    #[wasm_bindgen(js_name = talusTriangles)]
    #[must_use]
    pub fn talus_triangles(&self) -> Vec<u32> {
        self.setup
            .model
            .geometry
            .talus
            .triangles
            .iter()
            .flatten()
            .copied()
            .collect()
    }
}

/// The sensitivity sweep, one grid node per `step` (a Worker posts progress between steps).
#[wasm_bindgen]
pub struct AnkleSensitivity {
    setup: AnkleSetup,
    run: SensitivityRun,
}

impl AnkleSensitivity {
    /// Prepares the sweep (plain Rust).
    ///
    /// # Errors
    /// [`AnkleCallError`].
    pub fn try_new(
        options_json: &str,
        threshold_steps: usize,
        modulus_steps: usize,
    ) -> Result<Self, AnkleCallError> {
        let setup = AnkleSetup::new(options_json)?;
        let grid = SensitivityGrid {
            threshold_steps,
            modulus_steps,
            ..SensitivityGrid::default()
        };
        Ok(Self {
            setup,
            run: SensitivityRun::new(&grid)?,
        })
    }

    /// Runs up to `nodes` grid nodes; `true` while some remain (plain Rust).
    ///
    /// # Errors
    /// The node's solver error.
    pub fn try_step(&mut self, nodes: usize) -> Result<bool, AnkleCallError> {
        for _ in 0..nodes.max(1) {
            if !self
                .run
                .step(&self.setup.model, &self.setup.stance, &self.setup.config)?
            {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The surface as JSON once all nodes ran (plain Rust).
    ///
    /// # Errors
    /// Nodes still to run.
    pub fn try_result_json(&self) -> Result<String, AnkleCallError> {
        let surface = self.run.clone().finish(&self.setup.config)?;
        serde_json::to_string(&surface).map_err(|e| AnkleCallError::Options(e.to_string()))
    }
}

#[wasm_bindgen]
impl AnkleSensitivity {
    /// A sweep of `thresholdSteps` x `modulusSteps` EDEM stances (2.5-4.5 mm x 200-350 MPa).
    ///
    /// # Errors
    /// Bad options or grid size.
    #[wasm_bindgen(constructor)]
    pub fn new(
        options_json: &str,
        threshold_steps: usize,
        modulus_steps: usize,
    ) -> Result<AnkleSensitivity, JsError> {
        Self::try_new(options_json, threshold_steps, modulus_steps)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Runs up to `nodes` nodes; returns `true` while some remain.
    ///
    /// # Errors
    /// A solver error at a node.
    pub fn step(&mut self, nodes: usize) -> Result<bool, JsError> {
        self.try_step(nodes)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Nodes done.
    #[must_use]
    pub fn done(&self) -> usize {
        self.run.progress().0
    }

    /// Nodes in total.
    #[must_use]
    pub fn total(&self) -> usize {
        self.run.progress().1
    }

    /// The surface (SI: thresholds_m, moduli_pa, peak_pressure_pa row-major, gradients, % changes).
    ///
    /// # Errors
    /// Nodes still to run.
    #[wasm_bindgen(js_name = resultJson)]
    pub fn result_json(&self) -> Result<String, JsError> {
        self.try_result_json()
            .map_err(|e| JsError::new(&e.to_string()))
    }
}

/// The whole sweep in one call, calling `progress(done, total)` after each node (return `false`
/// from it to cancel); returns the surface as JSON. For a Web Worker.
///
/// # Errors
/// Bad options, a solver error, a throwing callback, or a cancel.
#[wasm_bindgen(js_name = ankleSensitivity)]
pub fn ankle_sensitivity(
    options_json: &str,
    threshold_steps: usize,
    modulus_steps: usize,
    progress: &js_sys::Function,
) -> Result<String, JsError> {
    let mut sweep = AnkleSensitivity::new(options_json, threshold_steps, modulus_steps)?;
    loop {
        let more = sweep.step(1)?;
        let answer = progress
            .call2(
                &JsValue::NULL,
                &JsValue::from(sweep.done() as u32),
                &JsValue::from(sweep.total() as u32),
            )
            .map_err(|e| JsError::new(&format!("progress callback threw: {e:?}")))?;
        if answer == JsValue::FALSE {
            return Err(JsError::new(
                "ankle sensitivity cancelled by the progress callback",
            ));
        }
        if !more {
            return sweep.result_json();
        }
    }
}
