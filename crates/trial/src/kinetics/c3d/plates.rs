//! Ground reaction, centre of pressure and free moment of C3D force plates (types 2 and 3) from their analog
//! channels, after the C3D User Guide (c3d.org), `FORCE_PLATFORM` group:
//! - `CORNERS` (3, 4, USED): the working surface's corners in the lab, in plate quadrant order +x+y, -x+y,
//!   -x-y, +x-y, which fixes the plate axes in the lab (plate z is normally down).
//! - `ORIGIN` (3, USED): type 2, the vector from the plate's measurement origin to the centre of the surface,
//!   in plate axes (z negative: the origin lies below the surface); type 3 (Kistler), the sensor offsets
//!   a, b and the surface height az0.
//! - `ZERO` (2): the stored frames (1-based) whose mean is each channel's baseline, subtracted before
//!   anything else (the AMASS sample reads 22 N and 32 N on its unloaded plates without it); `0, 0` or a
//!   range outside the data means no baseline.
//! - `CHANNEL` (6 or 8, USED): 1-based analog channels; type 2 Fx Fy Fz Mx My Mz about the plate origin;
//!   type 3 fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4.
//!
//! Sign: after `ANALOG:SCALE` (negative in both sample files) the channels hold the reaction on the foot in
//! plate axes: with plate z down, loaded plates read Fz < 0 (-839 N and -1029 N peaks in the samples), and
//! rotating that into the lab gives an upward ground reaction. So the ground reaction is the plate wrench
//! rotated into the lab, without negation (the samples' sources report these peaks as positive "Fz max").
//!
//! Centre of pressure: the force acts at p = (px, py, cz) on the surface (cz the surface height in plate
//! axes) with a free moment tz about plate z, so M = p x F + (0, 0, tz) gives px = (cz Fx - My) / Fz,
//! py = (Mx + cz Fy) / Fz and tz = Mz - px Fy + py Fx: the usual AMTI formulas, with cz = -dz. For type 3
//! the wrench first comes from the Kistler sensor sums (Fx = fx12 + fx34, Mx = b (fz1 + fz2 - fz3 - fz4),
//! ...; Kistler's "Multicomponent force plate" formulas).

use super::params::Params;
use super::AnalogChannels;
use crate::error::QUOTE_CHARS;
use crate::kinetics::{ForcePlate, KineticsError, UNLOADED_BELOW_N};
use stancelab_core::text::quote;

type Vec3 = [f64; 3];

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: Vec3) -> Option<Vec3> {
    let n = dot(a, a).sqrt();
    (n > 1e-9).then(|| scale(a, 1.0 / n))
}

/// A plate's axes in the lab (rows: plate x, y, z as lab vectors) and the surface centre (m).
struct Frame {
    axes: [Vec3; 3],
    centre_m: Vec3,
}

impl Frame {
    /// The plate frame from its lab corners: x from the -x side to the +x side, y likewise, z = x cross y.
    fn from_corners(c: &[Vec3; 4]) -> Option<Self> {
        let x = unit(sub(add(c[0], c[3]), add(c[1], c[2])))?;
        let y_raw = sub(add(c[0], c[1]), add(c[2], c[3]));
        let y = unit(sub(y_raw, scale(x, dot(y_raw, x))))?;
        let centre_m = scale(add(add(c[0], c[1]), add(c[2], c[3])), 0.25);
        Some(Self {
            axes: [x, y, cross(x, y)],
            centre_m,
        })
    }

    /// A plate-frame vector in the lab.
    fn to_lab(&self, v: Vec3) -> Vec3 {
        add(
            add(scale(self.axes[0], v[0]), scale(self.axes[1], v[1])),
            scale(self.axes[2], v[2]),
        )
    }
}

/// Newtons per unit of a force channel. `nt` is the AMASS spelling. `V` (and an empty unit) is taken as
/// newtons: writers such as Qualisys label plate channels `V` while their `ANALOG:SCALE` already converts to
/// newtons (the Walking_Hybrid sample's vertical peaks then match the 1029 / 976 N its source reports).
fn force_scale(units: &str) -> Option<f64> {
    match units.trim() {
        "" | "N" | "nt" | "V" => Some(1.0),
        "kN" => Some(1e3),
        _ => None,
    }
}

