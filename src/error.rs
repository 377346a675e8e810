//! The one error type of the core: a message that names what is wrong and the allowed range.

use std::fmt;

/// Something the engine refused: a bad scenario, parameter or edit. The running world is unchanged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// The field at fault, as a path into the scenario (`params.v_max`, `obstacles[2].radius`), when
    /// there is one.
    pub field: Option<String>,
    /// What is wrong, with the allowed range or values.
    pub message: String,
}

impl Error {
    /// An error about one field.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Error {
        Error {
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// An error about the input as a whole (for example JSON that does not parse).
    pub fn input(message: impl Into<String>) -> Error {
        Error {
            field: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.field {
            Some(field) => write!(f, "{field}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for Error {}

/// A number as messages print it: to 12 significant digits (`0.15`, not `0.15000000000000002`), and
/// short when very large or small (`1e308`, not 309 digits; `1e-9`).
pub fn num(v: f64) -> String {
    // (serde_json's float reader, not core's `parse`: the browser build carries one reader only.)
    let v = serde_json::from_str::<f64>(&format!("{v:.11e}")).unwrap_or(v);
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Reads `T` from JSON text; a refusal names the member it stopped at (`params.w`, found by
/// [`json_path_at`]) with the values a parameter allows, or says `{what} JSON: …` when it is nobody's
/// (a file cut short, not JSON at all).
pub fn read_json<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> Result<T, Error> {
    serde_json::from_str(text).map_err(|e: serde_json::Error| {
        // A file cut short is nobody's member.
        let path = if e.is_eof() {
            String::new()
        } else {
            json_path_at(text, e.line(), e.column())
        };
        let allowed = path
            .trim_start_matches("scenario.")
            .strip_prefix("params.")
            .and_then(crate::params::info)
            .map(|i| i.kind.allowed());
        let e = json(&path, &e, allowed);
        match e.field {
            Some(_) => e,
            None => Error::input(format!("{what} JSON: {}", e.message)),
        }
    })
}

/// The path of the member a JSON reader stopped at (`params.w`, `obstacles[2].center[1]`; empty at
/// the top), from the line and column it gives (serde_json's: 1-based lines, columns in bytes).
/// A small scan of the text up to there, keeping the stack of objects (with the member being
/// read) and arrays (with the index): serde_json gives a position but no path, and a crate that
/// tracks paths while deserializing costs the browser build 6 KB.
pub fn json_path_at(text: &str, line: usize, column: usize) -> String {
    enum Frame {
        Object {
            key: Option<String>,
            expect_key: bool,
        },
        Array {
            index: usize,
        },
    }
    let bytes = text.as_bytes();
    let mut end = 0;
    let mut l = 1;
    while l < line && end < bytes.len() {
        if bytes[end] == b'\n' {
            l += 1;
        }
        end += 1;
    }
    let mut end = (end + column).min(bytes.len());
    // A reader that had read past the member's end (to its comma) still means that member.
    while end > 0 && matches!(bytes[end - 1], b',' | b' ' | b'\n' | b'\r' | b'\t') {
        end -= 1;
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < end {
        match bytes[i] {
            b'{' => stack.push(Frame::Object {
                key: None,
                expect_key: true,
            }),
            b'[' => stack.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object { key, expect_key }) => {
                    *key = None;
                    *expect_key = true;
                }
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            b':' => {
                if let Some(Frame::Object { expect_key, .. }) = stack.last_mut() {
                    *expect_key = false;
                }
            }
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                if let Some(Frame::Object {
                    key,
                    expect_key: true,
                }) = stack.last_mut()
                {
                    *key = Some(text.get(start..i.min(text.len())).unwrap_or("").to_string());
                }
            }
            _ => {}
        }
        i += 1;
    }
    let mut path = String::new();
    for f in &stack {
        match f {
            Frame::Object { key: Some(k), .. } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object { key: None, .. } => break,
            Frame::Array { index } => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// The error of a scenario file (or any JSON input) that serde refused at `path` (`params.w`,
/// `obstacles[2].radius`; empty at the top), in the one form of every refusal: the field, what it
/// must be, what it got. `allowed` is the field's own range when known (the parameter table's),
/// else the type serde expected is put in words.
pub fn json(path: &str, e: &serde_json::Error, allowed: Option<String>) -> Error {
    let text = e.to_string();
    let text = text
        .rsplit_once(" at line ")
        .map_or(text.as_str(), |(head, _)| head);
    let at = format!("(line {}, column {})", e.line(), e.column());
    let words = |expected: &str| {
        allowed.clone().unwrap_or_else(|| {
            match expected.trim() {
                "f64" | "f32" => "a number",
                "u64" | "u32" | "usize" | "u8" | "u16" => "a whole number, 0 or more",
                "i64" | "i32" => "a whole number",
                "a boolean" => "true or false",
                "a string" => "a string",
                "a sequence" => "a list",
                other if other.starts_with("a sequence of 2") => "a point [x, y] of two numbers",
                other => other,
            }
            .to_string()
        })
    };
    let message = if let Some(rest) = text
        .strip_prefix("invalid type: ")
        .or_else(|| text.strip_prefix("invalid value: "))
    {
        match rest.split_once(", expected ") {
            Some((got, expected)) => {
                let got = match got.split_once(' ') {
                    Some(("string", t)) => format!("the string {t}"),
                    Some(("integer" | "floating" | "boolean", t)) => {
                        t.trim_start_matches("point ").trim_matches('`').to_string()
                    }
                    _ => match got {
                        "sequence" => "a list".to_string(),
                        "map" => "an object".to_string(),
                        "unit value" | "null" => "null".to_string(),
                        other => other.to_string(),
                    },
                };
                format!("must be {}, got {got} {at}", words(expected))
            }
            None => format!("{rest} {at}"),
        }
    } else if text.starts_with("number out of range") {
        format!(
            "must be {}, got a number too large for 64-bit floating point {at}",
            words("f64")
        )
    } else if text == "trailing characters" {
        format!("has more values than it takes {at}")
    } else if let Some(a) = &allowed {
        format!("must be {a} ({text}) {at}")
    } else {
        format!("{text} {at}")
    };
    // A duplicate or missing member is the member's fault, not its object's.
    let member = ["duplicate field `", "missing field `"]
        .iter()
        .find_map(|p| text.strip_prefix(p))
        .and_then(|rest| rest.split_once('`'))
        .map(|(key, _)| key);
    let path = match (member, path) {
        (Some(key), "" | ".") => key.to_string(),
        (Some(key), p) if p == key || p.ends_with(&format!(".{key}")) => p.to_string(),
        (Some(key), parent) => format!("{parent}.{key}"),
        (None, path) => path.to_string(),
    };
    let path = path.as_str();
    if path.is_empty() || path == "." {
        Error::input(message)
    } else {
        Error::field(path, message)
    }
}

/// `Ok` when `v` is finite and within `[lo, hi]`; otherwise an error naming `field`, the range and
/// the unit.
pub fn check_range(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Error> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(Error::field(
            field,
            format!(
                "must be a number in [{}, {}]{unit}, got {}",
                num(lo),
                num(hi),
                num(v)
            ),
        ))
    }
}

/// `Ok` when the integer `v` is within `[lo, hi]`.
pub fn check_count(field: &str, v: u64, lo: u64, hi: u64) -> Result<(), Error> {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must be a whole number in [{lo}, {hi}], got {v}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path at the end of the first line that ends with `<`.
    fn at(text: &str) -> String {
        let (line, col) = text
            .lines()
            .enumerate()
            .find_map(|(k, l)| l.find('<').map(|c| (k + 1, c)))
            .unwrap();
        json_path_at(&text.replace('<', " "), line, col)
    }

    #[test]
    fn the_path_follows_objects_arrays_and_strings_with_escapes() {
        assert_eq!(at(r#"{"a": {"b": 1<}}"#), "a.b");
        assert_eq!(at(r#"{"a": [1, 2, [3, 4<]]}"#), "a[2][1]");
        assert_eq!(at(r#"{"s": "x,\"y\":[", "t": 2<}"#), "t");
        assert_eq!(at("{\"a\": 1,\n \"b\": {\"c\": [0,\n 1<]}}"), "b.c[1]");
        assert_eq!(at(r#"{"a": {"b": 1}<}"#), "a");
        assert_eq!(at(r#"{"a": {"b": 1},<"#), "a");
        assert_eq!(at(r#"<{"a": 1}"#), "");
    }
}
