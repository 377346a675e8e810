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
            format!("must be a number in [{lo}, {hi}]{unit}, got {v}"),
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
