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
    let v = format!("{v:.11e}").parse::<f64>().unwrap_or(v);
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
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
    // serde_path_to_error says `?` where no member was read yet (a file cut short).
    let path = if path == "?" { "" } else { path };
    let path = match (member, path) {
        (Some(key), "" | ".") => key.to_string(),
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
