//! Untrusted text made safe to show in an error message: one line, printable, bounded.
//!
//! File contents and file names reach messages (a header value, a label, a unit); a mutated or
//! hostile file can carry control characters, line breaks or megabytes of them. [`quote`]
//! shortens and escapes such a piece; [`one_line`] escapes a whole message at a front door.

use std::fmt::Write;

/// Writes `c` to `out` as itself when printable, else escaped (`\n`, `\t`, `\u{1b}`).
fn push_escaped(out: &mut String, c: char) {
    match c {
        '\n' => out.push_str("\\n"),
        '\r' => out.push_str("\\r"),
        '\t' => out.push_str("\\t"),
        c if c.is_control() || is_invisible(c) => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
        c => out.push(c),
    }
}

/// Format characters and separators that print as nothing or break a line (U+2028, bidi
/// overrides, zero-width marks, the byte-order mark).
fn is_invisible(c: char) -> bool {
    matches!(c, '\u{2028}' | '\u{2029}' | '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

/// `text` escaped ([`one_line`]) and cut after `max_chars` characters, the cut saying how many
/// characters were left out: for quoting a piece of an untrusted file in a message.
///
/// # Example
/// ```
/// use stancelab_core::text::quote;
/// assert_eq!(quote("a\nb", 10), "a\\nb");
/// assert_eq!(quote("abcdef", 3), "abc... (3 more characters)");
/// ```
#[must_use]
pub fn quote(text: &str, max_chars: usize) -> String {
    let mut out = String::new();
    let mut chars = text.chars();
    for c in chars.by_ref().take(max_chars) {
        push_escaped(&mut out, c);
    }
    let rest = chars.count();
    if rest > 0 {
        let _ = write!(out, "... ({rest} more characters)");
    }
    out
}

/// `message` on one printable line: line breaks, control and invisible characters escaped,
/// nothing cut.
///
/// # Example
/// ```
/// use stancelab_core::text::one_line;
/// assert_eq!(one_line("bad\u{1b}[31m value\r\n"), "bad\\u{1b}[31m value\\r\\n");
/// ```
#[must_use]
pub fn one_line(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    for c in message.chars() {
        push_escaped(&mut out, c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quote_escapes_every_control_character() {
        let all: String = (0u8..32).map(char::from).chain(['\u{7f}']).collect();
        let q = quote(&all, 100);
        assert!(q.chars().all(|c| !c.is_control()), "{q}");
        assert!(q.contains("\\u{0}") && q.contains("\\n") && q.contains("\\u{7f}"));
    }

    #[test]
    fn quote_counts_what_it_cuts() {
        assert_eq!(
            quote(&"x".repeat(1000), 8),
            "xxxxxxxx... (992 more characters)"
        );
        assert_eq!(quote("short", 8), "short");
    }

    #[test]
    fn one_line_keeps_printable_text_and_escapes_separators() {
        assert_eq!(one_line("frame 3: 41 kPa"), "frame 3: 41 kPa");
        assert_eq!(one_line("a\u{2028}b\u{202e}c"), "a\\u{2028}b\\u{202e}c");
    }
}
