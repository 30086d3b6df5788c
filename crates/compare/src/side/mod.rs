//! Which foot a recording is of when it does not say: three cues read from the footprint of a
//! stance, each a vote or an abstention with its margin, and their majority.
//!
//! # Conventions
//! Every cue measures a signed offset across the foot's long axis, m, along `anterior.perp()` (the
//! footprint's axis; the toe box uses the insole outline's own, directed the same way): the medial
//! side of a right foot and the lateral side of a left one (see [`crate::FootFrame`]). A positive offset reads a right foot, a negative one a left foot, and
//! mirroring the recording negates every offset. A cue abstains when it cannot measure (no
//! midfoot contact, no outline, no load at the toes) or its offset is under its threshold. The
//! thresholds come from the real data in `shared/data/real`: the Tekscan insoles FrasP01L and
//! FrasP01R (five stances each) and the MUN104 mean templates; `tests/side_evidence_real.rs`
//! prints every reading.

mod arch;
mod hallux;
mod toe_box;

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::Side;

use crate::{
    register_from_footprint, CompareError, FootprintRegistration, MapSeries, StanceInterval,
};

pub use arch::{arch_cue, ARCH_BAND, ARCH_MIN_CONTACT_FRACTION, ARCH_MIN_OFFSET_CELLS};
pub use hallux::{
    hallux_cue, HALLUX_HEADS_FRACTION, HALLUX_MIN_OFFSET_CELLS, HALLUX_TOES_FRACTION,
};
pub use toe_box::{
    side_from_outline, toe_box_cue, OUTLINE_MIN_MASKED_FRACTION, TOE_BOX_MIN_BULGE_CELLS,
};

/// The cues [`side_evidence`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SideCueKind {
    /// The loaded midfoot band lies lateral ([`arch_cue`]).
    Arch,
    /// An insole's toe box bulges to the big toe ([`toe_box_cue`]).
    ToeBox,
    /// The toes' load lies medial of the metatarsal heads' ([`hallux_cue`]).
    Hallux,
}

impl SideCueKind {
    /// The cue in a sentence: "the arch", "the toe box", "the hallux".
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Arch => "the arch",
            Self::ToeBox => "the toe box",
            Self::Hallux => "the hallux",
        }
    }

    /// Why the cue could not measure at all.
    fn unmeasured(self) -> &'static str {
        match self {
            Self::Arch => "no midfoot contact",
            Self::ToeBox => "no insole outline to read",
            Self::Hallux => "no load at the toes or the metatarsal heads",
        }
    }
}

/// One cue's reading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SideCue {
    /// Which cue.
    pub cue: SideCueKind,
    /// What it measured, m, along `frame.anterior.perp()` (positive reads a right foot; see the
    /// module's conventions); `None` when it could not measure.
    pub offset_m: Option<f64>,
    /// Least `|offset_m|` that votes, m.
    pub threshold_m: f64,
    /// The foot it reads; `None` when it abstains.
    pub vote: Option<Side>,
}

impl SideCue {
    /// A reading of `offset_m`: right at or above `threshold_m`, left at or below
    /// `-threshold_m`, else (or when it is `None` or not finite) an abstention.
    #[must_use]
    pub fn new(cue: SideCueKind, offset_m: Option<f64>, threshold_m: f64) -> Self {
        let offset_m = offset_m.filter(|v| v.is_finite());
        let vote = offset_m.and_then(|v| {
            if v >= threshold_m {
                Some(Side::Right)
            } else if v <= -threshold_m {
                Some(Side::Left)
            } else {
                None
            }
        });
        Self {
            cue,
            offset_m,
            threshold_m,
            vote,
        }
    }

    /// `|offset_m| / threshold_m`: how strongly it votes (at least 1 when it does).
    #[must_use]
    pub fn margin(&self) -> Option<f64> {
        self.offset_m.map(|v| v.abs() / self.threshold_m)
    }

