//! The text format of sample sets.
//!
//! One point per line: `x y`, `x,y` or `x<TAB>y` (any mix of commas, spaces and tabs between the two
//! numbers). Blank lines are ignored, and so is everything from `#` to the end of a line. The first
//! non-blank line may be a header of two names (`x,y`, `u v`, `px py`, ...). Numbers are decimal
//! floating point as Rust reads them (`0.5`, `.5`, `1e-300`, `5e-324`); each must be finite and in
//! `[0, 1]`. A UTF-8 byte-order mark at the start is ignored. Errors quote at most
//! [`QUOTED_CHARACTERS`] characters of the line. Writing uses the shortest text that reads back to
//! the same double.

use crate::predicates::Point;
use crate::sample_set::{check_coordinate, SampleSet, SampleSetError};
use std::fmt;

/// A reading error, with the 1-based line it was found on (`None`: the input as a whole).
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// The 1-based line, or `None` for the input as a whole (no points at all).
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for ParseError {}

fn error(line: usize, message: String) -> ParseError {
    ParseError { line: Some(line), message }
}

/// Errors quote at most this many characters of the offending text (a 1 MB line is not echoed).
pub const QUOTED_CHARACTERS: usize = 60;

/// `text` for an error message: whole if short, else its start and the number of characters left.
/// Every error that echoes its input goes through it (sample sets, atlas entries, names).
pub(crate) fn quoted(text: &str) -> String {
    let count = text.chars().count();
    if count <= QUOTED_CHARACTERS {
        return text.to_string();
    }
    let start: String = text.chars().take(QUOTED_CHARACTERS).collect();
    format!("{start}… ({} more characters)", count - QUOTED_CHARACTERS)
}

/// True for a header field: a name such as `x`, `px` or `sample_y`.
fn is_name(field: &str) -> bool {
    let mut chars = field.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !matches!(field.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity")
}

fn split_fields(content: &str) -> Vec<&str> {
    // Commas and white space both separate; a comma with spaces around it is one separator, but two
    // commas in a row leave an empty field, which is an error worth naming.
    let mut fields = Vec::new();
    for chunk in content.split(',') {
        let words: Vec<&str> = chunk.split_whitespace().collect();
        if words.is_empty() {
            fields.push("");
        } else {
            fields.extend(words);
        }
    }
    fields
}

/// Reads a sample set from text.
pub fn parse_points(text: &str) -> Result<SampleSet, ParseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut points = Vec::new();
    let mut seen_data_line = false;
    for (index, raw) in text.lines().enumerate() {
        let line_number = index + 1;
        let content = match raw.find('#') {
            Some(at) => &raw[..at],
            None => raw,
        };
        let content = content.trim();
        if content.is_empty() {
            continue;
        }
        let fields = split_fields(content);
        let first_data_line = !seen_data_line;
        seen_data_line = true;
        if first_data_line && fields.len() == 2 && fields.iter().all(|f| is_name(f)) {
            continue; // a header such as `x,y`
        }
        if fields.iter().any(|f| f.is_empty()) {
            return Err(error(line_number, format!("empty field in '{}'", quoted(content))));
        }
        if fields.len() != 2 {
            return Err(error(
                line_number,
                format!("expected two numbers (x and y), found {} field(s) in '{}'", fields.len(), quoted(content)),
            ));
        }
        let mut xy = [0.0f64; 2];
        for (k, (field, axis)) in fields.iter().zip(['x', 'y']).enumerate() {
            let value: f64 = field
                .parse()
                .map_err(|_| error(line_number, format!("{axis}: '{}' is not a number", quoted(field))))?;
            xy[k] = check_coordinate(points.len(), axis, value).map_err(|e| match e {
                SampleSetError::NotFinite { .. } => {
                    error(line_number, format!("{axis}: '{}' is not a finite number", quoted(field)))
                }
                SampleSetError::OutOfPixel { .. } => {
                    error(line_number, format!("{axis} = {} is outside the pixel [0, 1]", quoted(field)))
                }
                SampleSetError::Empty => unreachable!("a coordinate check never reports an empty set"),
            })?;
        }
        points.push(Point::new(xy[0], xy[1]));
    }
    SampleSet::new(points).map_err(|e| match e {
        SampleSetError::Empty => ParseError {
            line: None,
            message: "no points: the input has no data lines (at least one point `x y` is needed)".into(),
        },
        other => ParseError { line: None, message: other.to_string() },
    })
}

/// The shortest decimal text that reads back to exactly `v`.
pub fn format_coordinate(v: f64) -> String {
    // Rust's `Debug` for f64 is the shortest round-trip representation (exponent form for tiny
    // values, which is shorter than 300 zeros).
    format!("{v:?}")
}

