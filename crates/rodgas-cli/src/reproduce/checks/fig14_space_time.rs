//! Fig. 14: the space-time picture of the large system at the paper's
//! point, r = 1 and r = 0.6: every rod's position against time over a
//! window, coloured by its velocity (the trajectory window of the run,
//! `observers.trajectory_*`). It shows clusters forming and dissolving; it
//! draws, and checks nothing.

use super::{Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::plan;
use anyhow::{bail, Result};
use rodgas::results::{Observable, TableKind};
use rodgas::{Estimate, Params};

/// The restitutions shown.
pub const SHOWN: [f64; 2] = [1.0, 0.6];

/// One trajectory window.
pub struct Window {
    pub r: f64,
    pub params: Params,
    /// Granular temperature of the run (scales the colours).
    pub temperature: Estimate,
    /// Frame times, relative to the first frame [time].
    pub times: Vec<f64>,
    /// Per rod (in label order): unwrapped positions and velocities per frame.
    pub x: Vec<Vec<f64>>,
    pub v: Vec<Vec<f64>>,
}

pub struct SpaceTime {
    pub windows: Vec<Window>,
}

/// Nothing is checked: the picture illustrates Figs. 7, 13 and 11.
pub struct SpaceTimeOutcome;

impl FigureChecks for SpaceTime {
    type Outcome = SpaceTimeOutcome;
    const FIGURE: &'static str = "fig14";

    fn measure(d: &Data) -> Result<Self> {
        let windows = SHOWN
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [t, x, v] = d.columns(&name, TableKind::Trajectory, ["t", "x", "v"])?;
                // Rows are frame-major: the first frame's rows share its time.
                let rods = t.iter().take_while(|&&x| x == t[0]).count();
                if rods == 0 {
                    bail!("point {name} recorded no trajectory frame");
                }
                let frames = t.len() / rods;
                let times: Vec<f64> = (0..frames).map(|f| t[f * rods] - t[0]).collect();
                let per_rod = |col: &[f64]| -> Vec<Vec<f64>> {
                    (0..rods)
                        .map(|i| (0..frames).map(|f| col[f * rods + i]).collect())
                        .collect()
                };
                Ok(Window {
                    r,
                    params: d.params(&name)?,
                    temperature: d.obs(&name, Observable::Temperature)?,
                    times,
                    x: per_rod(&x),
                    v: per_rod(&v),
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { windows })
    }

    fn check(&self) -> SpaceTimeOutcome {
        SpaceTimeOutcome
    }
}

impl Checked for SpaceTimeOutcome {
    fn checks(&self) -> Vec<Check> {
        Vec::new()
    }
}
