//! Equilibrium statistics of elastic hard rods: Maxwellian velocities and
//! their moments, Percus' structure factor, the spacing distribution (the
//! thermodynamic limit and the exact finite-N ring).

use std::f64::consts::PI;

/// Kurtosis <v^4>/<v^2>^2 of a Gaussian \[1\]: the elastic value.
pub const GAUSSIAN_KURTOSIS: f64 = 3.0;

/// Relative energy fluctuation `(<E^2> - <E>^2)/<E>^2` \[1\] of N independent,
/// identically distributed velocities of kurtosis kappa, E = m sum v_i^2/2:
/// (kappa - 1)/N. Paper Eq. (enerflut) generalised; 2/N for Maxwellians,
/// exact for elastic rods (the bath does not conserve momentum, so the
/// velocities are independent).
pub fn energy_fluctuation_independent(n: usize, kurtosis: f64) -> f64 {
    (kurtosis - 1.0) / n as f64
}

/// Velocity structure function of elastic rods, S_v(k) = T_b/m for every k
/// [length^2/time^2]: independent Maxwellian velocities, v~(k) =
/// N^{-1/2} sum_j v_j e^{-ikj} (docs/physics.md §3).
pub fn velocity_structure_elastic(temperature: f64, mass: f64) -> f64 {
    temperature / mass
}

/// Maxwellian velocity pdf sqrt(m/(2 pi T)) exp(-m v^2/(2T)) [time/length].
pub fn maxwell_pdf(v: f64, temperature: f64, mass: f64) -> f64 {
    let var = temperature / mass;
    (-0.5 * v * v / var).exp() / (2.0 * PI * var).sqrt()
}

/// Five-point Gauss-Legendre rule on [lo, hi] (exact for degree 9).
pub(super) fn gauss_legendre5(f: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let r = (10.0f64 / 7.0).sqrt();
    let x1 = (5.0 - 2.0 * r).sqrt() / 3.0;
    let x2 = (5.0 + 2.0 * r).sqrt() / 3.0;
    let s70 = 70.0f64.sqrt();
    let w0 = 128.0 / 225.0;
    let w1 = (322.0 + 13.0 * s70) / 900.0;
    let w2 = (322.0 - 13.0 * s70) / 900.0;
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    h * (w0 * f(c) + w1 * (f(c - h * x1) + f(c + h * x1)) + w2 * (f(c - h * x2) + f(c + h * x2)))
}

/// Bin average of [`maxwell_pdf`] over [lo, hi] (lo < hi) [time/length]:
/// (1/(hi - lo)) * integral of the pdf, by composite 5-point Gauss-Legendre
/// on panels of at most sqrt(T/m)/4, the range clipped to 40 standard
/// deviations (relative accuracy ~1e-14). lo = hi gives the pdf at lo.
pub fn maxwell_pdf_bin(lo: f64, hi: f64, temperature: f64, mass: f64) -> f64 {
    if hi == lo {
        return maxwell_pdf(lo, temperature, mass);
    }
    let sd = (temperature / mass).sqrt();
    let (a, b) = (lo.max(-40.0 * sd), hi.min(40.0 * sd));
    if a >= b {
        return 0.0;
    }
    let panels = ((b - a) / (0.25 * sd)).ceil().max(1.0) as usize;
    let h = (b - a) / panels as f64;
    let f = |v: f64| maxwell_pdf(v, temperature, mass);
    let total: f64 = (0..panels)
        .map(|i| gauss_legendre5(&f, a + i as f64 * h, a + (i + 1) as f64 * h))
        .sum();
    total / (hi - lo)
}

/// sin(x)/x \[1\], with its Taylor series 1 - x^2/6 + x^4/120 for |x| < 1e-4
/// (truncation error below 1e-26).
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// Percus' structure factor of elastic hard rods \[1\], paper Eq. (sk_elastic)
/// (Percus, J. Stat. Phys. 15, 505 (1976)):
///
/// S(k) = 1/(1 + 2 b rho sigma sinc(k sigma) + (b rho sigma)^2 sinc^2(k sigma/2)),
/// b = 1/(1 - rho sigma), sinc(x) = sin(x)/x.
///
/// S(0) = (1 - rho sigma)^2 (the Tonks compressibility rho T chi_T),
/// S -> 1 as k -> inf and for rho sigma -> 0. k in 1/length, rho in
/// 1/length, sigma in length, rho sigma < 1. Thermodynamic limit.
pub fn percus_structure_factor(k: f64, rho: f64, sigma: f64) -> f64 {
    let eta = rho * sigma / (1.0 - rho * sigma); // b rho sigma
    let ks = k * sigma;
    let half = sinc(0.5 * ks);
    1.0 / (1.0 + 2.0 * eta * sinc(ks) + eta * eta * half * half)
}

