//! The C3D parameter section: group and parameter records, each
//! `name length (i8, negative = locked) | group id (i8, negative = group) | name | offset to next (i16) | ...`,
//! a parameter then carrying `type (i8: -1 char, 1 byte, 2 int16, 4 float) | dims (u8) | dim sizes (u8 each) |
//! data | description`. Every record must end before the next one starts, which bounds the total data to the
//! section's size.

use super::bytes::Words;
use crate::error::QUOTE_CHARS;
use crate::kinetics::KineticsError;
use stancelab_core::text::{one_line, quote};

/// A parameter's values as stored.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Values {
    Chars(Vec<u8>),
    Bytes(Vec<u8>),
    Ints(Vec<i16>),
    Floats(Vec<f32>),
}

/// One parameter.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Param {
    pub(super) group: String,
    pub(super) name: String,
    pub(super) dims: Vec<usize>,
    pub(super) values: Values,
}

/// All parameters of a file, and the file name hint for errors.
#[derive(Clone, Debug, Default)]
pub(super) struct Params {
    pub(super) file: String,
    list: Vec<Param>,
}

fn trim_text(raw: &[u8]) -> String {
    String::from_utf8_lossy(raw)
        .trim_end_matches(['\0', ' '])
        .trim_start()
        .to_owned()
}

/// Parses the records in `words.data[start..end]` (the parameter section without its 4-byte header).
pub(super) fn parse(
    file: &str,
    words: Words<'_>,
    start: usize,
    end: usize,
) -> Result<Params, KineticsError> {
    let bad = |pos: usize, detail: String| KineticsError::BadC3d {
        file: file.to_owned(),
        location: format!("parameter record at byte {pos}"),
        detail,
    };
    let mut groups: Vec<(i8, String)> = Vec::new();
    let mut raw: Vec<(i8, Param)> = Vec::new();
    let mut pos = start;
    while pos + 2 <= end {
        let (Some(len), Some(group_id)) = (words.i8(pos), words.i8(pos + 1)) else {
            break;
        };
        if len == 0 {
            break;
        }
        let name_len = usize::from(len.unsigned_abs());
        let name = words
            .bytes(pos + 2, name_len)
            .filter(|_| pos + 2 + name_len + 2 <= end)
            .map(trim_text)
            .ok_or_else(|| bad(pos, "the record runs past the parameter section".to_owned()))?;
        let offset_at = pos + 2 + name_len;
        let next = words
            .i16(offset_at)
            .ok_or_else(|| bad(pos, "no offset to the next record".to_owned()))?;
        let last = next == 0;
        let next_pos = if last {
            end
        } else {
            usize::try_from(next)
                .ok()
                .map(|n| offset_at + n)
                .filter(|&n| n > offset_at)
                .ok_or_else(|| {
                    bad(
                        pos,
                        format!("offset to the next record is {next}; it must be positive"),
                    )
                })?
        };
        let record_end = next_pos.min(end);
        if group_id < 0 {
            groups.push((group_id.saturating_neg(), name));
        } else {
            let (values, dims) =
                parse_values(words, offset_at + 2, record_end).ok_or_else(|| {
                    bad(
                        pos,
                        format!(
                            "parameter `{name}`: its type, dimensions or data run past the record"
                        ),
                    )
                })?;
            raw.push((
                group_id,
                Param {
                    group: String::new(),
                    name,
                    dims,
                    values,
                },
            ));
        }
        if last {
            break;
        }
        pos = next_pos;
    }
    let list = raw
        .into_iter()
        .map(|(id, mut p)| {
            p.group = groups
                .iter()
                .find(|(g, _)| *g == id)
                .map(|(_, n)| n.clone())
                .unwrap_or_default();
            p
        })
        .collect();
    Ok(Params {
        file: file.to_owned(),
        list,
    })
}

