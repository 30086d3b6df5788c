//! Measured trials for JavaScript: any importable file from its bytes, kept in wasm memory
//! behind a [`Trial`] handle, with a small summary (`info()`) as a plain object.
//!
//! The files are read by `stancelab_trial::read_any`, as `stancelab info` / `stancelab import`
//! read them from disk; here the page hands over the bytes.

use stancelab_core::text::one_line;
use stancelab_pipeline::TrialSummary;
use stancelab_trial::{add_kinetics, read_any, read_kinetics, FileKind, KineticsParts};
pub use stancelab_trial::{PitchMm, ReadError as TrialLoadError, ReadOptions as TrialOptions};
use wasm_bindgen::prelude::{wasm_bindgen, JsError, JsValue};

use crate::js::{from_js, to_js};

/// The program the provenance of kinetics files read here names.
const READER: &str = "stancelab-wasm";

/// A measured trial read from a file's bytes.
#[derive(Debug)]
#[wasm_bindgen]
pub struct Trial {
    pub(crate) trial: stancelab_trial::Trial,
    file: String,
    kind: FileKind,
}

impl Trial {
    /// Reads any importable file: a pressure recording or bundle, or a kinetics file alone.
    ///
    /// # Errors
    /// [`TrialLoadError`] with the reader's message (file, line, frame and the fix).
    pub fn read(bytes: &[u8], name: &str, options: &TrialOptions) -> Result<Self, TrialLoadError> {
        let options = TrialOptions {
            reader: READER,
            ..options.clone()
        };
        let (trial, kind) = read_any(bytes, name, &options)?;
        Ok(Self {
            trial,
            file: name.to_owned(),
            kind,
        })
    }

    /// Adds the force plates and markers of a kinetics file, as `stancelab import --grf
    /// --markers` does (markers replace any the trial had).
    ///
    /// # Errors
    /// [`TrialLoadError`] for a file that is not kinetics, holds neither, or does not combine;
    /// the trial is then unchanged.
    pub fn add_kinetics(&mut self, bytes: &[u8], name: &str) -> Result<(), TrialLoadError> {
        let options = TrialOptions {
            reader: READER,
            ..TrialOptions::default()
        };
        let (extra, _) = read_kinetics(bytes, name, &options)?;
        self.trial = add_kinetics(&self.trial, extra, name, KineticsParts::Both)?;
        Ok(())
    }

    /// The trial read.
    #[must_use]
    pub fn data(&self) -> &stancelab_trial::Trial {
        &self.trial
    }

    /// The file name it was read from.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The summary `info()` returns (the short [`TrialSummary`]).
    #[must_use]
    pub fn summary(&self) -> TrialSummary {
        TrialSummary::of(&self.trial, &self.file, self.kind)
    }
}

#[wasm_bindgen]
impl Trial {
    /// Reads a trial from a file's bytes: any format `stancelab_trial::read_any` reads
    /// (pressure recordings, bundles, or a kinetics file alone); a `.npy` needs
    /// `{pitch_mm, rate_hz, units}`. `fileName` picks the format when the bytes do not and names
    /// the file in messages.
    ///
    /// # Errors
    /// Throws an `Error` with the importer's message.
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(
        bytes: &[u8],
        file_name: &str,
        options: Option<JsValue>,
    ) -> Result<Trial, JsError> {
        let options: TrialOptions = from_js(options, "trial options")?;
        Self::read(bytes, file_name, &options).map_err(|e| JsError::new(&one_line(&e.to_string())))
    }

    /// Adds the force plates and markers of a `.mot`/`.sto`, `.trc` or `.c3d` file.
    ///
    /// # Errors
    /// Throws an `Error` with the reader's message; the trial is then unchanged.
    #[wasm_bindgen(js_name = addKinetics)]
    pub fn add_kinetics_js(&mut self, bytes: &[u8], file_name: &str) -> Result<(), JsError> {
        self.add_kinetics(bytes, file_name)
            .map_err(|e| JsError::new(&one_line(&e.to_string())))
    }

    /// What the file holds, as a plain object (the keys of `stancelab info --json`).
    ///
    /// # Errors
    /// Throws if the summary cannot be converted (it always can).
    pub fn info(&self) -> Result<JsValue, JsError> {
        to_js(&self.summary())
    }

    /// Per-frame total load of the first pressure recording, N (empty without one, or for
    /// sensors without areas).
    #[wasm_bindgen(js_name = totalForceN)]
    pub fn total_force_n(&self) -> Vec<f64> {
        self.trial
            .pressure
            .first()
            .and_then(|p| p.total_force_series_n().ok())
            .unwrap_or_default()
    }
}
