//! The crate's one error type. Every variant carries what a user needs to fix the input:
//! the field or line it concerns, the offending value and the reason.

use thiserror::Error;

/// A number as a message shows it: as Rust writes it from 1e-4 to 1e15 (and 0), in exponent
/// form beyond, where `{}` would write 1e300 as 301 digits and 1e-300 as 302.
///
/// ```
/// use hump::error::Shown;
/// assert_eq!(Shown(0.0001).to_string(), "0.0001");
/// assert_eq!(Shown(-2.5e6).to_string(), "-2500000");
/// assert_eq!(Shown(1e300).to_string(), "1e300");
/// assert_eq!(Shown(-1.5e-300).to_string(), "-1.5e-300");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in the core. No variant is a bare string: each names what is
/// wrong so that the CLI and the page can show it next to the input that caused it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A numeric parameter is outside its physical range or not finite.
    #[error("`{field}` = {}: {reason}", Shown(*.value))]
    InvalidParameter {
        /// Key or parameter name (the MODEL.md symbol where there is one).
        field: String,
        /// The rejected value.
        value: f64,
        /// Why it was rejected, e.g. "must be > 0".
        reason: String,
    },
    /// A JSON object has a key that the schema does not know.
    #[error("unknown key `{key}` in {context}")]
    UnknownKey {
        /// The unexpected key.
        key: String,
        /// What was being read ("car", "truck", "profile" …).
        context: String,
    },
    /// A JSON object lacks a required key.
    #[error("missing key `{key}` in {context}")]
    MissingKey {
        /// The missing key.
        key: String,
        /// What was being read.
        context: String,
    },
    /// Text could not be read as the expected format (JSON syntax, wrong type of value …).
    #[error("{context}: {message}")]
    Parse {
        /// What was being read.
        context: String,
        /// What the parser said.
        message: String,
    },
    /// A line of pasted string-gauge readings could not be used.
    #[error("gauge readings{}: {reason}", if *line == 0 { String::new() } else { format!(", line {line}") })]
    Gauge {
        /// 1-based line number in the pasted text (0 when the problem is not tied to a line).
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A curve fit is impossible with the data given (too few points, singular system …).
    #[error("fit: {reason}")]
    Fit {
        /// What prevented the fit.
        reason: String,
    },
    /// A numerical routine failed (an eigen-decomposition that did not converge, a singular
    /// matrix). Carries what was being computed.
    #[error("numerical failure while computing {what}: {reason}")]
    Numerical {
        /// The computation that failed.
        what: String,
        /// Details.
        reason: String,
    },
    /// An optimizer state or setting is inconsistent.
    #[error("optimizer: {reason}")]
    Optimizer {
        /// Details.
        reason: String,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            field: field.into(),
            value,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::invalid(field, value, "must be a finite number"));
    }
    if value <= 0.0 {
        return Err(Error::invalid(field, value, "must be > 0"));
    }
    Ok(value)
}

/// Checks that `value` is finite and not negative.
pub fn non_negative(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::invalid(field, value, "must be a finite number"));
    }
    if value < 0.0 {
        return Err(Error::invalid(field, value, "must be >= 0"));
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub fn finite(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::invalid(field, value, "must be a finite number"));
    }
    Ok(value)
}
