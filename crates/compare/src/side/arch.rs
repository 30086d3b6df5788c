//! The arch cue: the loaded midfoot band lies lateral.

use super::{cell_m, loaded_cells, SideCue, SideCueKind};
use crate::{FootprintRegistration, MapSeries};

/// The midfoot band the arch cue reads, fractions of the footprint's length from the heel point
/// (core's `footprint::measure` uses the same band).
pub const ARCH_BAND: (f64, f64) = (0.35, 0.55);

/// Least share of the midfoot band's area (its length times the footprint's width) that must be
/// loaded for the arch cue to vote. The real footprints load 0.24-0.26 (MUN104) to 0.42-0.51 (the
/// Tekscan insoles) of it; a high-arched foot whose midfoot does not touch loads none, and core's
/// offset is then 0, which reads a left foot whatever the foot. A tenth leaves room for a few
/// noise cells.
pub const ARCH_MIN_CONTACT_FRACTION: f64 = 0.1;

/// Least arch offset, in cells, that votes: one cell. The real footprints' loaded bands lie 3.1 to
/// 4.8 cells lateral of the heel-forefoot line (15.8-18.6 mm on the Tekscan insoles, 23.8 mm on
/// MUN104); a band loaded across its whole width (a flat foot, an insole pressed into the arch)
/// lies on the line and abstains.
pub const ARCH_MIN_OFFSET_CELLS: f64 = 1.0;

/// Heel and forefoot bands whose centres make the reference line, fractions of the length
/// (core's).
const HEEL_BAND: (f64, f64) = (0.05, 0.25);
const FOREFOOT_BAND: (f64, f64) = (0.65, 0.80);

/// The arch: the loaded midfoot band ([`ARCH_BAND`]) lies lateral of the line from the heel's
/// centre (the mean across of the loaded cells at 5-25 % of the length) to the forefoot's (65-80 %),
/// so a band on the `-perp` side reads a right foot. Abstains when under
/// [`ARCH_MIN_CONTACT_FRACTION`] of the band is loaded (no midfoot contact: a high arch) or the
/// offset is under [`ARCH_MIN_OFFSET_CELLS`].
///
/// The bands are core's (`footprint::measure`), measured here in `reg`'s final frame: core measures
/// them before [`crate::register_from_footprint`] checks the heel-to-toe direction, and after a
/// reversal they lie at the wrong end (on the mirrored right Tekscan insole core's offset is
/// 0.3-2 mm instead of 15-17 mm).
#[must_use]
pub fn arch_cue(maps: &MapSeries, reg: &FootprintRegistration) -> SideCue {
    let cells: Vec<(f64, f64, f64)> = loaded_cells(maps, reg).collect();
    let in_band = |(from, to): (f64, f64)| {
        cells
            .iter()
            .filter(move |(t, _, _)| (from..=to).contains(t))
            .map(|&(t, across, _)| (t, across))
    };
    let mean = |band| {
        let (sum, n) = in_band(band).fold((0.0, 0), |(s, n), (_, a)| (s + a, n + 1));
        sum / f64::from(n.max(1))
    };
    let (heel, fore) = (mean(HEEL_BAND), mean(FOREFOOT_BAND));
    let (heel_t, fore_t) = (
        0.5 * (HEEL_BAND.0 + HEEL_BAND.1),
        0.5 * (FOREFOOT_BAND.0 + FOREFOOT_BAND.1),
    );
    let line = |t: f64| heel + (fore - heel) * (t - heel_t) / (fore_t - heel_t);
    let mid: Vec<f64> = in_band(ARCH_BAND).map(|(t, a)| a - line(t)).collect();
    let band_area_m2 = (ARCH_BAND.1 - ARCH_BAND.0) * reg.dims.length_m * reg.dims.width_m;
    let contact = mid.len() as f64 * maps.row_pitch_m * maps.col_pitch_m / band_area_m2;
    let offset_m =
        (contact >= ARCH_MIN_CONTACT_FRACTION).then(|| -mid.iter().sum::<f64>() / mid.len() as f64);
    SideCue::new(
        SideCueKind::Arch,
        offset_m,
        ARCH_MIN_OFFSET_CELLS * cell_m(maps),
    )
}
