//! Fig. 12: 1/S(k) against (k sigma)^2 with the Ornstein–Zernike lines over
//! their fitted windows; a second panel zooms on the small-k windows.

use super::caption::{conclusion, number};
use super::style::{r_label, RestitutionStyle, REFERENCE};
use super::Draw;
use crate::reproduce::checks::fig12_ornstein_zernike::{OrnsteinZernike, OrnsteinZernikeOutcome};
use rodgas::theory;
use rodgas_plot::{Axis, FigureSpec, Legend, Panel, Scale, Series, SeriesKind};

/// Display range of (k sigma)^2: k sigma <= 1/2, the OZ windows' limit.
const X_MAX: f64 = 0.25;
/// Bins of (k sigma)^2 the modes are averaged in for display.
const DISPLAY_BINS: usize = 50;

/// 1/S with its error, averaged in equal bins of (k sigma)^2 up to `x_max`
/// (bins = 0: every mode).
fn inverse_binned(
    k: &[f64],
    s: &[f64],
    e: &[f64],
    sigma: f64,
    x_max: f64,
    bins: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    let rows: Vec<(f64, f64, f64)> = (0..k.len())
        .map(|i| ((k[i] * sigma).powi(2), 1.0 / s[i], e[i] / (s[i] * s[i])))
        .filter(|r| r.0 <= x_max && r.1.is_finite() && r.2.is_finite())
        .collect();
    if bins == 0 {
        for r in rows {
            out.0.push(r.0);
            out.1.push(r.1);
            out.2.push(r.2);
        }
        return out;
    }
    let w = x_max / bins as f64;
    for b in 0..bins {
        let inside: Vec<&(f64, f64, f64)> = rows
            .iter()
            .filter(|r| r.0 >= b as f64 * w && r.0 < (b + 1) as f64 * w)
            .collect();
        if inside.is_empty() {
            continue;
        }
        let m = inside.len() as f64;
        out.0.push(inside.iter().map(|r| r.0).sum::<f64>() / m);
        out.1.push(inside.iter().map(|r| r.1).sum::<f64>() / m);
        out.2
            .push(inside.iter().map(|r| r.2 * r.2).sum::<f64>().sqrt() / m);
    }
    out
}

impl Draw for OrnsteinZernike {
    const NAME: &'static str = "fig12_ornstein_zernike";

    fn draw(&self, o: &OrnsteinZernikeOutcome) -> FigureSpec {
        let axes = || {
            (
                Axis::linear("squared wave number", "(kσ)^{2}", ""),
                Axis::linear("inverse structure factor", "1/S(k)", ""),
            )
        };
        let (x, y) = axes();
        let mut main = Panel::new(x, y).legend(Legend::LowerRight);
        let (x, y) = axes();
        let inset_max = o
            .fits
            .iter()
            .filter(|f| f.0 != 1.0)
            .map(|f| 1.3 * (f.4 * self.curves[0].params.sigma).powi(2))
            .fold(0.0, f64::max)
            .max(1e-3);
        let mut inset = Panel::new(x.range(0.0, inset_max), y).legend(Legend::Hidden);
        for c in &self.curves {
            let sigma = c.params.sigma;
            let (xb, yb, eb) = inverse_binned(&c.k, &c.s, &c.stderr, sigma, X_MAX, DISPLAY_BINS);
            main = main.series(
                Series::points(&format!("simulation, {}", r_label(c.r)), xb, yb, Some(eb))
                    .restitution_style(c.r),
            );
            let (xi, yi, ei) = inverse_binned(&c.k, &c.s, &c.stderr, sigma, inset_max, 0);
            inset = inset.series(
                Series::points(&format!("modes, {}", r_label(c.r)), xi, yi, Some(ei))
                    .restitution_style(c.r)
                    .marker_size(3.0),
            );
            if let Ok(f) = &c.fit {
                let line = |label: &str| {
                    let (a, b) = (f.line.intercept, f.line.slope / (sigma * sigma));
                    let (x0, x1) = ((f.k_min * sigma).powi(2), (f.k_max * sigma).powi(2));
                    Series::line(label, vec![0.0, x0, x1], vec![a, a + b * x0, a + b * x1])
                        .restitution_style(c.r)
                };
                main = main.series(line(&format!("OZ fit, {}", r_label(c.r))));
                inset = inset.series(line(&format!("OZ fit, {} ", r_label(c.r))));
            }
        }
        if let Some(c) = self.curves.iter().find(|c| c.r == 1.0) {
            let (rho, sigma) = (c.params.density(), c.params.sigma);
            main = main.series(
                Series::function(
                    "Percus (elastic), Eq. (sk\\_elastic)",
                    SeriesKind::Dashed,
                    0.0,
                    X_MAX,
                    200,
                    Scale::Linear,
                    |x| 1.0 / theory::percus_structure_factor(x.sqrt() / sigma, rho, sigma),
                )
                .color(REFERENCE),
            );
        }
        let fits: Vec<String> = o
            .fits
            .iter()
            .map(|(r, s0, c2, k0, k1)| {
                let sigma = self.curves[0].params.sigma;
                format!(
                    "r = {r}: S(0) = {} ± {}, c₂ = {} ± {} σ² ({:.3} ≤ kσ ≤ {:.3})",
                    number(s0.mean),
                    number(s0.stderr),
                    number(c2.mean / (sigma * sigma)),
                    number(c2.stderr / (sigma * sigma)),
                    k0 * sigma,
                    k1 * sigma
                )
            })
            .collect();
        let caption = format!(
            "Paper (§IV.E): at small k, S(k) ≈ 1/(S(0)⁻¹ + c₂k²) (Ornstein–Zernike), with c₂ < 0 for hard rods and c₂ > 0 for the inelastic gas (the small-k peak). \
             Fits of 1/S against k² weighted by the S(k) errors, over the widest window from the slow-mode limit of Fig. 9 where χ² passes at 1% (windows grow by 25% up to kσ = 1/2; errors scaled by √(χ²/dof) when above 1): {}. {}. {}. \
             Right: the small-k windows, every mode.",
            fits.join("; "),
            conclusion(
                &o.sign,
                "The signs of c₂ are the paper's",
                "The paper's signs of c₂",
            ),
            conclusion(
                &o.percus,
                "The elastic fit agrees with the same fit to Percus' S(k) (exact checks)",
                "Agreement of the elastic fit with Percus",
            ),
        );
        FigureSpec::new(Self::NAME, "Ornstein–Zernike form of S(k)", main)
            .caption(&caption)
            .size(1400, 750)
            .side_by_side(inset)
    }
}