/// Reads `type | dims | sizes | data` starting at `at`, all before `limit`.
fn parse_values(words: Words<'_>, at: usize, limit: usize) -> Option<(Values, Vec<usize>)> {
    let kind = words.i8(at)?;
    let ndims = usize::from(words.u8(at + 1)?);
    let dims: Vec<usize> = words
        .bytes(at + 2, ndims)?
        .iter()
        .map(|&d| usize::from(d))
        .collect();
    let count = dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d))?;
    let data_at = at + 2 + ndims;
    let width = usize::from(kind.unsigned_abs());
    let data_end = data_at.checked_add(count.checked_mul(width)?)?;
    if data_end > limit {
        return None;
    }
    let values = match kind {
        -1 => Values::Chars(words.bytes(data_at, count)?.to_vec()),
        1 => Values::Bytes(words.bytes(data_at, count)?.to_vec()),
        2 => Values::Ints(
            (0..count)
                .map(|i| words.i16(data_at + 2 * i))
                .collect::<Option<_>>()?,
        ),
        4 => Values::Floats(
            (0..count)
                .map(|i| words.f32(data_at + 4 * i))
                .collect::<Option<_>>()?,
        ),
        _ => return None,
    };
    Some((values, dims))
}

impl Params {
    /// The parameter `group:name` (case-insensitive).
    pub(super) fn get(&self, group: &str, name: &str) -> Option<&Param> {
        self.list
            .iter()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }

    /// An error about `group:name`.
    pub(super) fn error(
        &self,
        group: &str,
        name: &str,
        detail: impl Into<String>,
    ) -> KineticsError {
        KineticsError::BadC3d {
            file: self.file.clone(),
            location: format!(
                "parameter {}:{}",
                quote(group, QUOTE_CHARS),
                quote(name, QUOTE_CHARS)
            ),
            detail: one_line(&detail.into()),
        }
    }

    /// The numbers of `group:name` (integer, byte or float data), None when absent or text.
    pub(super) fn numbers(&self, group: &str, name: &str) -> Option<Vec<f64>> {
        Some(match &self.get(group, name)?.values {
            Values::Ints(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Values::Bytes(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Values::Floats(v) => v.iter().map(|&x| f64::from(x)).collect(),
            Values::Chars(_) => return None,
        })
    }

    /// The first number of `group:name`.
    pub(super) fn scalar(&self, group: &str, name: &str) -> Option<f64> {
        self.numbers(group, name)?.first().copied()
    }

    /// The numbers of `group:name`, which must be present with at least `count` values.
    pub(super) fn require_numbers(
        &self,
        group: &str,
        name: &str,
        count: usize,
    ) -> Result<Vec<f64>, KineticsError> {
        let values = self
            .numbers(group, name)
            .ok_or_else(|| self.error(group, name, "missing or not numeric"))?;
        if values.len() < count {
            return Err(self.error(
                group,
                name,
                format!("has {} values, {count} are needed", values.len()),
            ));
        }
        Ok(values)
    }

    /// The strings of a character parameter: dims `[len]` is one string, `[len, n]` is n strings.
    pub(super) fn strings(&self, group: &str, name: &str) -> Option<Vec<String>> {
        let p = self.get(group, name)?;
        let Values::Chars(chars) = &p.values else {
            return None;
        };
        let width = p.dims.first().copied().unwrap_or(chars.len()).max(1);
        Some(chars.chunks(width).map(trim_text).collect())
    }

    /// Strings continued over `NAME`, `NAME2`, `NAME3`, ... (how C3D stores more than 255 labels).
    pub(super) fn strings_continued(&self, group: &str, name: &str) -> Vec<String> {
        let mut all = self.strings(group, name).unwrap_or_default();
        for k in 2..=99 {
            match self.strings(group, &format!("{name}{k}")) {
                Some(more) => all.extend(more),
                None => break,
            }
        }
        all
    }

    /// The first string of `group:name`.
    pub(super) fn string(&self, group: &str, name: &str) -> Option<String> {
        self.strings(group, name)?.into_iter().next()
    }
}
