//! Renders figures shaped like the paper's ten, from synthetic data, plus the
//! report: `cargo run --release -p rodgas-plot --example demo -- OUT_DIR`.
//!
//! The data are made up (closed forms plus seeded noise); only the shapes of
//! the figures matter here.

use std::f64::consts::PI;
use std::path::PathBuf;

use rodgas_plot::{
    write_checks_json, write_figure, write_index_html, Axis, Check, CheckKind, FigureSpec, Legend,
    Marker, Panel, ReportMeta, Scale, Series, SeriesKind,
};

/// Seeded noise (splitmix64 + Box–Muller), so the demo is reproducible.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}

const SIGMA: f64 = 0.2;
const GAMMA: f64 = 0.2;
const RS: [f64; 3] = [1.0, 0.8, 0.6];
const MARKERS: [Marker; 3] = [Marker::Circle, Marker::Square, Marker::TriangleUp];

/// Eq. (Tg) of the paper, solved by bisection (T_b = m = 1).
fn tg(rho: f64, r: f64) -> f64 {
    let a = (1.0 - r * r) / (2.0 * GAMMA) * rho / (1.0 - rho * SIGMA);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..100 {
        let t = 0.5 * (lo + hi);
        if t * (1.0 + a * t.sqrt()) > 1.0 {
            hi = t;
        } else {
            lo = t;
        }
    }
    0.5 * (lo + hi)
}

fn pressure(rho: f64, r: f64) -> f64 {
    tg(rho, r) * rho / (1.0 - rho * SIGMA)
}

fn chi(rho: f64, r: f64) -> f64 {
    let h = 1e-5 * rho;
    let dp = (pressure(rho + h, r) - pressure(rho - h, r)) / (2.0 * h);
    1.0 / (rho * dp)
}

