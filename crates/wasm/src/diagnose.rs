//! The discrepancy workflow for the page's "Diagnose" panel (run in a Web Worker,
//! `web/diagnose_worker.js`): the diagnosis as JSON (small), the residual maps before and
//! after as one `Float32Array` per frame (kPa, simulated minus measured, row-major), and the
//! sole's plan outline the personal relief is drawn over.

use stancelab_core::geometry::Side;
use stancelab_diagnose::{diagnose_with_progress, DiagnoseOptions, Diagnosis, Progress};
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions, PreparedTrial, Simulation};
use wasm_bindgen::prelude::{wasm_bindgen, JsError, JsValue};

use crate::js::from_js;
use crate::trial::Trial;

/// A finished diagnosis with its residual maps.
#[wasm_bindgen]
pub struct DiagnoseResult {
    json: String,
    final_model_json: String,
    rows: usize,
    cols: usize,
    frames: Vec<usize>,
    before_kpa: Vec<f32>,
    after_kpa: Vec<f32>,
    sole_outline_m: Vec<f64>,
    personal_outline_m: Vec<f64>,
}

fn residuals_kpa(
    prepared: &PreparedTrial,
    sim: &Simulation,
    frames: &[usize],
) -> Result<Vec<f32>, String> {
    let cells = prepared.measured().rows * prepared.measured().cols;
    let mut out = Vec::with_capacity(frames.len() * cells);
    for &f in frames {
        let range = f * cells..(f + 1) * cells;
        let (Some(s), Some(m)) = (
            sim.simulated.frames_pa.get(range.clone()),
            prepared.measured().frames_pa.get(range),
        ) else {
            return Err(format!("frame {f} is outside the simulated maps"));
        };
        out.extend(s.iter().zip(m).map(|(s, m)| ((s - m) * 1e-3) as f32));
    }
    Ok(out)
}

