//! The document of a trial run through `stancelab-pipeline`.

use stancelab_pipeline::{ModelConfig, PreparedTrial, Simulation};

use crate::build::{build_document, ResultsInput};
use crate::document::{ModelSection, ResultsDocument, TrialSection};
use crate::error::ResultsError;

fn json_name<T: serde::Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(e) => e.to_string(),
    }
}

/// The document of `prepared` simulated as `simulation` under `model`; `file` and `subject`
/// name the trial, at most `max_frames` simulation frames are kept.
///
/// The sole section is the sole the simulation ran on: the prepared sole with the model's
/// personal relief added ([`ModelConfig::shaped_sole`]), so a viewer shows the foot the
/// pressures belong to; `model.config` carries the relief itself.
///
/// # Errors
/// [`ResultsError`] when the simulation does not fit the prepared trial (see
/// [`build_document`]), the model does not serialise or its relief cannot be applied.
pub fn document_from_pipeline(
    file: &str,
    subject: &str,
    prepared: &PreparedTrial,
    simulation: &Simulation,
    model: &ModelConfig,
    max_frames: usize,
) -> Result<ResultsDocument, ResultsError> {
    let trial = TrialSection {
        file: file.to_owned(),
        subject: subject.to_owned(),
        side: prepared.side(),
        stance_index: prepared.stance_index(),
        stance: *prepared.stance(),
        drive: json_name(&prepared.drive()),
        registration: json_name(&prepared.registration()),
        notes: prepared.notes().to_vec(),
    };
    let section = ModelSection {
        name: model.name().to_owned(),
        config: serde_json::to_value(model).map_err(|e| ResultsError::Model(e.to_string()))?,
    };
    let (sole, _) = model
        .shaped_sole(prepared.sole(), prepared.elements())
        .map_err(|e| ResultsError::Relief(e.to_string()))?;
    build_document(&ResultsInput {
        trial: &trial,
        model: &section,
        sole: &sole,
        result: &simulation.result,
        loads: prepared.loads(),
        measured: prepared.measured(),
        simulated: &simulation.simulated,
        grid: prepared.grid(),
        instants: prepared.instants(),
        max_frames,
    })
}
