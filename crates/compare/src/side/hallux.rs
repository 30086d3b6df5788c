//! The hallux cue: the toes' load lies medial of the metatarsal heads'.

use super::{cell_m, loaded_cells, SideCue, SideCueKind};
use crate::{FootprintRegistration, MapSeries};

/// The toes: the most anterior fifth of the footprint's length (anterior of the metatarsal heads,
/// which lie near 70-75 % of it).
pub const HALLUX_TOES_FRACTION: f64 = 0.2;

/// The metatarsal heads' band just behind the toes, fraction of the footprint's length (0.6-0.8 of
/// it).
pub const HALLUX_HEADS_FRACTION: f64 = 0.2;

/// Least hallux offset, in cells, that votes: half a cell. On the real data the toes' load lies
/// 1.2 to 2.3 cells (6.2-11.5 mm, Tekscan) and 2.8 to 3.2 cells (14.0-16.1 mm, MUN104) medial of
/// the heads' load.
pub const HALLUX_MIN_OFFSET_CELLS: f64 = 0.5;

/// The hallux: the medial toe, it carries the toes' peak at push-off, while the metatarsal heads'
/// load centres near the second and third heads; so in the peak-pressure image (`reg.peak_pa`,
/// the largest pressure of each cell over the stance) the pressure-weighted centroid of the toes
/// (the anterior [`HALLUX_TOES_FRACTION`] of the footprint along `reg.frame.anterior`) lies medial
/// of that of the heads' band behind them ([`HALLUX_HEADS_FRACTION`]). Abstains when either holds
/// no load or the offset is under [`HALLUX_MIN_OFFSET_CELLS`].
///
/// The heads, not the long axis, are the reference: on all four real footprints the toes' middle
/// lies 5-10 mm lateral of the axis through the heel point, so the toes' centroid falls lateral of
/// the axis on both Tekscan insoles; against the heads it lies medial on every stance. The single
/// highest toe cell is no steadier a cue: on the right Tekscan insole it lies lateral on one stance
/// in five.
#[must_use]
pub fn hallux_cue(maps: &MapSeries, reg: &FootprintRegistration) -> SideCue {
    let toes_from = 1.0 - HALLUX_TOES_FRACTION;
    let heads_from = toes_from - HALLUX_HEADS_FRACTION;
    let centroid = |from: f64, to: f64| {
        let (load, moment) = loaded_cells(maps, reg)
            .filter(|(t, _, _)| *t >= from && *t < to)
            .fold((0.0, 0.0), |(l, m), (_, across, p)| (l + p, m + p * across));
        (load > 0.0).then(|| moment / load)
    };
    let offset_m = centroid(toes_from, f64::INFINITY)
        .zip(centroid(heads_from, toes_from))
        .map(|(toes, heads)| toes - heads);
    SideCue::new(
        SideCueKind::Hallux,
        offset_m,
        HALLUX_MIN_OFFSET_CELLS * cell_m(maps),
    )
}
