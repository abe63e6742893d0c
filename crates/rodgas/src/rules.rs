//! Broken rules of the user's input: [`ParamError`] names the parameter
//! and the rule, and the small checks every piece of the model uses.
//! At the bottom of the library, so that every layer can report one.

use thiserror::Error;

/// A parameter that breaks a rule. The message names the parameter and the rule.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{parameter} {rule}")]
pub struct ParamError {
    /// Name of the offending parameter, as spelled on the command line / in TOML.
    pub parameter: String,
    /// The rule it breaks, including the value it had.
    pub rule: String,
}

impl ParamError {
    pub fn new(parameter: impl Into<String>, rule: impl Into<String>) -> Self {
        Self {
            parameter: parameter.into(),
            rule: rule.into(),
        }
    }

    /// The same error with its parameter named inside a table:
    /// `observers.` + `velocity_pdf_bins`.
    pub fn within(self, table: &str) -> Self {
        Self {
            parameter: format!("{table}.{}", self.parameter),
            rule: self.rule,
        }
    }
}

/// `x` is a finite number.
pub fn finite(name: &str, x: f64) -> Result<(), ParamError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(
            name,
            format!("must be a finite number, got {x}"),
        ))
    }
}

/// `x` is a finite number > 0.
pub fn positive(name: &str, x: f64) -> Result<(), ParamError> {
    finite(name, x)?;
    if x > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(name, format!("must be > 0, got {x}")))
    }
}

/// `x` is a finite number >= 0.
pub fn non_negative(name: &str, x: f64) -> Result<(), ParamError> {
    finite(name, x)?;
    if x >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(name, format!("must be >= 0, got {x}")))
    }
}