/// k -> 0 limit of [`percus_structure_factor`]: S(0) = (1 - rho sigma)^2 \[1\].
pub fn percus_structure_factor_k0(rho: f64, sigma: f64) -> f64 {
    let phi = 1.0 - rho * sigma;
    phi * phi
}

/// Spacing pdf of elastic hard rods in the thermodynamic limit [1/length]:
/// P(dx) = exp(-(dx - sigma)/lambda)/lambda for dx >= sigma, 0 below;
/// dx = x_i - x_{i-1} centre to centre, lambda = (1 - rho sigma)/rho the
/// mean free path (Tonks 1936: the gaps are independent exponentials).
pub fn spacing_pdf_limit(dx: f64, sigma: f64, mean_free_path: f64) -> f64 {
    let g = dx - sigma;
    if g < 0.0 {
        return 0.0;
    }
    (-g / mean_free_path).exp() / mean_free_path
}

/// Bin average of [`spacing_pdf_limit`] over [lo, hi] (lo < hi)
/// [1/length]: (CDF(hi) - CDF(lo))/(hi - lo), the difference written as
/// -exp(-g_lo/lambda) expm1(-(g_hi - g_lo)/lambda) (no cancellation),
/// g = max(dx - sigma, 0). lo = hi gives the pdf at lo.
pub fn spacing_pdf_limit_bin(lo: f64, hi: f64, sigma: f64, mean_free_path: f64) -> f64 {
    if hi == lo {
        return spacing_pdf_limit(lo, sigma, mean_free_path);
    }
    let g_lo = (lo - sigma).max(0.0);
    let g_hi = (hi - sigma).max(0.0);
    let mass = -(-g_lo / mean_free_path).exp() * (-(g_hi - g_lo) / mean_free_path).exp_m1();
    mass / (hi - lo)
}

/// Survival function of one gap g of N rods on a ring: (1 - g/F)^{N-1} for
/// g in [0, F], 1 below 0, 0 above F.
fn gap_survival(g: f64, n: usize, free_length: f64) -> f64 {
    if g <= 0.0 {
        1.0
    } else if g >= free_length {
        0.0
    } else {
        ((n as f64 - 1.0) * (-g / free_length).ln_1p()).exp()
    }
}

/// Exact spacing pdf of N elastic hard rods on a ring [1/length]: with
/// g = dx - sigma, P(dx) = (N - 1)/F (1 - g/F)^{N-2} for g in [0, F], 0
/// outside. The N gaps are a uniform partition of the free length F
/// (Dirichlet(1, ..., 1), from the configurational integral L F^{N-1}/(N-1)!;
/// docs/physics.md §4), so one gap is F times a Beta(1, N - 1) variable. Mean
/// lambda = F/N; tends to [`spacing_pdf_limit`] as N -> inf at fixed
/// lambda. N = 1 (one gap equal to F, a delta): 0 everywhere, use
/// [`spacing_pdf_finite_bin`].
pub fn spacing_pdf_finite(dx: f64, n: usize, sigma: f64, free_length: f64) -> f64 {
    let g = dx - sigma;
    if n < 2 || !(0.0..=free_length).contains(&g) {
        return 0.0;
    }
    let nm1 = n as f64 - 1.0;
    if n == 2 {
        return 1.0 / free_length;
    }
    nm1 / free_length * ((nm1 - 1.0) * (-g / free_length).ln_1p()).exp()
}

/// Bin average of [`spacing_pdf_finite`] over [lo, hi] (lo < hi)
/// [1/length]: (S(g_lo) - S(g_hi))/(hi - lo), S(g) = (1 - g/F)^{N-1} the
/// survival function, the difference written without cancellation as
/// -S(g_lo) expm1((N - 1) ln1p(-(g_hi - g_lo)/(F - g_lo))). Works for N = 1
/// (the delta at g = F). lo = hi gives the pdf at lo.
pub fn spacing_pdf_finite_bin(lo: f64, hi: f64, n: usize, sigma: f64, free_length: f64) -> f64 {
    if hi == lo {
        return spacing_pdf_finite(lo, n, sigma, free_length);
    }
    let g_lo = (lo - sigma).clamp(0.0, free_length);
    let g_hi = (hi - sigma).clamp(0.0, free_length);
    let mass = if n < 2 {
        // Delta at g = F: inside [lo, hi) iff g_lo < F <= g_hi.
        gap_survival(g_lo, 1, free_length) - gap_survival(g_hi, 1, free_length)
    } else if g_hi >= free_length {
        gap_survival(g_lo, n, free_length)
    } else {
        let nm1 = n as f64 - 1.0;
        -gap_survival(g_lo, n, free_length)
            * (nm1 * (-(g_hi - g_lo) / (free_length - g_lo)).ln_1p()).exp_m1()
    };
    mass / (hi - lo)
}
