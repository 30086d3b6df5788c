//! A diagnosis as its front ends report it (`stancelab diagnose --json`, the page's Diagnose
//! panel): the workflow's result with seed 000's comparison before and after.

use serde::Serialize;
use stancelab_compare::StanceComparison;
use stancelab_pipeline::{PreparedTrial, Simulation};

use crate::diagnose::Diagnosis;
use crate::error::DiagnoseError;

/// [`Diagnosis`] (its fields at the top level) with seed 000's comparison of the calibrated
/// base model and of the final model.
#[derive(Clone, Debug, Serialize)]
pub struct DiagnosisReport {
    /// The workflow's result.
    #[serde(flatten)]
    pub diagnosis: Diagnosis,
    /// Seed 000's comparison with the calibrated base model.
    pub comparison_before: StanceComparison,
    /// Seed 000's comparison with the final model.
    pub comparison_after: StanceComparison,
}

/// A report and the two simulations behind it (base model, final model), for callers that
/// also show their maps.
pub struct ReportedDiagnosis {
    /// The report.
    pub report: DiagnosisReport,
    /// The calibrated base model's simulation.
    pub before: Simulation,
    /// The final model's simulation.
    pub after: Simulation,
}

impl Diagnosis {
    /// Simulates the base and final models once each and compares them with the measured maps.
    ///
    /// # Errors
    /// [`DiagnoseError::Pipeline`] when a model cannot be simulated or compared.
    pub fn report(self, prepared: &PreparedTrial) -> Result<ReportedDiagnosis, DiagnoseError> {
        let before = prepared.simulate(&self.base.model)?;
        let after = prepared.simulate(&self.final_model)?;
        let report = DiagnosisReport {
            comparison_before: prepared.compare(&before)?,
            comparison_after: prepared.compare(&after)?,
            diagnosis: self,
        };
        Ok(ReportedDiagnosis {
            report,
            before,
            after,
        })
    }
}
