//! One error type for the whole of Stride's core (stride-core and the crates it re-exports):
//! every failure a person can cause (a malformed file, a value out of range) becomes a message that
//! says what is wrong and where, never a panic.

use std::fmt;

/// An error with a human-readable message and, where known, the place it refers to
/// (a file line, a JSON field, a clip name).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    message: String,
}

impl Error {
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }

    /// The same error with a prefix naming where it happened, e.g. `scene.obstacles[2]`.
    #[must_use]
    pub fn context(self, place: impl fmt::Display) -> Self {
        Self {
            message: format!("{place}: {}", self.message),
        }
    }

    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl From<serde_json::Error> for Error {
    fn from(e: serde_json::Error) -> Self {
        Error::new(format!("invalid JSON: {e}"))
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Refuses a setting that is not a finite number in `[lo, hi]`, naming it: "`owner` `name` =
/// `value` is outside [`lo`, `hi`]" (e.g. "hyperparameter gamma = 1 is outside [0, 0.999999]").
pub fn check_within(owner: &str, name: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if !(value.is_finite() && value >= lo && value <= hi) {
        crate::bail!("{owner} {name} = {value} is outside [{lo}, {hi}]");
    }
    Ok(())
}

/// Early-return with a formatted [`Error`].
#[macro_export]
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err($crate::Error::new(format!($($arg)*)))
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn check_within_keeps_the_bounds_and_names_what_is_wrong() {
        assert!(check_within("config", "alpha", 0.0, 0.0, 1.0).is_ok());
        assert!(check_within("config", "alpha", 1.0, 0.0, 1.0).is_ok());
        let e = check_within("hyperparameter", "gamma", 1.0, 0.0, 0.999_999).unwrap_err();
        assert_eq!(e.message(), "hyperparameter gamma = 1 is outside [0, 0.999999]");
        assert!(check_within("config", "alpha", f64::NAN, 0.0, 1.0).is_err());
        assert!(check_within("config", "alpha", f64::INFINITY, 0.0, f64::INFINITY).is_err());
    }
}
