//! Line-oriented helpers shared by the text importers (`.mot`/`.sto`, `.trc`).

use super::KineticsError;
use std::borrow::Cow;

/// The file as text (invalid UTF-8 replaced, so a stray Latin-1 byte in a label cannot stop an import), split
/// into lines with their 1-based numbers; `\r\n` endings are accepted.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

/// Decodes bytes as UTF-8, replacing invalid sequences.
pub(crate) fn decode(bytes: &[u8]) -> Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}

/// Parses one numeric field; the error names the file, line and what the field is. `NaN` reads
/// as a gap; an infinite value (`inf`, or `1e999` beyond f64) is refused.
pub(crate) fn parse_number(
    field: &str,
    file: &str,
    line: usize,
    what: &dyn Fn() -> String,
) -> Result<f64, KineticsError> {
    let bad = |problem: &str| KineticsError::BadLine {
        file: file.to_owned(),
        line,
        detail: format!("`{}` is {problem} ({})", field.trim(), what()),
    };
    match field.trim().parse::<f64>() {
        Ok(value) if value.is_infinite() => Err(bad("infinite")),
        Ok(value) => Ok(value),
        Err(_) => Err(bad("not a number")),
    }
}

/// Checks that samples at `time_s` are uniformly spaced and returns the rate (Hz) from the whole span.
///
/// Spacing may deviate from the mean by 25 %: OpenSim writes times with 4 decimals, so at 600 Hz intervals
/// read 0.0016 or 0.0017 s (4 % off the mean 1/600 s), while a dropped sample doubles an interval (100 %).
pub(crate) fn uniform_rate_hz(time_s: &[f64], file: &str) -> Result<f64, KineticsError> {
    let bad = |sample: usize, detail: String| KineticsError::NotUniform {
        file: file.to_owned(),
        sample: sample + 1,
        time_s: time_s.get(sample).copied().unwrap_or(f64::NAN),
        detail,
    };
    let (Some(&first), Some(&last)) = (time_s.first(), time_s.last()) else {
        return Err(KineticsError::Missing {
            file: file.to_owned(),
            what: "data rows".to_owned(),
            hint: "the file has a header but no samples".to_owned(),
        });
    };
    if time_s.len() < 2 {
        return Err(bad(
            0,
            "a single sample has no sampling rate; at least 2 are needed".to_owned(),
        ));
    }
    let mean_dt = (last - first) / (time_s.len() - 1) as f64;
    if !(mean_dt.is_finite() && mean_dt > 0.0) {
        return Err(bad(
            0,
            format!("times run from {first} to {last} s; they must increase"),
        ));
    }
    for (i, w) in time_s.windows(2).enumerate() {
        let dt = w[1] - w[0];
        let within = (dt - mean_dt).abs() <= 0.25 * mean_dt;
        if !within {
            return Err(bad(
                i + 1,
                format!("step {dt} s differs from the mean step {mean_dt} s by more than 25 %"),
            ));
        }
    }
    Ok(1.0 / mean_dt)
}