fn label_r(r: f64) -> String {
    format!("r = {r:.1}")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "target/rodgas-plot-demo".into()),
    );
    std::fs::create_dir_all(&out)?;
    let mut noise = Noise(20_240_601);
    let mut figs = Vec::new();
    let mut checks = Vec::new();
    let dens: Vec<f64> = (1..=16).map(|i| 0.05 * i as f64).collect(); // rho sigma
    let dens = [&[0.02][..], &dens[..]].concat();

    // Fig 1: T_g vs rho sigma
    let mut p1 = Panel::new(
        Axis::linear("density", "ρσ", ""),
        Axis::linear("granular temperature", "T_g", "T_b"),
    );
    for (i, &r) in [0.8, 0.6].iter().enumerate() {
        let x: Vec<f64> = dens.clone();
        let y: Vec<f64> = x
            .iter()
            .map(|&d| tg(d / SIGMA, r) * (1.0 + 0.03 * d + 0.006 * noise.gauss()))
            .collect();
        let e: Vec<f64> = x.iter().map(|_| 0.006 + 0.004 * noise.uniform()).collect();
        p1 = p1
            .series(
                Series::points(&format!("simulation, r = {r}"), x, y, Some(e))
                    .color(i)
                    .marker(MARKERS[i + 1]),
            )
            .series(
                Series::function(
                    &format!("Eq. (Tg), r = {r}"),
                    SeriesKind::Line,
                    0.005,
                    0.82,
                    200,
                    Scale::Linear,
                    |d| tg(d / SIGMA, r),
                )
                .color(i),
            );
    }
    p1.y.range = Some([0.0, 1.05]);
    figs.push(
        FigureSpec::new("fig01_temperature", "Fig. 1  Granular temperature vs density", p1)
            .caption("Paper: T_g falls with density and with inelasticity; Eq. (Tg) agrees fairly well.\n\nMeasured (synthetic demo data): T_g from L = 40, N varied, σ = γ = 0.2, T_b = 1."),
    );
    checks.push(
        Check::new(
            "T_g, r = 1, ρσ = 0.4 (equals T_b)",
            "fig01_temperature",
            CheckKind::Exact,
            1.004,
            0.003,
            1.0,
            4.0,
        )
        .note("elastic rods with a bath are in equilibrium"),
    );
    checks.push(
        Check::new(
            "T_g, r = 0.6, ρσ = 0.4 vs Eq. (Tg)",
            "fig01_temperature",
            CheckKind::Approximate,
            0.262,
            0.004,
            tg(2.0, 0.6),
            4.0,
        )
        .note("mean-field: agrees 'fairly well'"),
    );

    // Fig 2: P vs rho sigma
    let mut p2 = Panel::new(
        Axis::linear("density", "ρσ", ""),
        Axis::linear("pressure", "P", "T_b/σ"),
    );
    for (i, &r) in [0.8, 0.6].iter().enumerate() {
        let x = dens.clone();
        let y: Vec<f64> = x
            .iter()
            .map(|&d| SIGMA * pressure(d / SIGMA, r) * (1.0 + 0.01 * noise.gauss()))
            .collect();
        let e: Vec<f64> = y.iter().map(|v| 0.01 * v + 0.002).collect();
        p2 = p2
            .series(
                Series::points(&format!("simulation, r = {r}"), x, y, Some(e))
                    .color(i)
                    .marker(MARKERS[i + 1]),
            )
            .series(
                Series::function(
                    &format!("Eq. (pressure), r = {r}"),
                    SeriesKind::Line,
                    0.0,
                    0.82,
                    200,
                    Scale::Linear,
                    |d| SIGMA * pressure(d / SIGMA, r),
                )
                .color(i),
            );
    }
    p2 = p2.series(
        Series::function(
            "elastic (Tonks)",
            SeriesKind::Dashed,
            0.0,
            0.82,
            200,
            Scale::Linear,
            |d| SIGMA * pressure(d / SIGMA, 1.0),
        )
        .color(6),
    );
    p2.y.range = Some([0.0, 6.0]);
    figs.push(
        FigureSpec::new("fig02_pressure", "Fig. 2  Equation of state", p2)
            .caption("Paper: P grows slower with density than the elastic (Tonks) pressure."),
    );

    // Fig 3: chi_T with inset ratio
    let x3: Vec<f64> = dens.clone();
    let y3: Vec<f64> = x3
        .iter()
        .map(|&d| chi(d / SIGMA, 0.6) * SIGMA * (1.0 + 0.05 * noise.gauss()))
        .collect();
    let e3: Vec<f64> = y3.iter().map(|v| 0.06 * v).collect();
    let main3 = Panel::new(
        Axis::linear("density", "ρσ", ""),
        Axis::log("compressibility", "χ_T", "σ/T_b"),
    )
    .series(
        Series::points(
            "simulation, r = 0.6",
            x3.clone(),
            y3.clone(),
            Some(e3.clone()),
        )
        .color(1)
        .marker(Marker::TriangleUp),
    )
    .series(
        Series::function(
            "theory, r = 0.6",
            SeriesKind::Line,
            0.01,
            0.82,
            200,
            Scale::Linear,
            |d| chi(d / SIGMA, 0.6) * SIGMA,
        )
        .color(1),
    )
    .series(
        Series::function(
            "elastic, r = 1",
            SeriesKind::Dashed,
            0.01,
            0.82,
            200,
            Scale::Linear,
            |d| chi(d / SIGMA, 1.0) * SIGMA,
        )
        .color(6),
    )
    .legend(Legend::LowerLeft);
    let mut main3 = main3;
    main3.y.range = Some([1e-3, 1e2]);
    let ratio_y: Vec<f64> = x3
        .iter()
        .zip(&y3)
        .map(|(&d, &y)| y / (chi(d / SIGMA, 1.0) * SIGMA))
        .collect();
    let ratio_e: Vec<f64> = x3
        .iter()
        .zip(&e3)
        .map(|(&d, &e)| e / (chi(d / SIGMA, 1.0) * SIGMA))
        .collect();
    let inset = Panel::new(
        Axis::linear("", "ρσ", ""),
        Axis::linear("", "χ_T/χ_T^{el}", ""),
    )
    .series(
        Series::points("sim", x3.clone(), ratio_y.clone(), Some(ratio_e.clone()))
            .color(1)
            .marker(Marker::TriangleUp),
    )
    .series(
        Series::function(
            "theory",
            SeriesKind::Line,
            0.01,
            0.82,
            100,
            Scale::Linear,
            |d| chi(d / SIGMA, 0.6) / chi(d / SIGMA, 1.0),
        )
        .color(1),
    )
    .legend(Legend::Hidden);
    figs.push(
        FigureSpec::new(
            "fig03_compressibility",
            "Fig. 3  Isothermal compressibility, r = 0.6",
            main3.clone(),
        )
        .inset_auto(inset.clone(), 0.46, 0.44)
        .caption(
            "Paper: χ_T of the inelastic gas is larger than the elastic one; inset: their ratio.",
        ),
    );
    figs.push(
        FigureSpec::new(
            "fig03b_compressibility_panels",
            "Fig. 3 (two panels)",
            main3.title("(a)"),
        )
        .side_by_side(inset.title("(b) inelastic / elastic").legend(Legend::Auto))
        .size(1500, 650)
        .caption("The same data as two panels side by side."),
    );

    // Fig 4: P(v) on log-y with Gaussians
    let mut p4 = Panel::new(
        Axis::linear("velocity", "v", "(T_b/m)^{1/2}"),
        Axis::log("probability density", "P(v)", ""),
    )
    .legend(Legend::UpperRight);
    for (i, &r) in RS.iter().enumerate() {
        let t = tg(1.0, r);
        let kurt_extra = (1.0 - r) * 0.8;
        let xs: Vec<f64> = (-40..=40).map(|j| 0.125 * j as f64).collect();
        let mut ys = Vec::new();
        let mut es = Vec::new();
        for &v in &xs {
            let g = (-v * v / (2.0 * t)).exp() / (2.0 * PI * t).sqrt();
            let tail = g * (1.0 + kurt_extra * (v * v / t / 6.0).powi(2) / (1.0 + 0.1 * v * v / t))
                / (1.0 + kurt_extra * 0.2);
            let count = tail * 2e5 * 0.125;
            let noisy = (count + count.sqrt() * noise.gauss()).max(0.0).round();
            ys.push(noisy / (2e5 * 0.125));
            es.push(count.max(1.0).sqrt() / (2e5 * 0.125));
        }
        p4 = p4
            .series(
                Series::points(&label_r(r), xs, ys, Some(es))
                    .color(i)
                    .marker(MARKERS[i])
                    .marker_size(4.5),
            )
            .series(
                Series::function(
                    &format!("Gaussian, T_g = {t:.3}"),
                    SeriesKind::Dashed,
                    -5.0,
                    5.0,
                    300,
                    Scale::Linear,
                    move |v| (-v * v / (2.0 * t)).exp() / (2.0 * PI * t).sqrt(),
                )
                .color(i),
            );
    }
    p4.y.range = Some([1e-5, 3.0]);
    figs.push(
        FigureSpec::new("fig04_velocity_pdf", "Fig. 4  Velocity distribution", p4)
            .caption("Paper: for r = 0.6 the tails are overpopulated with respect to the Gaussian (kurtosis ≈ 3.3)."),
    );

    // Fig 5: energy fluctuation vs N, log-log, with 2/N
    let ns = [10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0];
    let mut p5 = Panel::new(
        Axis::log("number of rods", "N", ""),
        Axis::log("energy fluctuation", "(⟨E^2⟩ − ⟨E⟩^2)/⟨E⟩^2", ""),
    );
    for (i, &r) in RS.iter().enumerate() {
        let c = 2.0 + 4.0 * (1.0 - r);
        let y: Vec<f64> = ns
            .iter()
            .map(|n| c / n * (1.0 + 0.03 * noise.gauss()))
            .collect();
        let e: Vec<f64> = y.iter().map(|v| 0.04 * v).collect();
        p5 = p5.series(
            Series::points(&label_r(r), ns.to_vec(), y, Some(e))
                .color(i)
                .marker(MARKERS[i]),
        );
    }
    p5 = p5.series(
        Series::function(
            "2/N (elastic)",
            SeriesKind::Dashed,
            8.0,
            1200.0,
            50,
            Scale::Log,
            |n| 2.0 / n,
        )
        .color(6),
    );
    figs.push(FigureSpec::new("fig05_energy_fluctuation", "Fig. 5  Energy fluctuations", p5).caption("Paper: the relative energy fluctuation scales as 1/N, with coefficient 2 for r = 1 and above 2 for r < 1."));

    // Fig 6: S_v(k) log-log with k^{-1/2} guide
    let mut p6 = Panel::new(
        Axis::log("wave number (over labels)", "k", ""),
        Axis::log("velocity structure function", "S_v(k)", "T_b/m"),
    );
    let ks: Vec<f64> = (1..=500).map(|n| 2.0 * PI * n as f64 / 1000.0).collect();
    for (i, &r) in RS.iter().enumerate() {
        let t = tg(1.0, r);
        let y: Vec<f64> = ks
            .iter()
            .map(|&k| {
                t * (1.0 + 2.0 * (1.0 - r) * (0.05 / k).sqrt()) * (1.0 + 0.08 * noise.gauss())
            })
            .collect();
        p6 = p6.series(
            Series::line_markers(&label_r(r), ks.clone(), y, None)
                .color(i)
                .marker(MARKERS[i])
                .marker_size(3.0),
        );
    }
    p6 = p6.series(
        Series::function(
            "∝ k^{−1/2}",
            SeriesKind::Guide,
            0.006,
            0.1,
            20,
            Scale::Log,
            |k| 0.09 / k.sqrt(),
        )
        .color(6),
    );
    figs.push(
        FigureSpec::new(
            "fig06_velocity_structure",
            "Fig. 6  Velocity structure function",
            p6,
        )
        .caption("Paper: S_v(k) is flat for r = 1 and rises at small k for r < 1."),
    );

    // Fig 7: spacing pdf, log-y, exponential
    let lambda = (1.0 - SIGMA) / 1.0;
    let mut p7 = Panel::new(
        Axis::linear("spacing", "δx", "σ"),
        Axis::log("probability density", "P(δx)", "1/σ"),
    );
    for (i, &r) in RS.iter().enumerate() {
        let xs: Vec<f64> = (0..60).map(|j| SIGMA + 0.1 * j as f64 + 0.05).collect();
        let ys: Vec<f64> = xs
            .iter()
            .map(|&x| {
                let g = x - SIGMA;
                let base = (-g / lambda).exp() / lambda;
                let a = 1.0 - r;
                base * (1.0 + 1.5 * a * (-g / 0.1).exp() + 0.3 * a * g * g / 4.0) / (1.0 + 0.3 * a)
                    * (1.0 + 0.05 * noise.gauss())
            })
            .map(|v| if v < 2e-5 { 0.0 } else { v })
            .collect();
        p7 = p7.series(
            Series::points(
                &label_r(r),
                xs.iter().map(|x| x / SIGMA).collect(),
                ys.iter().map(|y| y * SIGMA).collect(),
                None,
            )
            .color(i)
            .marker(MARKERS[i])
            .marker_size(4.5),
        );
    }
    p7 = p7.series(
        Series::function(
            "exp[−(δx − σ)/λ]/λ",
            SeriesKind::Line,
            1.0,
            31.0,
            100,
            Scale::Linear,
            |x| SIGMA * (-(x * SIGMA - SIGMA) / lambda).exp() / lambda,
        )
        .color(6),
    );
    figs.push(
        FigureSpec::new(
            "fig07_spacing_pdf",
            "Fig. 7  Nearest-neighbour spacings",
            p7,
        )
        .caption(
            "Paper: the inelastic gas has more small and more large gaps than the exponential law.",
        ),
    );

    // Fig 8: collision-time pdf
    let mut p8 = Panel::new(
        Axis::linear("time between collisions", "t", "τ_c"),
        Axis::log("probability density", "P(t)", "1/τ_c"),
    );
    for (i, &r) in RS.iter().enumerate() {
        let xs: Vec<f64> = (0..40).map(|j| 0.2 * j as f64 + 0.1).collect();
        let ys: Vec<f64> = xs
            .iter()
            .map(|&t| {
                (-t).exp() * (1.0 + 0.1 * (1.0 - r) * (1.0 - t)) * (1.0 + 0.04 * noise.gauss())
            })
            .collect();
        p8 = p8.series(
            Series::points(&label_r(r), xs, ys, None)
                .color(i)
                .marker(MARKERS[i])
                .marker_size(4.5),
        );
    }
    p8 = p8.series(
        Series::function(
            "exp(−t/τ_c)/τ_c",
            SeriesKind::Dashed,
            0.0,
            8.0,
            50,
            Scale::Linear,
            |t| (-t).exp(),
        )
        .color(6),
    );
    figs.push(
        FigureSpec::new(
            "fig08_collision_time_pdf",
            "Fig. 8  Times between collisions",
            p8,
        )
        .caption("Paper: the collision-time distribution stays close to exponential."),
    );

    // Fig 9: S(k) with Percus
    let percus = |k: f64| {
        let rho = 1.0;
        let b = 1.0 / (1.0 - rho * SIGMA);
        let ks = k * SIGMA;
        1.0 / (1.0
            + 2.0 * b * rho * SIGMA * ks.sin() / ks
            + (b * rho * SIGMA).powi(2) * ((ks / 2.0).sin() / (ks / 2.0)).powi(2))
    };
    let mut p9 = Panel::new(
        Axis::log("wave number", "k", "1/σ"),
        Axis::log("structure factor", "S(k)", ""),
    );
    let kk: Vec<f64> = (1..=400)
        .map(|n| 2.0 * PI * n as f64 / 1000.0 * 1.5f64.powf(n as f64 / 40.0))
        .collect();
    for (i, &r) in RS.iter().enumerate() {
        let y: Vec<f64> = kk
            .iter()
            .map(|&k| {
                percus(k)
                    * (1.0 + 6.0 * (1.0 - r) / (1.0 + (k / 0.05).powi(2)))
                    * (1.0 + 0.1 * noise.gauss())
            })
            .collect();
        p9 = p9.series(
            Series::line_markers(&label_r(r), kk.clone(), y, None)
                .color(i)
                .marker(MARKERS[i])
                .marker_size(3.0),
        );
    }
    p9 = p9.series(
        Series::function(
            "Percus (elastic)",
            SeriesKind::Dashed,
            0.005,
            15.0,
            300,
            Scale::Log,
            percus,
        )
        .color(6),
    );
    figs.push(FigureSpec::new("fig09_structure_factor", "Fig. 9  Static structure factor", p9).caption("Paper: S(k) has a small-k peak that grows as r falls; the elastic S(k) follows the Percus formula."));

    // Fig 10: MSD log-log with guides
    let d0 = 1.0 / GAMMA;
    let free = |t: f64| 2.0 * d0 * (t - (1.0 - (-GAMMA * t).exp()) / GAMMA);
    let ts: Vec<f64> = (0..60).map(|j| 0.01 * 1.25f64.powi(j)).collect();
    let lam = (1.0 - SIGMA) / 1.0;
    let harris = move |t: f64| 2.0 * lam * (d0 * t / PI).sqrt();
    let mut p10 = Panel::new(
        Axis::log("time", "t", "1/γ"),
        Axis::log("mean-square displacement", "R(t)", "σ^{2}"),
    );
    p10 = p10
        .series(
            Series::line_markers(
                "free rods",
                ts.clone(),
                ts.iter().map(|&t| free(t)).collect(),
                None,
            )
            .color(6)
            .marker(Marker::Diamond),
        )
        .series(
            Series::line_markers(
                "elastic, r = 1",
                ts.clone(),
                ts.iter()
                    .map(|&t| 1.0 / (1.0 / (t * t) + 1.0 / harris(t)))
                    .collect(),
                None,
            )
            .color(0),
        )
        .series(
            Series::line_markers(
                "r = 0.6",
                ts.clone(),
                ts.iter()
                    .map(|&t| 1.0 / (1.0 / (0.5 * t * t) + 1.0 / (1.8 * harris(t))))
                    .collect(),
                None,
            )
            .color(2)
            .marker(Marker::TriangleUp),
        )
        .series(
            Series::function(
                "ballistic t^{2}",
                SeriesKind::Guide,
                0.01,
                2.0,
                20,
                Scale::Log,
                |t| t * t,
            )
            .color(1),
        )
        .series(
            Series::function(
                "2D_0t",
                SeriesKind::Guide,
                1.0,
                3000.0,
                20,
                Scale::Log,
                move |t| 2.0 * d0 * t,
            )
            .color(4),
        )
        .series(
            Series::function(
                "Harris 2λ(D_0t/π)^{1/2}",
                SeriesKind::Guide,
                1.0,
                3000.0,
                20,
                Scale::Log,
                harris,
            )
            .color(3),
        )
        .legend(Legend::UpperLeft);
    figs.push(FigureSpec::new("fig10_msd", "Fig. 10  Self-diffusion", p10).caption("Paper: R(t) is ballistic, then grows as t^{1/2} (single file), larger for r = 0.6 than elastic."));

    // a log axis full of zeros and negatives
    let bad = Panel::new(Axis::log("x", "x", ""), Axis::log("y", "y", "")).series(Series::points(
        "zeros and negatives",
        vec![0.0, -1.0, 1.0, 2.0, 3.0],
        vec![1.0, 2.0, 0.0, -5.0, 4.0],
        Some(vec![0.5, 0.5, 1.0, 1.0, 6.0]),
    ));
    figs.push(
        FigureSpec::new("zz_log_with_zeros", "Log axes with zeros", bad).caption(
            "Only (3, 4) is drawable; its error bar reaches below 0 and is clipped at the frame.",
        ),
    );

    let mut rendered = Vec::new();
    for f in &figs {
        rendered.push(write_figure(f, &out)?);
    }
    write_checks_json(&out.join("checks.json"), &checks)?;
    let meta = ReportMeta {
        title: "rodgas-plot demo (synthetic data)".into(),
        description: "Figures shaped like those of Cecconi et al., drawn from made-up data.".into(),
        generator: format!("rodgas-plot {}", env!("CARGO_PKG_VERSION")),
        created: String::new(),
        wall_time_seconds: Some(0.0),
        parameters: vec![("σ, γ, T_b".into(), "0.2, 0.2, 1".into())],
    };
    let index = write_index_html(&out, &rendered, &checks, &meta)?;
    println!("wrote {} figures and {}", rendered.len(), index.display());
    Ok(())
}
