//! Fig. 14: rods' positions against time, coloured by velocity, r = 1 and
//! r = 0.6 side by side.

use super::caption::{conclusion, number};
use super::style::r_label;
use super::Draw;
use crate::reproduce::checks::fig14_space_time::{SpaceTime, SpaceTimeOutcome, Window};
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Series};

/// Velocities are coloured over ±this many thermal speeds sqrt(T_g/m).
const COLOR_SPEEDS: f64 = 2.0;

fn panel(w: &Window, tag: &str) -> Panel {
    let speed = (w.temperature.mean / w.params.mass).sqrt();
    let mut p = Panel::new(
        Axis::linear("position", "x", "length"),
        Axis::linear("time", "t", "time"),
    )
    .legend(Legend::Hidden);
    p.title = format!("({tag}) {}", r_label(w.r));
    for (i, (x, v)) in w.x.iter().zip(&w.v).enumerate() {
        p = p.series(Series::path(
            &format!("rod {i}"),
            x.clone(),
            w.times.clone(),
            v.iter().map(|v| v / speed).collect(),
            [-COLOR_SPEEDS, COLOR_SPEEDS],
        ));
    }
    p
}

impl Draw for SpaceTime {
    const NAME: &'static str = "fig14_space_time";

    fn draw(&self, o: &SpaceTimeOutcome) -> FigureSpec {
        let mut panels = self
            .windows
            .iter()
            .zip(["a", "b"])
            .map(|(w, t)| panel(w, t));
        let main = panels
            .next()
            .unwrap_or_else(|| Panel::new(Axis::linear("", "x", ""), Axis::linear("", "t", "")));
        let rods = self.windows.first().map_or(0, |w| w.x.len());
        let span = self
            .windows
            .first()
            .and_then(|w| w.times.last())
            .copied()
            .unwrap_or(0.0);
        let (n, length) = self
            .windows
            .first()
            .map_or((0, 0.0), |w| (w.params.n, w.params.length));
        let caption = format!(
            "Space-time picture of the large system (N = {n}, L = {length}, σ = γ = 0.2, T_b = 1): the first {rods} rods (a stretch of the ring) over {span:.0} time units, each rod a line coloured by its velocity v/√(T_g/m) from blue (−{COLOR_SPEEDS}) through grey (0) to red (+{COLOR_SPEEDS}). \
             Elastic rods (a) move independently between collisions (velocities exchange at contact); in the inelastic gas (b) dense bunches of rods move together and open wider voids: the picture behind the larger contact value (Fig. 11), the larger clusters (Fig. 13) and the small-k peak of S(k) (Fig. 9). \
             Neighbour velocity correlation <v_i v_(i+1)>/<v²> in the window: {}. {}. {}. The window is the run's trajectory.csv (observers.trajectory_frames).",
            o.correlation
                .iter()
                .map(|(r, c)| format!("{} ± {} (r = {r})", number(c.mean), number(c.stderr)))
                .collect::<Vec<_>>()
                .join(", "),
            conclusion(
                &o.elastic,
                "Elastic neighbours' velocities are uncorrelated (exact check)",
                "Uncorrelated elastic velocities",
            ),
            conclusion(
                &o.inelastic,
                "Inelastic neighbours move with correlated velocities",
                "Correlated velocities of inelastic neighbours",
            ),
        );
        let spec = FigureSpec::new(Self::NAME, "Space-time picture", main)
            .size(1400, 800)
            .caption(&caption);
        match panels.next() {
            Some(second) => spec.side_by_side(second),
            None => spec,
        }
    }
}
