//! Least-squares fits of measured curves: a straight line (weighted or
//! not), the Ornstein–Zernike form of the structure factor at small k, and
//! a power law. Pure functions of tables of (x, y, standard error).
//!
//! Errors follow the usual weighted least squares (Bevington & Robinson,
//! "Data Reduction and Error Analysis", ch. 6): the parameter covariance is
//! the inverse of the normal matrix. The points are taken as independent;
//! when chi^2 per degree of freedom exceeds 1 the errors are multiplied by
//! sqrt(chi^2/dof) (the Birge ratio, as the Particle Data Group scales
//! inconsistent data), so a model that misses the data gets wider, not
//! falsely narrow, error bars. Unweighted fits estimate the point scatter
//! from the residuals.

use super::Estimate;
use thiserror::Error;

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// Fewer usable points than the fit needs (two parameters need three
    /// points to have an error).
    #[error("the fit window holds {got} usable points, needs at least {needed}")]
    TooFewPoints { needed: usize, got: usize },
    /// All abscissae equal (the slope is undetermined).
    #[error("the points of the fit window share one abscissa")]
    Degenerate,
}

/// A fitted line y = intercept + slope x, with the covariance of the two.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    pub intercept: f64,
    pub slope: f64,
    /// Variances and covariance of (intercept, slope), not yet scaled by
    /// the Birge ratio (in units of y^2, y^2/x^2, y^2/x).
    pub var_intercept: f64,
    pub var_slope: f64,
    pub covariance: f64,
    /// Sum of squared normalised residuals (weighted fits) or of squared
    /// residuals (unweighted fits).
    pub chi2: f64,
    /// Degrees of freedom: points - 2.
    pub dof: usize,
    /// Whether the errors come from given standard errors (true) or from
    /// the residual scatter (false).
    pub weighted: bool,
}

impl LineFit {
    /// Factor applied to the standard errors: max(1, sqrt(chi^2/dof)) for
    /// a weighted fit, sqrt(chi^2/dof) (the residual scatter) for an
    /// unweighted one.
    pub fn error_scale(&self) -> f64 {
        let r = (self.chi2 / self.dof as f64).sqrt();
        if self.weighted {
            r.max(1.0)
        } else {
            r
        }
    }

    /// Intercept with its (scaled) standard error.
    pub fn intercept(&self) -> Estimate {
        Estimate::new(
            self.intercept,
            self.var_intercept.sqrt() * self.error_scale(),
        )
    }

    /// Slope with its (scaled) standard error.
    pub fn slope(&self) -> Estimate {
        Estimate::new(self.slope, self.var_slope.sqrt() * self.error_scale())
    }

    /// The line at x with its (scaled) standard error.
    pub fn value_at(&self, x: f64) -> Estimate {
        let var = self.var_intercept + 2.0 * x * self.covariance + x * x * self.var_slope;
        Estimate::new(
            self.intercept + self.slope * x,
            var.max(0.0).sqrt() * self.error_scale(),
        )
    }

    /// chi^2 per degree of freedom.
    pub fn reduced_chi2(&self) -> f64 {
        self.chi2 / self.dof as f64
    }
}

/// Weighted least-squares line through (x_i, y_i) with standard errors
/// s_i > 0 (weights 1/s_i^2). Points with a non-finite value or a
/// non-positive or non-finite error are skipped.
pub fn weighted_line_fit(x: &[f64], y: &[f64], stderr: &[f64]) -> Result<LineFit, FitError> {
    assert!(x.len() == y.len() && y.len() == stderr.len());
    let pts: Vec<(f64, f64, f64)> = (0..x.len())
        .filter(|&i| {
            x[i].is_finite() && y[i].is_finite() && stderr[i].is_finite() && stderr[i] > 0.0
        })
        .map(|i| (x[i], y[i], 1.0 / (stderr[i] * stderr[i])))
        .collect();
    line_fit_points(&pts, true)
}

/// Unweighted least-squares line; the errors come from the residual
/// scatter (chi^2/dof taken as the variance of one point). Non-finite
/// points are skipped.
pub fn line_fit(x: &[f64], y: &[f64]) -> Result<LineFit, FitError> {
    assert_eq!(x.len(), y.len());
    let pts: Vec<(f64, f64, f64)> = (0..x.len())
        .filter(|&i| x[i].is_finite() && y[i].is_finite())
        .map(|i| (x[i], y[i], 1.0))
        .collect();
    line_fit_points(&pts, false)
}