    /// What the cue says, after its name: "reads left", "abstains (no insole outline to read)",
    /// "abstains (0.8 mm, under 2.5 mm)".
    #[must_use]
    pub fn reading(&self) -> String {
        match (self.vote, self.offset_m) {
            (Some(side), _) => format!("reads {}", side_name(side)),
            (None, None) => format!("abstains ({})", self.cue.unmeasured()),
            (None, Some(v)) => format!(
                "abstains ({:.1} mm, under {:.1} mm)",
                v.abs() * 1e3,
                self.threshold_m * 1e3
            ),
        }
    }
}

/// The cues and the side they give together.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SideEvidence {
    /// Every cue read, voting or not.
    pub cues: Vec<SideCue>,
    /// The side of the majority of the cues that vote; right when they tie or none votes.
    pub side: Side,
    /// More cues voted for `side` than against it (false: right by default).
    pub decided: bool,
    /// At least one cue voted and every one that voted read `side`.
    pub agreed: bool,
}

impl SideEvidence {
    /// Combines `cues` by majority.
    #[must_use]
    pub fn from_cues(cues: Vec<SideCue>) -> Self {
        let votes = |side| cues.iter().filter(|c| c.vote == Some(side)).count();
        let (left, right) = (votes(Side::Left), votes(Side::Right));
        let side = if left > right {
            Side::Left
        } else {
            Side::Right
        };
        Self {
            decided: left != right,
            agreed: left != right && left.min(right) == 0,
            side,
            cues,
        }
    }

    /// The reading of `cue`, when it was read.
    #[must_use]
    pub fn cue(&self, cue: SideCueKind) -> Option<&SideCue> {
        self.cues.iter().find(|c| c.cue == cue)
    }

    /// The side and its grounds in words: "left foot, from the toe box and the hallux; the arch
    /// reads right", or "right foot by default: no cue votes; the arch abstains (no midfoot
    /// contact); ...".
    #[must_use]
    pub fn summary(&self) -> String {
        let mut out = if self.decided {
            let agreeing: Vec<&str> = self
                .cues
                .iter()
                .filter(|c| c.vote == Some(self.side))
                .map(|c| c.cue.name())
                .collect();
            format!("{} foot, from {}", side_name(self.side), list(&agreeing))
        } else if self.cues.iter().any(|c| c.vote.is_some()) {
            format!("{} foot by default: the cues tie", side_name(self.side))
        } else {
            format!("{} foot by default: no cue votes", side_name(self.side))
        };
        for c in &self.cues {
            if !(self.decided && c.vote == Some(self.side)) {
                out.push_str(&format!("; {} {}", c.cue.name(), c.reading()));
            }
        }
        out
    }
}

/// "a", "a and b", "a, b and c".
fn list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
    }
}

/// Reads the three cues from the footprint of `stance` ([`register_from_footprint`] without a
/// side) and combines them.
///
/// # Errors
/// [`register_from_footprint`]'s: a bad stance interval, too few loaded cells, a degenerate
/// footprint.
pub fn side_evidence(
    maps: &MapSeries,
    stance: &StanceInterval,
) -> Result<SideEvidence, CompareError> {
    let reg = register_from_footprint(maps, stance, None)?;
    Ok(SideEvidence::from_cues(vec![
        arch_cue(maps, &reg),
        toe_box_cue(maps, &reg.frame),
        hallux_cue(maps, &reg),
    ]))
}

/// The smaller cell pitch, m: the unit of the thresholds.
pub(crate) fn cell_m(maps: &MapSeries) -> f64 {
    maps.col_pitch_m.min(maps.row_pitch_m)
}