/// Newton-metres per unit of a moment channel (`ntmm` is the AMASS spelling). An empty or `V` unit is taken
/// as newtons times the point length unit (C3D keeps one length unit per file).
fn moment_scale(units: &str, metres_per_unit: f64) -> Option<f64> {
    match units.trim().replace(['.', '*', ' ', '-'], "").as_str() {
        "" | "V" => Some(metres_per_unit),
        "Nmm" | "ntmm" => Some(1e-3),
        "Ncm" => Some(1e-2),
        "Nm" | "ntm" => Some(1.0),
        _ => None,
    }
}

/// The analog sample range of `FORCE_PLATFORM:ZERO`, None when it is absent, `0, 0` or outside the data.
fn baseline_samples(
    params: &Params,
    samples_per_frame: usize,
    samples: usize,
) -> Option<(usize, usize)> {
    let zero = params.numbers("FORCE_PLATFORM", "ZERO")?;
    let (&first, &last) = (zero.first()?, zero.get(1)?);
    if !(first >= 1.0 && last >= first) {
        return None;
    }
    let start = (first as usize - 1).checked_mul(samples_per_frame)?;
    let end = (last as usize).checked_mul(samples_per_frame)?;
    (end <= samples && start < end).then_some((start, end))
}

/// The force plates described by the `FORCE_PLATFORM` group, computed from `analog` (`samples_per_frame`
/// analog samples per point frame); corners and origins are in the point unit (`metres_per_unit`), corners
/// mapped to the z-up lab by `to_lab`.
pub(super) fn force_plates(
    params: &Params,
    analog: &AnalogChannels,
    samples_per_frame: usize,
    metres_per_unit: f64,
    to_lab: fn(Vec3) -> Vec3,
) -> Result<Vec<ForcePlate>, KineticsError> {
    const G: &str = "FORCE_PLATFORM";
    let used = params.scalar(G, "USED").unwrap_or(0.0);
    if !(0.0..=255.0).contains(&used) {
        return Err(params.error(G, "USED", format!("{used} plates; expected 0 to 255")));
    }
    let used = used as usize;
    if used == 0 {
        return Ok(Vec::new());
    }
    let types = params.require_numbers(G, "TYPE", used)?;
    let per_plate = params
        .get(G, "CHANNEL")
        .and_then(|p| p.dims.first().copied())
        .unwrap_or(0);
    let channels = params.require_numbers(G, "CHANNEL", per_plate * used)?;
    let corners = params.require_numbers(G, "CORNERS", 12 * used)?;
    let origins = params.require_numbers(G, "ORIGIN", 3 * used)?;
    let baseline = baseline_samples(params, samples_per_frame, analog.sample_count());
    let width = analog.labels.len();
    let mean_of = |c: usize, (start, end): (usize, usize)| {
        let sum: f64 = (start..end)
            .map(|s| analog.values.get(s * width + c).copied().unwrap_or(0.0))
            .sum();
        sum / (end - start) as f64
    };
    let mut plates = Vec::with_capacity(used);
    for plate in 0..used {
        let kind = types.get(plate).copied().unwrap_or(0.0) as i64;
        let needed = match kind {
            2 => 6,
            3 => 8,
            other => {
                return Err(KineticsError::Unsupported {
                    file: params.file.clone(),
                    detail: format!(
                        "force plate {} is TYPE-{other}; only TYPE-2 (six force/moment channels) and \
                         TYPE-3 (eight-channel Kistler) plates are supported",
                        plate + 1
                    ),
                });
            }
        };
        if per_plate < needed {
            return Err(params.error(
                G,
                "CHANNEL",
                format!("{per_plate} channels per plate; TYPE-{kind} needs {needed}"),
            ));
        }
        let columns = plate_columns(params, plate, (per_plate, needed), &channels, analog)?;
        let (corners_m, frame) = plate_corners(params, plate, &corners, metres_per_unit, to_lab)?;
        let origin_m = plate_origin(&origins, plate, kind, metres_per_unit);
        let factors = channel_factors(params, kind, &columns, analog, metres_per_unit)?;
        let offsets: Vec<f64> = columns
            .iter()
            .map(|&c| baseline.map_or(0.0, |range| mean_of(c, range)))
            .collect();
        let channels = Channels {
            columns: &columns,
            offsets: &offsets,
            factors: &factors,
        };
        let computed = compute(plate, kind, &channels, origin_m, &frame, corners_m, analog);
        plates.push(finite_forces(computed, params)?);
    }
    Ok(plates)
}