/// Least squares on (x, y, weight) triples, x centred on its weighted mean
/// for accuracy.
fn line_fit_points(pts: &[(f64, f64, f64)], weighted: bool) -> Result<LineFit, FitError> {
    if pts.len() < 3 {
        return Err(FitError::TooFewPoints {
            needed: 3,
            got: pts.len(),
        });
    }
    let sw: f64 = pts.iter().map(|p| p.2).sum();
    let xm = pts.iter().map(|p| p.2 * p.0).sum::<f64>() / sw;
    let ym = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / sw;
    let sxx: f64 = pts.iter().map(|p| p.2 * (p.0 - xm).powi(2)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return Err(FitError::Degenerate);
    }
    let sxy: f64 = pts.iter().map(|p| p.2 * (p.0 - xm) * (p.1 - ym)).sum();
    let slope = sxy / sxx;
    let intercept = ym - slope * xm;
    let chi2 = pts
        .iter()
        .map(|p| p.2 * (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    // Centred: var(ym) = 1/sw, var(slope) = 1/sxx, independent.
    let var_slope = 1.0 / sxx;
    Ok(LineFit {
        intercept,
        slope,
        var_intercept: 1.0 / sw + xm * xm * var_slope,
        var_slope,
        covariance: -xm * var_slope,
        chi2,
        dof: pts.len() - 2,
        weighted,
    })
}

/// The Ornstein–Zernike form S(k) ≈ 1/(S(0)^{-1} + c2 k^2) fitted at small
/// k (paper §IV.E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrnsteinZernikeFit {
    /// S(0) = 1/intercept \[1\]; NaN when the intercept is not positive (no
    /// finite S(0) of this form).
    pub structure_factor_zero: Estimate,
    /// c2 [length^2]: negative for elastic hard rods, positive for the
    /// inelastic gas according to the paper.
    pub c2: Estimate,
    /// The fitted line 1/S = 1/S(0) + c2 k^2.
    pub line: LineFit,
    /// Points used, and the k window actually covered [1/length].
    pub points: usize,
    pub k_min: f64,
    pub k_max: f64,
    /// Whether chi^2 passes the one-sided 1% test ([`chi2_z`] <=
    /// [`OzWindow::CHI2_Z_MAX`]): the OZ form describes the window.
    pub acceptable: bool,
}

/// Ornstein–Zernike fit of a measured structure factor over an explicit
/// window: weighted least squares of 1/S against k^2 over the points with
/// k_min <= k <= k_max (k > 0), the error of 1/S being stderr/S^2 (first
/// order). S(0) = 1/a with error se(a)/a^2. Points with S <= 0 or without a
/// positive error are skipped.
pub fn ornstein_zernike_fit(
    k: &[f64],
    s: &[f64],
    stderr: &[f64],
    k_min: f64,
    k_max: f64,
) -> Result<OrnsteinZernikeFit, FitError> {
    assert!(k.len() == s.len() && s.len() == stderr.len());
    let idx: Vec<usize> = (0..k.len())
        .filter(|&i| k[i] > 0.0 && k[i] >= k_min && k[i] <= k_max && s[i] > 0.0 && stderr[i] > 0.0)
        .collect();
    let x: Vec<f64> = idx.iter().map(|&i| k[i] * k[i]).collect();
    let y: Vec<f64> = idx.iter().map(|&i| 1.0 / s[i]).collect();
    let e: Vec<f64> = idx.iter().map(|&i| stderr[i] / (s[i] * s[i])).collect();
    let line = weighted_line_fit(&x, &y, &e)?;
    let a = line.intercept();
    let structure_factor_zero = if a.mean > 0.0 {
        Estimate::new(1.0 / a.mean, a.stderr / (a.mean * a.mean))
    } else {
        Estimate::new(f64::NAN, f64::NAN)
    };
    let ks = idx.iter().map(|&i| k[i]);
    Ok(OrnsteinZernikeFit {
        structure_factor_zero,
        c2: line.slope(),
        line,
        points: idx.len(),
        k_min: ks.clone().fold(f64::INFINITY, f64::min),
        k_max: ks.fold(0.0, f64::max),
        acceptable: chi2_z(line.chi2, line.dof) <= OzWindow::CHI2_Z_MAX,
    })
}

/// How [`ornstein_zernike_fit_windowed`] chooses its k window. The OZ form
/// is the small-k expansion of 1/S, so the window is the widest one on
/// which it still describes the data: windows start at the first k >=
/// `k_min` (the caller's bound on modes too slow for their error bars: a
/// density mode relaxes in ~ S(k)/(D0 k^2), so in a run with blocks of
/// t_block the modes below sqrt(10 S(0)/(D0 t_block)) relax less than ten
/// times per block), hold `min_points` points at first and grow by the
/// factor `growth` while k <= `k_limit`; the widest of them whose chi^2
/// passes ([`chi2_z`] <= [`OzWindow::CHI2_Z_MAX`], a one-sided 1% level)
/// is kept (a window may fail by chance, 1% of the time, without ending
/// the search; where the form fails, every wider window fails too).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OzWindow {
    /// Smallest k used [1/length].
    pub k_min: f64,
    pub min_points: usize,
    pub growth: f64,
    /// Widest k considered [1/length].
    pub k_limit: f64,
}

impl OzWindow {
    /// One-sided 1% point of the standard normal: the chi^2 test level.
    pub const CHI2_Z_MAX: f64 = 2.326;