/// The loaded cells of `reg` as (fraction of the length from the heel point, offset along
/// `anterior.perp()` in m, peak pressure in Pa).
pub(crate) fn loaded_cells<'a>(
    maps: &'a MapSeries,
    reg: &'a FootprintRegistration,
) -> impl Iterator<Item = (f64, f64, f64)> + 'a {
    let frame = reg.frame;
    let length_m = reg.dims.length_m;
    (0..maps.cells())
        .filter(|&c| reg.loaded.get(c).copied().unwrap_or(false))
        .map(move |c| {
            let d: DVec2 = maps.cell_centre_m(c) - frame.origin_m;
            (
                d.dot(frame.anterior) / length_m,
                d.dot(frame.anterior.perp()),
                reg.peak_pa.get(c).copied().unwrap_or(0.0),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cue(cue: SideCueKind, offset_mm: Option<f64>) -> SideCue {
        SideCue::new(cue, offset_mm.map(|v| v * 1e-3), 2.5e-3)
    }

    #[test]
    fn a_cue_votes_by_the_sign_of_its_offset_and_abstains_inside_its_threshold() {
        let read = |mm| cue(SideCueKind::Hallux, Some(mm)).vote;
        assert_eq!(read(3.0), Some(Side::Right));
        assert_eq!(read(-3.0), Some(Side::Left));
        assert_eq!(read(2.0), None);
        assert_eq!(read(-2.0), None);
        assert_eq!(cue(SideCueKind::Hallux, Some(f64::NAN)).vote, None);
        let small = cue(SideCueKind::Hallux, Some(-2.0));
        assert!((small.margin().unwrap() - 0.8).abs() < 1e-12);
        assert_eq!(small.reading(), "abstains (2.0 mm, under 2.5 mm)");
    }

    #[test]
    fn the_majority_decides_and_the_disagreeing_cue_is_named() {
        let e = SideEvidence::from_cues(vec![
            cue(SideCueKind::Arch, Some(6.0)),
            cue(SideCueKind::ToeBox, Some(-1.0)),
            cue(SideCueKind::Hallux, Some(-7.0)),
        ]);
        // The toe box's -1 mm is under 2.5 mm: one vote each for right and left.
        assert_eq!((e.side, e.decided, e.agreed), (Side::Right, false, false));
        assert_eq!(
            e.summary(),
            "right foot by default: the cues tie; the arch reads right; the toe box abstains (1.0 mm, under 2.5 mm); the hallux reads left"
        );
        let e = SideEvidence::from_cues(vec![
            cue(SideCueKind::Arch, Some(6.0)),
            cue(SideCueKind::ToeBox, Some(-4.0)),
            cue(SideCueKind::Hallux, Some(-7.0)),
        ]);
        assert_eq!((e.side, e.decided, e.agreed), (Side::Left, true, false));
        assert_eq!(
            e.summary(),
            "left foot, from the toe box and the hallux; the arch reads right"
        );
    }

    #[test]
    fn without_votes_the_side_is_right_by_default() {
        let e = SideEvidence::from_cues(vec![
            cue(SideCueKind::Arch, None),
            cue(SideCueKind::ToeBox, None),
            cue(SideCueKind::Hallux, Some(0.5)),
        ]);
        assert_eq!((e.side, e.decided, e.agreed), (Side::Right, false, false));
        assert_eq!(
            e.summary(),
            "right foot by default: no cue votes; the arch abstains (no midfoot contact); the toe box abstains (no insole outline to read); the hallux abstains (0.5 mm, under 2.5 mm)"
        );
        let all = SideEvidence::from_cues(vec![
            cue(SideCueKind::Arch, Some(-6.0)),
            cue(SideCueKind::ToeBox, Some(-4.0)),
            cue(SideCueKind::Hallux, Some(-7.0)),
        ]);
        assert!(all.agreed);
        assert_eq!(
            all.summary(),
            "left foot, from the arch, the toe box and the hallux"
        );
    }

    #[test]
    fn evidence_round_trips_through_json() {
        let e = SideEvidence::from_cues(vec![cue(SideCueKind::ToeBox, Some(-4.0))]);
        let json = serde_json::to_string(&e).unwrap();
        assert!(json.contains("\"cue\":\"toe_box\"") && json.contains("\"vote\":\"left\""));
        assert_eq!(serde_json::from_str::<SideEvidence>(&json).unwrap(), e);
    }
}
