//! The comparison document: one trial's comparison with its context, as `stancelab compare
//! --json` prints it and the web page's `session.resultsJson()` returns it.

use serde::Serialize;
use stancelab_compare::{StanceComparison, StanceInstants, StanceInterval};
use stancelab_trial::{SubjectGroup, Trial};

use crate::{Drive, ModelConfig, PreparedTrial, Registration};

/// Seed 000_fd93c816cbd773c1.txt's group labels: `HS`, `DNS`, or the group's own name.
#[must_use]
pub fn group_label(group: &SubjectGroup) -> String {
    match group {
        SubjectGroup::Healthy => "HS".to_owned(),
        SubjectGroup::DiabeticNeuropathic => "DNS".to_owned(),
        SubjectGroup::Other(name) => name.clone(),
    }
}

/// The file name without folders and without its last extension (`a/b/walk.stlb` -> `walk`);
/// a name starting with its only dot, or an empty stem, stays whole.
fn file_stem(file: &str) -> &str {
    let name = file.rsplit(['/', '\\']).next().unwrap_or(file);
    match name.rsplit_once('.') {
        Some((stem, _)) if !stem.is_empty() => stem,
        _ if name.is_empty() => file,
        _ => name,
    }
}

/// Which trial a document is of: the file, the subject and the group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TrialIdentity {
    /// The trial file as given.
    pub trial: String,
    /// The subject's id, else the file's stem.
    pub subject: String,
    /// [`group_label`] of the subject's group, else `unknown`.
    pub group: String,
}

impl TrialIdentity {
    /// The identity of `trial`, read from `file`.
    #[must_use]
    pub fn of(file: &str, trial: &Trial) -> Self {
        let subject = trial.subject.as_ref();
        Self {
            trial: file.to_owned(),
            subject: subject.map_or_else(|| file_stem(file).to_owned(), |s| s.id.clone()),
            group: subject.map_or_else(|| "unknown".to_owned(), |s| group_label(&s.group)),
        }
    }
}

/// One trial's comparison with its context: the `stancelab compare --json` document.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparisonDocument {
    /// The trial file.
    pub trial: String,
    /// Subject id (the file stem without a subject).
    pub subject: String,
    /// Seed 000's group label: `HS`, `DNS`, or the trial's own.
    pub group: String,
    /// The model's name ([`ModelConfig::name`]).
    pub model: String,
    /// `force_plate` or `pressure` (total load and load centroid of the maps).
    pub drive: Drive,
    /// `markers` or `footprint`.
    pub registration: Registration,
    /// Why markers or a plate present in the trial were not used.
    pub notes: Vec<String>,
    /// Every footprint's stance (one per stance of each foot), frames of the recording.
    pub stances: Vec<StanceInterval>,
    /// Index of the compared one.
    pub stance_index: usize,
    /// The recording frame of the compared frames' frame 0: the compared frames are the
    /// stance and a few either side, and `instants` and the comparison count from here.
    pub first_frame: usize,
    /// Its instants (frames of the compared frames).
    pub instants: StanceInstants,
    /// The comparison.
    pub comparison: StanceComparison,
}

impl ComparisonDocument {
    /// The document of `comparison`, made by simulating `prepared` with `model`.
    #[must_use]
    pub fn new(
        identity: TrialIdentity,
        model: &ModelConfig,
        prepared: &PreparedTrial,
        comparison: StanceComparison,
    ) -> Self {
        Self {
            trial: identity.trial,
            subject: identity.subject,
            group: identity.group,
            model: model.name().to_owned(),
            drive: prepared.drive(),
            registration: prepared.registration(),
            notes: prepared.notes().to_vec(),
            stances: prepared.stances().to_vec(),
            stance_index: prepared.stance_index(),
            first_frame: prepared.first_frame(),
            instants: *prepared.instants(),
            comparison,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::file_stem;

    #[test]
    fn the_stem_drops_folders_and_the_last_extension() {
        assert_eq!(file_stem("a/b/walk.stlb"), "walk");
        assert_eq!(file_stem("c:\\trials\\walk.2.stlb"), "walk.2");
        assert_eq!(file_stem("walk"), "walk");
        assert_eq!(file_stem(".stlb"), ".stlb");
    }
}