/// `v` in positional notation with `digits` significant digits (`0.18554687500000000` for 17).
pub fn format_significant(v: f64, digits: usize) -> String {
    assert!(digits >= 1 && v.is_finite());
    if v == 0.0 {
        return format!("{:.*}", digits - 1, 0.0);
    }
    // The decimal exponent of v after rounding to `digits` digits, read off the scientific form so
    // that 0.099999... rounding up to 0.1 gets the right number of decimals.
    let scientific = format!("{:.*e}", digits - 1, v);
    let exponent: i32 = scientific.rsplit('e').next().and_then(|e| e.parse().ok()).expect("an exponent");
    let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
    format!("{v:.decimals$}")
}

/// `v` rounded to `digits` significant digits, without trailing zeros: `0.125`, `0.0938`, `0`,
/// for labels (where 17 digits do not fit and `0.12` for `0.125` misleads).
pub fn format_short(v: f64, digits: usize) -> String {
    let text = format_significant(v, digits);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Writes points in the text format, one `x y` per line, with an optional comment header.
pub fn format_points(points: &[Point], comment: Option<&str>) -> String {
    let mut out = String::with_capacity(points.len() * 40);
    if let Some(comment) = comment {
        for line in comment.lines() {
            out.push_str("# ");
            out.push_str(line);
            out.push('\n');
        }
    }
    for p in points {
        out.push_str(&format_coordinate(p.x));
        out.push(' ');
        out.push_str(&format_coordinate(p.y));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> ParseError {
        parse_points(text).expect_err("should not parse")
    }

    #[test]
    fn the_three_separators_comments_blank_lines_and_a_header() {
        let set = parse_points("x,y\n# a comment\n0.5 0.25\n\n0.125,1\n1\t0  # trailing\n0 , 0.75\r\n").unwrap();
        let xy: Vec<(f64, f64)> = set.points().iter().map(|p| (p.x, p.y)).collect();
        assert_eq!(xy, vec![(0.5, 0.25), (0.125, 1.0), (1.0, 0.0), (0.0, 0.75)]);
    }

    #[test]
    fn errors_name_the_line_and_the_problem() {
        let e = err("0.5 0.5\n0.5 abc\n");
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("'abc' is not a number"), "{e}");
        let e = err("0.5\n");
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("found 1"), "{e}");
        let e = err("0.1 0.2 0.3\n");
        assert!(e.message.contains("found 3"), "{e}");
        let e = err("0.1 0.2\nnan 0.3\n");
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("not a finite number"), "{e}");
        let e = err("inf 0.3\n");
        assert!(e.message.contains("not a finite number"), "{e}");
        let e = err("0.1 1.5\n");
        assert!(e.message.contains("outside the pixel"), "{e}");
        let e = err("0.1 -0.25\n");
        assert!(e.message.contains("outside the pixel"), "{e}");
        let e = err("# nothing\n\n");
        assert_eq!(e.line, None);
        assert!(e.message.contains("no points"), "{e}");
        let e = err("x,y\n");
        assert!(e.message.contains("no points"), "{e}");
        let e = err("0.1,,0.2\n");
        assert!(e.message.contains("empty field"), "{e}");
        // A header only on the first data line.
        let e = err("0.1 0.2\nx y\n");
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn a_byte_order_mark_is_ignored_and_long_lines_are_not_echoed() {
        // A file saved by an editor that writes a BOM: '\u{feff}0.25' was "not a number".
        let set = parse_points("\u{feff}0.25 0.5\n0.75 0.5\n").unwrap();
        assert_eq!(set.points()[0], Point::new(0.25, 0.5));
        let long = format!("0.5 {}\n", "9".repeat(1_000_000));
        let e = err(&long);
        assert!(e.message.len() < 200, "{} bytes of message", e.message.len());
        assert!(e.message.contains("more characters"), "{e}");
        let many = format!("{}\n", "0.5 ".repeat(100_000));
        assert!(err(&many).message.len() < 200);
    }

    #[test]
    fn significant_digits() {
        assert_eq!(format_significant(0.185546875, 17), "0.18554687500000000");
        assert_eq!(format_significant(1.0, 17), "1.0000000000000000");
        assert_eq!(format_significant(0.0625, 17), "0.062500000000000000");
        assert_eq!(format_significant(0.0, 17), "0.0000000000000000");
        assert_eq!(format_significant(0.1, 3), "0.100");
        assert_eq!(format_significant(0.09999, 2), "0.10");
        assert_eq!(format_significant(12.5, 3), "12.5");
        assert_eq!(format_short(0.125, 3), "0.125");
        assert_eq!(format_short(0.0, 3), "0");
        assert_eq!(format_short(0.09375, 3), "0.0938");
        assert_eq!(format_short(1.0, 3), "1");
        // 17 significant digits identify the double.
        let v = 0.1666666666666667_f64;
        assert_eq!(format_significant(v, 17).parse::<f64>().unwrap(), v);
    }

    #[test]
    fn tiny_values_read_and_write_back_exactly() {
        let set = parse_points("1e-300 5e-324\n-0 1\n").unwrap();
        assert_eq!(set.points()[0], Point::new(1e-300, f64::from_bits(1)));
        assert!(set.points()[1].x.is_sign_positive());
        let text = format_points(set.points(), None);
        assert_eq!(parse_points(&text).unwrap(), set);
    }
}