    /// The default rule for rods of length sigma (> 0) or, for point
    /// particles, mean spacing 1/rho, from `k_min`: start with 8 points,
    /// grow by 1.25, up to k sigma = 1/2 (where Percus' 1/S(k) of elastic
    /// rods departs from its k^2 expansion by about 1% at rho sigma = 0.2:
    /// the k^4 term over the k^2 term is
    /// (k sigma)^2 (a/60 + a^2/360)/(a/3 + a^2/12), a = rho sigma/(1 - rho sigma)).
    pub fn for_rods(sigma: f64, density: f64, k_min: f64) -> Self {
        let scale = if sigma > 0.0 { sigma } else { 1.0 / density };
        Self {
            k_min,
            min_points: 8,
            growth: 1.25,
            k_limit: 0.5 / scale,
        }
    }
}

/// The Wilson–Hilferty normal deviate of a chi^2 with `dof` degrees of
/// freedom (Wilson & Hilferty, PNAS 17, 684 (1931)):
/// z = ((chi^2/dof)^{1/3} - (1 - 2/(9 dof)))/sqrt(2/(9 dof)); its upper
/// tail is the chi^2 p-value within ~1e-3 for dof >= 5.
pub fn chi2_z(chi2: f64, dof: usize) -> f64 {
    let d = dof as f64;
    let v = 2.0 / (9.0 * d);
    ((chi2 / d).cbrt() - (1.0 - v)) / v.sqrt()
}

/// Ornstein–Zernike fit over the window chosen by `rule` (see
/// [`OzWindow`]); `k` ascending, as in the `structure_factor` table. When
/// no window passes the chi^2 test the narrowest is returned, with
/// `acceptable == false`.
pub fn ornstein_zernike_fit_windowed(
    k: &[f64],
    s: &[f64],
    stderr: &[f64],
    rule: OzWindow,
) -> Result<OrnsteinZernikeFit, FitError> {
    let first = k.iter().take_while(|&&kk| kk < rule.k_min).count();
    let usable = k.iter().take_while(|&&kk| kk <= rule.k_limit).count();
    let mut points = rule.min_points.max(3);
    if usable < first + points {
        return Err(FitError::TooFewPoints {
            needed: points,
            got: usable.saturating_sub(first),
        });
    }
    let window = |m: usize| ornstein_zernike_fit(k, s, stderr, k[first], k[first + m - 1]);
    let narrowest = window(points)?;
    let mut best = narrowest.acceptable.then_some(narrowest);
    loop {
        points = ((points as f64 * rule.growth).ceil() as usize).max(points + 1);
        if first + points > usable {
            return Ok(best.unwrap_or(narrowest));
        }
        let fit = window(points)?;
        if fit.acceptable {
            best = Some(fit);
        }
    }
}

/// A power law y ≈ A x^{-eta} fitted on log–log axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLawFit {
    /// The exponent eta (y falls as x^{-eta}) \[1\].
    pub exponent: Estimate,
    /// The amplitude A (y at x = 1, units of y).
    pub amplitude: Estimate,
    /// The fitted line ln y = ln A - eta ln x.
    pub line: LineFit,
    /// Points used and the x window actually covered (units of x).
    pub points: usize,
    pub x_min: f64,
    pub x_max: f64,
}

/// Power-law fit y ≈ A x^{-eta} over the points with x_min <= x <= x_max:
/// weighted least squares of ln y against ln x, the error of ln y being
/// stderr/y (first order). Points with y <= 0 or x <= 0 are skipped.
pub fn power_law_fit(
    x: &[f64],
    y: &[f64],
    stderr: &[f64],
    x_min: f64,
    x_max: f64,
) -> Result<PowerLawFit, FitError> {
    assert!(x.len() == y.len() && y.len() == stderr.len());
    let idx: Vec<usize> = (0..x.len())
        .filter(|&i| x[i] > 0.0 && x[i] >= x_min && x[i] <= x_max && y[i] > 0.0)
        .collect();
    let lx: Vec<f64> = idx.iter().map(|&i| x[i].ln()).collect();
    let ly: Vec<f64> = idx.iter().map(|&i| y[i].ln()).collect();
    let le: Vec<f64> = idx.iter().map(|&i| stderr[i] / y[i]).collect();
    let line = weighted_line_fit(&lx, &ly, &le)?;
    let slope = line.slope();
    let ln_a = line.intercept();
    let amplitude = ln_a.mean.exp();
    let xs = idx.iter().map(|&i| x[i]);
    Ok(PowerLawFit {
        exponent: Estimate::new(-slope.mean, slope.stderr),
        amplitude: Estimate::new(amplitude, amplitude * ln_a.stderr),
        line,
        points: idx.len(),
        x_min: xs.clone().fold(f64::INFINITY, f64::min),
        x_max: xs.fold(0.0, f64::max),
    })
}
