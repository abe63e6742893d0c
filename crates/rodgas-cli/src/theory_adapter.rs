//! The one place the CLI touches `rodgas::theory`, so that the contract
//! (`summary(&Params) -> Vec<TheoryValue>`) is used in a single spot.

use anyhow::Result;
use rodgas::Params;

pub use rodgas::theory::TheoryValue;

/// The closed forms at a state point (names as in summary.json's observables).
pub fn summary(p: &Params) -> Result<Vec<TheoryValue>> {
    Ok(rodgas::theory::summary(p))
}