/// Runs the workflow on footprint `stance` of `trial` (`None`: the first complete one) from
/// `model`; `progress(p)` gets `{step, stage, fraction_of_step}` before each refit.
///
/// # Errors
/// The pipeline's or the diagnosis's message (stance too short, model not simulable).
pub fn run(
    trial: &stancelab_trial::Trial,
    model: &ModelConfig,
    stance: Option<usize>,
    side: Option<Side>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<DiagnoseResult, String> {
    let options = PrepareOptions {
        stance,
        side,
        max_prepared_values: Some(crate::session::SESSION_MAX_VALUES),
        ..PrepareOptions::default()
    };
    let prepared = prepare(trial, &options).map_err(|e| e.to_string())?;
    let d: Diagnosis =
        diagnose_with_progress(&prepared, model, &DiagnoseOptions::default(), progress)
            .map_err(|e| e.to_string())?;
    let frames: Vec<usize> = (prepared.stance().first
        ..prepared.stance().end.min(prepared.measured().frame_count()))
        .collect();
    let final_model_json = serde_json::to_string(&d.final_model).map_err(|e| e.to_string())?;
    let personal_outline_m = match &d.final_model.outline {
        Some(warp) if !warp.is_identity() => prepared
            .sole()
            .outline
            .iter()
            .flat_map(|p| warp.apply(*p).to_array())
            .collect(),
        _ => Vec::new(),
    };
    let reported = d.report(&prepared).map_err(|e| e.to_string())?;
    let before_kpa = residuals_kpa(&prepared, &reported.before, &frames)?;
    let after_kpa = residuals_kpa(&prepared, &reported.after, &frames)?;
    let json = serde_json::to_string(&reported.report).map_err(|e| e.to_string())?;
    let sole_outline_m = prepared
        .sole()
        .outline
        .iter()
        .flat_map(|p| p.to_array())
        .collect();
    Ok(DiagnoseResult {
        json,
        final_model_json,
        rows: prepared.measured().rows,
        cols: prepared.measured().cols,
        frames,
        before_kpa,
        after_kpa,
        sole_outline_m,
        personal_outline_m,
    })
}

/// Diagnoses a loaded trial. `model` is a `ModelConfig` object (or undefined); `progress` an
/// optional function called with `{step, stage, fraction_of_step}`; `stance` the footprint
/// (0-based, as `trial.info().footprints` lists them; undefined: the first complete one);
/// `side` `"left"` or `"right"` to override the foot the trial declares or its footprint reads
/// (undefined: theirs).
///
/// # Errors
/// Throws an `Error` with the message of the step that failed, or for another side.
#[wasm_bindgen(js_name = diagnoseTrial)]
pub fn diagnose_trial(
    trial: &Trial,
    model: Option<JsValue>,
    progress: Option<js_sys::Function>,
    stance: Option<usize>,
    side: Option<String>,
) -> Result<DiagnoseResult, JsError> {
    let model: ModelConfig = from_js(model, "model")?;
    let side = match side.as_deref() {
        None => None,
        Some("left") => Some(Side::Left),
        Some("right") => Some(Side::Right),
        Some(other) => {
            return Err(JsError::new(&format!(
                "side `{}` is neither `left` nor `right`",
                stancelab_core::text::quote(other, 40)
            )))
        }
    };
    let mut report = |p: &Progress| {
        if let (Some(f), Ok(v)) = (progress.as_ref(), serde_wasm_bindgen::to_value(p)) {
            // A throwing progress callback must not abort the diagnosis.
            if f.call1(&JsValue::NULL, &v).is_err() {}
        }
    };
    run(&trial.trial, &model, stance, side, &mut report).map_err(|e| JsError::new(&e))
}

#[wasm_bindgen]
impl DiagnoseResult {
    /// The diagnosis as JSON (steps, candidates and evidence, calibrations, seed 000 error
    /// tables before and after; errors in kPa).
    #[must_use]
    pub fn json(&self) -> String {
        self.json.clone()
    }

    /// The final model as JSON (a `ModelConfig`, the page's new current model).
    #[wasm_bindgen(js_name = finalModelJson)]
    #[must_use]
    pub fn final_model_json(&self) -> String {
        self.final_model_json.clone()
    }

    /// Grid rows.
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Grid columns.
    #[wasm_bindgen(getter)]
    #[must_use]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Stance frames with residual maps.
    #[wasm_bindgen(getter, js_name = frameCount)]
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The prepared sole's plan outline in the sole frame (the frame of the final model's
    /// `relief`: x anterior from the heel, y to the left), m: a new `Float64Array`
    /// `[x0, y0, x1, y1, ...]`, counter-clockwise seen from above, first point not repeated.
    #[wasm_bindgen(js_name = soleOutlineM)]
    #[must_use]
    pub fn sole_outline_m(&self) -> Vec<f64> {
        self.sole_outline_m.clone()
    }

    /// The final model's personal outline ([`ModelConfig::outline`] applied to the prepared
    /// sole's outline), in the same frame and order as [`DiagnoseResult::sole_outline_m`];
    /// empty when the final model keeps the generic outline. The relief lies on this sole.
    #[wasm_bindgen(js_name = personalOutlineM)]
    #[must_use]
    pub fn personal_outline_m(&self) -> Vec<f64> {
        self.personal_outline_m.clone()
    }

    /// Residual map (kPa) of stance frame `k` before (`after = false`) or after the named
    /// effects: a new `Float32Array` of rows x cols (empty for `k` out of range).
    #[wasm_bindgen(js_name = residualKpa)]
    #[must_use]
    pub fn residual_kpa(&self, k: usize, after: bool) -> Vec<f32> {
        let n = self.rows * self.cols;
        let src = if after {
            &self.after_kpa
        } else {
            &self.before_kpa
        };
        src.get(k * n..(k + 1) * n)
            .map(<[f32]>::to_vec)
            .unwrap_or_default()
    }
}