/// `plate` when every force sample is finite; a plate channel's analog value that is not a
/// number (a float C3D) or a scale that overflows it makes the file unusable.
fn finite_forces(plate: ForcePlate, params: &Params) -> Result<ForcePlate, KineticsError> {
    let Some(sample) = plate
        .force_n
        .iter()
        .position(|force| force.iter().any(|v| !v.is_finite()))
    else {
        return Ok(plate);
    };
    Err(KineticsError::BadC3d {
        file: params.file.clone(),
        location: format!("analog sample {} of {}", sample + 1, plate.name),
        detail: format!(
            "the force is {:?} N, not finite; the plate's channels (FORCE_PLATFORM:CHANNEL) hold a value \
             that is not a number, or ANALOG:SCALE and ANALOG:GEN_SCALE overflow it; export the file again",
            plate.force_n[sample]
        ),
    })
}

/// The 0-based analog columns of plate `plate`'s first `needed` of `per_plate` channels.
fn plate_columns(
    params: &Params,
    plate: usize,
    (per_plate, needed): (usize, usize),
    channels: &[f64],
    analog: &AnalogChannels,
) -> Result<Vec<usize>, KineticsError> {
    let mut columns = Vec::with_capacity(needed);
    for j in 0..needed {
        let c = channels.get(plate * per_plate + j).copied().unwrap_or(0.0);
        if !(c >= 1.0 && c <= analog.labels.len() as f64) {
            return Err(params.error(
                "FORCE_PLATFORM",
                "CHANNEL",
                format!(
                    "plate {} channel {} is analog channel {c}; the file has 1 to {}",
                    plate + 1,
                    j + 1,
                    analog.labels.len()
                ),
            ));
        }
        columns.push(c as usize - 1);
    }
    Ok(columns)
}

/// Plate `plate`'s corners in the lab (m) and its axes.
fn plate_corners(
    params: &Params,
    plate: usize,
    corners: &[f64],
    metres_per_unit: f64,
    to_lab: fn(Vec3) -> Vec3,
) -> Result<([Vec3; 4], Frame), KineticsError> {
    let corner = |k: usize| -> Vec3 {
        let at = |a: usize| {
            corners
                .get(12 * plate + 3 * k + a)
                .copied()
                .unwrap_or(f64::NAN)
        };
        to_lab(scale([at(0), at(1), at(2)], metres_per_unit))
    };
    let corners_m = [corner(0), corner(1), corner(2), corner(3)];
    let frame = Frame::from_corners(&corners_m).ok_or_else(|| {
        params.error(
            "FORCE_PLATFORM",
            "CORNERS",
            format!("plate {} corners are degenerate", plate + 1),
        )
    })?;
    Ok((corners_m, frame))
}

/// Plate `plate`'s measurement origin in plate axes, m, with its z below the surface.
fn plate_origin(origins: &[f64], plate: usize, kind: i64, metres_per_unit: f64) -> Vec3 {
    let origin =
        |a: usize| origins.get(3 * plate + a).copied().unwrap_or(f64::NAN) * metres_per_unit;
    let origin_m = [origin(0), origin(1), origin(2)];
    // The surface lies above the measurement origin, and plate z points down, so ORIGIN z is normally
    // negative. Some writers store it positive (the Qualisys samples' readme says so); like Visual3D, flip.
    if origin_m[2] > 0.0 {
        if kind == 2 {
            scale(origin_m, -1.0)
        } else {
            [origin_m[0], origin_m[1], -origin_m[2]]
        }
    } else {
        origin_m
    }
}

/// Per channel, the factor from its `ANALOG:UNITS` to N (forces) or N m (TYPE-2 moments).
fn channel_factors(
    params: &Params,
    kind: i64,
    columns: &[usize],
    analog: &AnalogChannels,
    metres_per_unit: f64,
) -> Result<Vec<f64>, KineticsError> {
    let unit_of = |c: usize| analog.units.get(c).map(String::as_str).unwrap_or("");
    let unknown =
        |c: usize, quantity: &'static str, accepted: &'static str| KineticsError::UnknownUnits {
            file: params.file.clone(),
            location: format!("parameter ANALOG:UNITS of channel {}", c + 1),
            quantity,
            units: quote(unit_of(c), QUOTE_CHARS),
            accepted,
        };
    let mut factors = Vec::with_capacity(columns.len());
    for (j, &c) in columns.iter().enumerate() {
        factors.push(if kind == 2 && j >= 3 {
            moment_scale(unit_of(c), metres_per_unit)
                .ok_or_else(|| unknown(c, "moment", "N.mm, Nmm, ntmm, N.cm, N.m, Nm, V"))?
        } else {
            force_scale(unit_of(c)).ok_or_else(|| unknown(c, "force", "N, nt, kN, V"))?
        });
    }
    Ok(factors)
}

