//! The closed forms that `rodgas theory` prints: [`rodgas::theory::summary`]
//! at a state point, as the command's `Result`. The figures and checks of
//! `rodgas reproduce` call `rodgas::theory` directly.

use anyhow::Result;
use rodgas::Params;

pub use rodgas::theory::TheoryValue;

/// The closed forms at a state point (names as in summary.json's observables).
pub fn summary(p: &Params) -> Result<Vec<TheoryValue>> {
    Ok(rodgas::theory::summary(p))
}
