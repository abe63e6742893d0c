//! Fig. 14: the space-time picture of the large system at the paper's
//! point, r = 1 and r = 0.6: every rod's position against time over a
//! window, coloured by its velocity (the trajectory window of the run,
//! `observers.trajectory_*`). The picture shows neighbours moving together
//! in the inelastic gas; its checks read that from the same window: the
//! correlation of neighbouring rods' velocities, <v_i v_{i+1}>/<v^2>, is 0
//! for elastic rods (independent Maxwellians, docs/physics.md §4) and positive for
//! r < 1 (the velocity correlations of the paper's §IV.C).

use super::{exact, exceeds, Check, Checked, FigureChecks};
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

/// Groups of consecutive frames the velocity correlation's error is
/// estimated from.
pub const FRAME_GROUPS: usize = 8;

pub struct SpaceTimeOutcome {
    /// The elastic neighbour velocity correlation against 0 (exact).
    pub elastic: Option<Check>,
    /// The inelastic one above 0.
    pub inelastic: Vec<Check>,
    /// (r, <v_i v_{i+1}>/<v^2>).
    pub correlation: Vec<(f64, Estimate)>,
}

impl Window {
    /// <v_i v_{i+1}>/<v^2> over neighbouring recorded rods, per frame,
    /// averaged in [`FRAME_GROUPS`] groups of consecutive frames (mean and
    /// standard error over the groups).
    pub fn neighbour_correlation(&self) -> Estimate {
        let frames = self.times.len();
        let per_frame: Vec<f64> = (0..frames)
            .map(|f| {
                let (mut cross, mut square) = (0.0, 0.0);
                for i in 0..self.v.len() {
                    square += self.v[i][f] * self.v[i][f];
                    if i + 1 < self.v.len() {
                        cross += self.v[i][f] * self.v[i + 1][f];
                    }
                }
                let pairs = self.v.len().saturating_sub(1).max(1) as f64;
                (cross / pairs) / (square / self.v.len().max(1) as f64)
            })
            .collect();
        let size = (frames / FRAME_GROUPS).max(1);
        let groups: Vec<f64> = per_frame
            .chunks(size)
            .filter(|c| c.len() == size)
            .map(|c| c.iter().sum::<f64>() / c.len() as f64)
            .collect();
        Estimate::of_samples(&groups)
    }
}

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
        let fig = Self::FIGURE;
        let mut o = SpaceTimeOutcome {
            elastic: None,
            inelastic: Vec::new(),
            correlation: Vec::new(),
        };
        for w in &self.windows {
            let c = w.neighbour_correlation();
            o.correlation.push((w.r, c));
            let name = format!("neighbour velocity correlation in the window, r = {}", w.r);
            if w.r == 1.0 {
                o.elastic = Some(exact(&name, fig, c, 0.0).note(&format!(
                    "<v_i v_(i+1)>/<v²> over the recorded rods, error over {FRAME_GROUPS} groups of consecutive frames; elastic rods have independent Maxwellian velocities"
                )));
            } else {
                o.inelastic.push(exceeds(
                    &name,
                    fig,
                    c,
                    0.0,
                    "paper §IV.C: inelastic collisions align neighbours' velocities",
                ));
            }
        }
        o
    }
}

impl Checked for SpaceTimeOutcome {
    fn checks(&self) -> Vec<Check> {
        self.elastic
            .iter()
            .chain(&self.inelastic)
            .cloned()
            .collect()
    }
}
