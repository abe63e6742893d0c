//! Fig. 13: clusters of the large system (rods joined by gaps below a
//! fraction of lambda, `observers.cluster_threshold`): the distribution of
//! cluster sizes for r = 1, 0.8, 0.6 against the elastic law, and the mean
//! cluster size growing with inelasticity (the clustering of the paper's
//! §IV.D–E, read through cluster sizes as its predecessors did).

use super::{exact, exceeds, ratio, Check, Checked, FigureChecks};
use crate::reproduce::data::Data;
use crate::reproduce::{paper, plan};
use anyhow::Result;
use rodgas::results::{Observable, TableKind};
use rodgas::theory::clusters;
use rodgas::{Estimate, Params};

/// Cluster statistics of one restitution.
pub struct ClusterCurve {
    pub r: f64,
    pub params: Params,
    /// Cluster sizes and the fraction of clusters of each size.
    pub size: Vec<f64>,
    pub fraction: Vec<f64>,
    pub stderr: Vec<f64>,
    pub mean_size: Estimate,
    pub joined: Estimate,
    pub largest: Estimate,
}

pub struct Clusters {
    pub curves: Vec<ClusterCurve>,
    /// The gap threshold c \[length\].
    pub threshold: f64,
}

pub struct ClustersOutcome {
    /// Elastic joined fraction and mean cluster size against the ring forms (exact).
    pub elastic: Vec<Check>,
    /// The mean cluster size grows as r falls.
    pub grows: Vec<Check>,
}

impl FigureChecks for Clusters {
    type Outcome = ClustersOutcome;
    const FIGURE: &'static str = "fig13";

    fn measure(d: &Data) -> Result<Self> {
        let mut threshold = f64::NAN;
        let curves = paper::RESTITUTIONS
            .iter()
            .map(|&r| {
                let name = plan::large_name(Some(r));
                let [size, fraction, stderr] =
                    d.columns(&name, TableKind::Clusters, ["size", "fraction", "stderr"])?;
                let params = d.params(&name)?;
                threshold = d
                    .observers(&name)?
                    .options::<rodgas::observe::clusters::ClustersOptions>()
                    .cluster_threshold
                    * params.mean_free_path();
                Ok(ClusterCurve {
                    r,
                    params,
                    size,
                    fraction,
                    stderr,
                    mean_size: d.obs(&name, Observable::MeanClusterSize)?,
                    joined: d.obs(&name, Observable::JoinedFraction)?,
                    largest: d.obs(&name, Observable::LargestClusterSize)?,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { curves, threshold })
    }

    fn check(&self) -> ClustersOutcome {
        let fig = Self::FIGURE;
        let mut o = ClustersOutcome {
            elastic: Vec::new(),
            grows: Vec::new(),
        };
        for c in self.curves.iter().filter(|c| c.r == 1.0) {
            let (n, free) = (c.params.n, c.params.free_length());
            o.elastic.push(
                exact(
                    "joined fraction (gap < c), r = 1",
                    fig,
                    c.joined,
                    clusters::joined_fraction_ring(self.threshold, n, free),
                )
                .note("exact ring form 1 - (1 - c/F)^{N-1} (gaps a uniform partition of F)"),
            );
            o.elastic.push(
                exact(
                    "mean cluster size, r = 1",
                    fig,
                    c.mean_size,
                    clusters::mean_cluster_size_ring(self.threshold, n, free),
                )
                .note("exact ring form (1 - c/F)^{-(N-1)} (→ e^{c/λ})"),
            );
        }
        for w in self.curves.windows(2) {
            o.grows.push(exceeds(
                &format!(
                    "mean cluster size grows as r falls: r = {} over r = {}",
                    w[1].r, w[0].r
                ),
                fig,
                ratio(w[1].mean_size, w[0].mean_size),
                1.0,
                "paper §IV.D: inelastic collisions bring neighbours together (clusters)",
            ));
        }
        o
    }
}

impl Checked for ClustersOutcome {
    fn checks(&self) -> Vec<Check> {
        self.elastic.iter().chain(&self.grows).cloned().collect()
    }
}
