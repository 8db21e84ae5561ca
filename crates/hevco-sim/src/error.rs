//! The one error type of the simulation crate.
//!
//! Errors are for bad input only (a design that cannot follow the cycle is *data*, see
//! [`crate::sim::Constraints`]). Every message names where the problem is (file, line, key or column),
//! the value found and what is allowed, on one line:
//! `cycle.csv, line 7, column speed_mps: got -1.2; allowed: a finite speed ≥ 0 m/s`.

/// Bad input to the simulation crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A value that is out of range or malformed.
    #[error("{location}: got {value}; allowed: {allowed}")]
    Invalid {
        /// Where: file, line, key, column or parameter name.
        location: String,
        /// The value found, as text.
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// A file that could not be parsed at all (syntax error, missing header, …).
    #[error("{location}: {message}")]
    Parse {
        /// Where: file, and line where known.
        location: String,
        /// What went wrong.
        message: String,
    },
}

impl SimError {
    /// An [`SimError::Invalid`] error.
    pub fn invalid(location: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        Self::Invalid {
            location: location.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A [`SimError::Parse`] error.
    pub fn parse(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Parse {
            location: location.into(),
            message: message.into(),
        }
    }

    /// Prefixes the location with a file or context name (`"vehicle.toml"`, `"engine map"`).
    pub fn within(self, context: &str) -> Self {
        match self {
            Self::Invalid {
                location,
                value,
                allowed,
            } => Self::Invalid {
                location: format!("{context}, {location}"),
                value,
                allowed,
            },
            Self::Parse { location, message } => Self::Parse {
                location: format!("{context}, {location}"),
                message,
            },
        }
    }
}

fn line_of(text: &str, offset: usize) -> (usize, String) {
    let bytes = text.as_bytes();
    let end = offset.min(bytes.len());
    let number = bytes[..end].iter().filter(|b| **b == b'\n').count() + 1;
    let raw = text.lines().nth(number - 1).unwrap_or("").trim();
    // Control characters (a bare CR, tabs, …) are shown escaped so the message stays on one line.
    let line: String = raw
        .chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect();
    let line = line.as_str();
    let mut excerpt: String = line.chars().take(60).collect();
    if excerpt.len() < line.len() {
        excerpt.push('…');
    }
    (number, excerpt)
}

/// Turns a TOML error into a one-line [`SimError`] naming the file, the line and its text.
pub fn toml_error(text: &str, source: &str, err: &toml::de::Error) -> SimError {
    let message = err.message().trim().replace('\n', " ");
    match err.span() {
        // A missing key has no line of its own (the span is the whole table).
        Some(_) if message.starts_with("missing field") => SimError::parse(source, message),
        Some(span) => {
            let (number, excerpt) = line_of(text, span.start);
            let location = if excerpt.is_empty() {
                format!("{source}, line {number}")
            } else {
                format!("{source}, line {number} (`{excerpt}`)")
            };
            SimError::parse(location, message)
        }
        None => SimError::parse(source, message),
    }
}

/// Formats a number for a message: plain when ordinary, scientific when huge or tiny.
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-6..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn with_unit(text: String, unit: &str) -> String {
    if unit.is_empty() {
        text
    } else {
        format!("{text} {unit}")
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub(crate) fn check_range(location: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(SimError::invalid(
            location,
            fmt_num(value),
            with_unit(format!("a finite number in [{lo}, {hi}]"), unit),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn check_positive(location: &str, value: f64, unit: &str) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::invalid(
            location,
            fmt_num(value),
            with_unit("a finite number > 0".into(), unit),
        ))
    }
}

/// Checks an efficiency: finite, in (0, 1].
pub(crate) fn check_efficiency(location: &str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 && value <= 1.0 {
        Ok(value)
    } else {
        Err(SimError::invalid(
            location,
            fmt_num(value),
            "an efficiency in (0, 1]",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_efficiency_is_in_the_half_open_interval_from_zero_to_one() {
        // A stage passes a fraction of its input: 0 passes nothing (every loss would be infinite
        // under the β convention's division), above 1 it would make energy.
        for bad in [0.0, -0.5, 1.0 + f64::EPSILON, f64::NAN, f64::INFINITY] {
            assert!(check_efficiency("e", bad).is_err(), "{bad} accepted");
        }
        for good in [f64::MIN_POSITIVE, 0.5, 1.0] {
            assert_eq!(check_efficiency("e", good).ok(), Some(good));
        }
        let msg = check_efficiency("transmission.gearbox_efficiency", 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("transmission.gearbox_efficiency") && msg.contains("(0, 1]"),
            "{msg}"
        );
    }
}
