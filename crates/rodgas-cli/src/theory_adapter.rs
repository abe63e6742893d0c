//! The one place the CLI touches `rodgas::theory`, so that the contract
//! (`summary(&Params) -> Vec<TheoryValue>`) is used in a single spot.

use anyhow::{bail, Result};
use rodgas::Params;

/// A closed-form value for a state point (mirrors `rodgas::theory::TheoryValue`).
#[derive(Debug, Clone, PartialEq)]
pub struct TheoryValue {
    /// Same name as the simulated scalar in summary.json (`temperature`, ...).
    pub name: String,
    pub value: f64,
    pub unit: String,
    /// Where the closed form comes from (paper equation, reference).
    pub source: String,
    /// Exact (elastic equilibrium, free rods) or approximate (the paper's mean-field forms).
    pub exact: bool,
}

/// The closed forms at a state point.
pub fn summary(_p: &Params) -> Result<Vec<TheoryValue>> {
    bail!("theory is not available in this build (rodgas::theory::summary is not merged yet)")
}