/// Force and moment about the measurement origin in plate axes (N, N m) from one sample's channels.
fn wrench(kind: i64, ch: &[f64], origin_m: Vec3) -> (Vec3, Vec3) {
    let c = |i: usize| ch.get(i).copied().unwrap_or(f64::NAN);
    if kind == 2 {
        return ([c(0), c(1), c(2)], [c(3), c(4), c(5)]);
    }
    // Kistler eight-channel plate: sensors 1..4 at (+a,+b), (-a,+b), (-a,-b), (+a,-b).
    let (a, b) = (origin_m[0].abs(), origin_m[1].abs());
    let (fx12, fx34, fy14, fy23) = (c(0), c(1), c(2), c(3));
    let (fz1, fz2, fz3, fz4) = (c(4), c(5), c(6), c(7));
    (
        [fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4],
        [
            b * (fz1 + fz2 - fz3 - fz4),
            a * (-fz1 + fz2 + fz3 - fz4),
            b * (fx34 - fx12) + a * (fy14 - fy23),
        ],
    )
}

/// A plate's analog columns (0-based), their baselines (file units) and SI factors.
struct Channels<'a> {
    columns: &'a [usize],
    offsets: &'a [f64],
    factors: &'a [f64],
}

fn compute(
    plate: usize,
    kind: i64,
    channels: &Channels<'_>,
    origin_m: Vec3,
    frame: &Frame,
    corners_m: [Vec3; 4],
    analog: &AnalogChannels,
) -> ForcePlate {
    // Surface centre relative to the measurement origin, plate axes: ORIGIN for type 2; above the centre of
    // the sensor rectangle at height az0 for type 3.
    let centre = if kind == 2 {
        origin_m
    } else {
        [0.0, 0.0, origin_m[2]]
    };
    let n = analog.sample_count();
    let width = analog.labels.len();
    let mut force_n = Vec::with_capacity(n);
    let mut cop_m = Vec::with_capacity(n);
    let mut free_moment_nm = Vec::with_capacity(n);
    let mut ch = [0.0; 8];
    for s in 0..n {
        for (k, slot) in ch.iter_mut().enumerate().take(channels.columns.len()) {
            let column = channels.columns.get(k).copied().unwrap_or(usize::MAX);
            let raw = analog
                .values
                .get(s * width + column)
                .copied()
                .unwrap_or(f64::NAN);
            let offset = channels.offsets.get(k).copied().unwrap_or(0.0);
            *slot = (raw - offset) * channels.factors.get(k).copied().unwrap_or(f64::NAN);
        }
        let (f, m) = wrench(kind, &ch, origin_m);
        let grf = frame.to_lab(f);
        force_n.push(grf);
        if grf[2] < UNLOADED_BELOW_N {
            cop_m.push([f64::NAN; 3]);
            free_moment_nm.push(f64::NAN);
            continue;
        }
        // The force acts at p = (px, py, cz) on the surface with a free moment tz about plate z:
        // M = p x F + (0, 0, tz), solved for px, py, tz.
        let cz = centre[2];
        let px = (cz * f[0] - m[1]) / f[2];
        let py = (m[0] + cz * f[1]) / f[2];
        let tz = m[2] - px * f[1] + py * f[0];
        cop_m.push(add(
            frame.centre_m,
            frame.to_lab([px - centre[0], py - centre[1], 0.0]),
        ));
        free_moment_nm.push(frame.to_lab([0.0, 0.0, tz])[2]);
    }
    ForcePlate {
        name: format!("plate {}", plate + 1),
        rate_hz: analog.rate_hz,
        t0_s: analog.t0_s,
        force_n,
        cop_m,
        free_moment_nm,
        corners_m: Some(corners_m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lab corners of a plate with half-sizes `hx`, `hy` along plate axes `x`, `y` (z = x cross y), centred
    /// at `centre`, in C3D quadrant order.
    fn corners(centre: Vec3, x: Vec3, y: Vec3, hx: f64, hy: f64) -> [Vec3; 4] {
        [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .map(|(sx, sy)| add(centre, add(scale(x, sx * hx), scale(y, sy * hy))))
    }

    fn one_sample(values: Vec<f64>) -> AnalogChannels {
        AnalogChannels {
            rate_hz: 1000.0,
            t0_s: 0.0,
            labels: vec![String::new(); values.len()],
            units: vec![String::new(); values.len()],
            values,
        }
    }

    fn run(kind: i64, values: Vec<f64>, origin_m: Vec3, c: [Vec3; 4]) -> ForcePlate {
        let n = values.len();
        let columns: Vec<usize> = (0..n).collect();
        let channels = Channels {
            columns: &columns,
            offsets: &vec![0.0; n],
            factors: &vec![1.0; n],
        };
        let frame = Frame::from_corners(&c).expect("corners");
        compute(0, kind, &channels, origin_m, &frame, c, &one_sample(values))
    }

    // Plate axes as in the AMASS sample: plate x = lab x, plate y = -lab y, so plate z is down.
    const X: Vec3 = [1.0, 0.0, 0.0];
    const Y: Vec3 = [0.0, -1.0, 0.0];

    #[test]
    fn type2_recovers_a_point_force_and_free_moment() {
        // Reaction on the foot in plate axes (Fz < 0 is up), acting at `at` relative to the surface centre,
        // with free moment tz about plate z; the plate origin lies `origin` below the surface centre.
        let (f, tz) = ([30.0, -20.0, -700.0], 2.0);
        let origin = [0.004, -0.002, -0.02];
        let at = [0.05, 0.1, 0.0];
        let p = add(at, origin); // the point of application from the measurement origin
        let m = add(cross(p, f), [0.0, 0.0, tz]);
        let centre = [1.0, 2.0, 0.01];
        let plate = run(2, [f, m].concat(), origin, corners(centre, X, Y, 0.2, 0.3));
        let close = |a: Vec3, b: Vec3| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
        assert!(
            close(plate.force_n[0], [30.0, 20.0, 700.0]),
            "{:?}",
            plate.force_n[0]
        );
        assert!(
            close(plate.cop_m[0], [1.05, 1.9, 0.01]),
            "{:?}",
            plate.cop_m[0]
        );
        // Plate z is down, so a moment +tz about it is -tz about lab z.
        assert!((plate.free_moment_nm[0] + tz).abs() < 1e-12);
    }

    #[test]
    fn type3_recovers_a_point_force_from_eight_sensor_channels() {
        // Kistler plate: sensors at (+-a, +-b) at z = 0, surface at az0 = -0.048 (`force_plates` has already
        // flipped a positive stored value). Axes as in the Qualisys sample: plate x = -lab y, y = -lab x.
        let (a, b, az0) = (0.12, 0.2, -0.048);
        let (fx, fz) = (80.0, -900.0);
        let (px, py) = (0.03, -0.07);
        // Sensor loads that balance F = (fx, 0, fz) at (px, py, az0): bilinear vertical shares and two
        // horizontal shares, from sum f = F and sum r x f = p x F.
        let alpha = (px * fz - az0 * fx) / (4.0 * a * fz);
        let beta = py / (4.0 * b);
        let fz_i = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .map(|(sx, sy)| fz * (0.25 + sx * alpha + sy * beta));
        let fx12 = (fx + py * fx / b) / 2.0;
        let fx34 = (fx - py * fx / b) / 2.0;
        let values = vec![fx12, fx34, 0.0, 0.0, fz_i[0], fz_i[1], fz_i[2], fz_i[3]];
        let (x, y) = ([0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]);
        let plate = run(
            3,
            values,
            [a, b, az0],
            corners([0.5, 0.5, 0.0], x, y, 0.2, 0.3),
        );
        // Lab: plate x -> -lab y, plate y -> -lab x, plate z -> -lab z.
        let f = plate.force_n[0];
        assert!(
            (f[0] - 0.0).abs() < 1e-12 && (f[1] + fx).abs() < 1e-12 && (f[2] + fz).abs() < 1e-9
        );
        let c = plate.cop_m[0];
        assert!((c[0] - (0.5 - py)).abs() < 1e-12, "{c:?}");
        assert!((c[1] - (0.5 - px)).abs() < 1e-12, "{c:?}");
        assert!(c[2].abs() < 1e-15);
        // Sensor shares carry no torque beyond p x F, so the free moment is zero.
        assert!(
            plate.free_moment_nm[0].abs() < 1e-9,
            "{}",
            plate.free_moment_nm[0]
        );
    }
}
