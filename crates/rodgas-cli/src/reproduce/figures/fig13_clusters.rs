//! Fig. 13: fraction of clusters with s rods, log scale, with the elastic
//! geometric law.

use super::caption::{conclusion, number};
use super::style::{fit_log_y, r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig13_clusters::{Clusters, ClustersOutcome};
use rodgas::theory::clusters::cluster_size_pdf_limit;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Series};

impl Draw for Clusters {
    const NAME: &'static str = "fig13_clusters";

    fn draw(&self, o: &ClustersOutcome) -> FigureSpec {
        let mut panel = Panel::new(
            Axis::linear("cluster size", "s", "rods"),
            Axis::log("fraction of clusters", "P(s)", ""),
        )
        .legend(Legend::UpperRight);
        let mut sizes = Vec::new();
        for c in &self.curves {
            panel = panel.series(
                Series::points(
                    &format!("simulation, {}", r_label(c.r)),
                    c.size.clone(),
                    c.fraction.clone(),
                    Some(c.stderr.clone()),
                )
                .restitution_style(c.r),
            );
            sizes.push(format!(
                "{} ± {} (largest {:.1}; r = {})",
                number(c.mean_size.mean),
                number(c.mean_size.stderr),
                c.largest.mean,
                c.r
            ));
        }
        let mut lambda = f64::NAN;
        if let Some(c) = self.curves.iter().find(|c| c.r == 1.0) {
            lambda = c.params.mean_free_path();
            let s_max = c.size.len().max(2);
            let s: Vec<f64> = (1..=s_max).map(|s| s as f64).collect();
            let p: Vec<f64> = (1..=s_max)
                .map(|s| cluster_size_pdf_limit(s, self.threshold, lambda))
                .collect();
            panel = panel.series(
                Series::line("elastic law (1 − p) p^{s−1}, p = 1 − e^{−c/λ}", s, p)
                    .color(REFERENCE),
            );
        }
        let caption = format!(
            "Clusters: neighbours are joined when their gap x_i − x_{{i−1}} − σ is below c = {:.3} ({:.2} λ), a cluster is a maximal run of joined rods. \
             For elastic rods the gaps are independent exponentials (Tonks), so the cluster sizes are geometric. Inelastic collisions bring neighbours together (the excess of small gaps in Fig. 7): clusters grow as r falls. \
             Mean cluster size (rods per cluster): {}. {}. {}.",
            self.threshold,
            self.threshold / lambda,
            sizes.join(", "),
            conclusion(
                &o.elastic,
                "The elastic clusters follow the exact ring forms (exact checks)",
                "Agreement of the elastic clusters with the exact forms",
            ),
            conclusion(
                &o.grows,
                "The mean cluster size grows as r falls",
                "Clusters growing with inelasticity",
            ),
        );
        FigureSpec::new(Self::NAME, "Cluster sizes", fit_log_y(panel)).caption(&caption)
    }
}
