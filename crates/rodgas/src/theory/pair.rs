//! Pair correlation g(x) of elastic hard rods and the structure factor it
//! implies (paper §IV.E; docs/physics.md §4).
//!
//! In one dimension the pair correlation of hard rods is the sum of the
//! distance distributions of the n-th neighbours (Salsburg, Zwanzig &
//! Kirkwood, J. Chem. Phys. 21, 1098 (1953)): with f_n(x) the pdf of the
//! distance from a rod to its n-th neighbour on the right,
//!
//!   rho' g(x) = sum_{n >= 1} f_n(x),
//!
//! rho' the density of the other rods. The distance is n sigma plus the sum
//! of n gaps, so f_n is a shifted gap-sum density:
//! - **thermodynamic limit** (Tonks 1936: gaps independent exponentials of
//!   mean lambda = (1 - rho sigma)/rho): f_n(x) = Gamma(n, lambda) density at
//!   y = x - n sigma, y^{n-1} e^{-y/lambda}/(lambda^n (n-1)!); rho' = rho;
//! - **N rods on a ring** (the N gaps are a uniform partition of the free
//!   length F = L - N sigma, docs/physics.md §4): the sum of n of them is F times a
//!   Beta(n, N - n) variable, f_n(x) = Beta(n, N - n) density at
//!   u = (x - n sigma)/F, divided by F, n = 1..N-1; rho' = (N - 1)/L, so
//!   that g averages to 1 over the ring and tends to 1 at large x.
//!
//! Below 2 sigma only the nearest neighbour contributes, and at contact
//! g(sigma+) = 1/(1 - rho sigma) = L/F, the paper's Eq. (pressure2)
//! (exactly, also at finite N with rho' = (N - 1)/L: f_1(sigma) = (N - 1)/F).
//! The structure factor is S(k) = 1 + rho' ∫ (g(x) - 1) e^{i k x} dx (paper
//! §IV.E); [`structure_factor_from_pair_correlation`] evaluates it for a
//! binned g, and in the thermodynamic limit it reproduces Percus' S(k),
//! paper Eq. (sk_elastic) ([`super::percus_structure_factor`]).

use super::hard_rods::gauss_legendre5;
use super::sinc;

/// The elastic hard-rod gas whose pair correlation is wanted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HardRodSystem {
    /// Thermodynamic limit at density rho [1/length], rods of length sigma
    /// \[length\], rho sigma < 1.
    Limit { density: f64, sigma: f64 },
    /// N >= 2 rods of length sigma on a ring of length L > N sigma \[length\].
    Ring { n: usize, length: f64, sigma: f64 },
}

/// Standard deviations (of the n-th neighbour distance) either side of x
/// over which the neighbour orders are summed; beyond them a term is below
/// e^{-70} of the largest (tests/structure.rs compares against the full sum).
const ORDER_WINDOW_SD: f64 = 12.0;

impl HardRodSystem {
    /// Density rho' of the other rods seen from one rod [1/length]: rho in
    /// the limit, (N - 1)/L on the ring; g = (sum_n f_n)/rho'.
    pub fn pair_density(&self) -> f64 {
        match *self {
            Self::Limit { density, .. } => density,
            Self::Ring { n, length, .. } => (n as f64 - 1.0) / length,
        }
    }

    /// Rod length sigma \[length\].
    pub fn sigma(&self) -> f64 {
        match *self {
            Self::Limit { sigma, .. } | Self::Ring { sigma, .. } => sigma,
        }
    }

    /// Mean gap lambda = (1 - rho sigma)/rho = F/N \[length\].
    pub fn mean_free_path(&self) -> f64 {
        match *self {
            Self::Limit { density, sigma } => (1.0 - density * sigma) / density,
            Self::Ring { n, length, sigma } => (length - n as f64 * sigma) / n as f64,
        }
    }

    /// Contact value g(sigma+) = 1/(1 - rho sigma) \[1\], paper Eq.
    /// (pressure2); L/F on the ring (exact at finite N, see the module notes).
    pub fn contact_value(&self) -> f64 {
        match *self {
            Self::Limit { density, sigma } => pair_contact_value(density, sigma),
            Self::Ring { n, length, sigma } => length / (length - n as f64 * sigma),
        }
    }

    /// pdf f_n(x) [1/length] of the distance x from a rod to its n-th
    /// neighbour on the right (n >= 1; on the ring n <= N - 1, and x is the
    /// distance measured to the right, in [0, L)).
    pub fn neighbour_pdf(&self, order: usize, x: f64) -> f64 {
        assert!(order >= 1, "neighbour order starts at 1");
        let sigma = self.sigma();
        let y = x - order as f64 * sigma;
        if y < 0.0 {
            return 0.0;
        }
        match *self {
            Self::Limit { .. } => {
                let lambda = self.mean_free_path();
                let t = y / lambda;
                if order == 1 {
                    return (-t).exp() / lambda;
                }
                let k = (order - 1) as f64;
                (k * t.ln() - t - ln_gamma(order as f64)).exp() / lambda
            }
            Self::Ring { n, length, .. } => {
                if order >= n {
                    return 0.0;
                }
                let free = length - n as f64 * sigma;
                let u = y / free;
                if u > 1.0 {
                    return 0.0;
                }
                // Beta(a, b) density with a = order, b = N - order.
                let (a, b) = (order as f64, (n - order) as f64);
                let ln_norm = ln_gamma(n as f64) - ln_gamma(a) - ln_gamma(b);
                let pow = |e: f64, z: f64| if e == 0.0 { 0.0 } else { e * z.ln() };
                (ln_norm + pow(a - 1.0, u) + pow(b - 1.0, 1.0 - u)).exp() / free
            }
        }
    }

    /// Neighbour orders n whose f_n at x is not negligible: the n-th
    /// neighbour sits at n (sigma + lambda) with a spread of about
    /// sqrt(n) lambda, so the orders within [`ORDER_WINDOW_SD`] spreads of
    /// n* = x/(sigma + lambda), clipped to the orders that can reach x.
    fn orders_at(&self, x: f64) -> std::ops::RangeInclusive<usize> {
        let sigma = self.sigma();
        let lambda = self.mean_free_path();
        let centre = x / (sigma + lambda);
        let spread = ORDER_WINDOW_SD * (centre.sqrt() + 1.0) * (1.0 + lambda / (sigma + lambda));
        let mut hi = (centre + spread).floor();
        if sigma > 0.0 {
            hi = hi.min((x / sigma).floor());
        }
        let mut hi = hi.max(0.0) as usize;
        let mut lo = ((centre - spread).ceil().max(1.0)) as usize;
        if let Self::Ring { n, length, .. } = *self {
            let free = length - n as f64 * sigma;
            hi = hi.min(n - 1);
            if sigma > 0.0 {
                lo = lo.max(((x - free) / sigma).ceil().max(1.0) as usize);
            }
        }
        lo..=hi
    }

    /// Pair correlation g(x) \[1\] at distance x \[length\] (x in [0, L) on the
    /// ring, where g(x) = g(L - x)): (sum_n f_n(x))/rho'. Ideal gas
    /// (sigma = 0): 1 exactly.
    pub fn pair_correlation(&self, x: f64) -> f64 {
        if self.sigma() == 0.0 {
            return 1.0;
        }
        let sum: f64 = self
            .orders_at(x)
            .map(|order| self.neighbour_pdf(order, x))
            .sum();
        sum / self.pair_density()
    }

    /// Average of g over [lo, hi] (lo < hi) \[1\], to compare with a
    /// histogram bin: composite 5-point Gauss–Legendre on pieces split at
    /// the points where some f_n starts (n sigma) or ends (n sigma + F on
    /// the ring), panels at most min(sigma, lambda)/8 wide, on which every
    /// f_n is smooth. lo = hi gives g(lo).
    pub fn pair_correlation_bin(&self, lo: f64, hi: f64) -> f64 {
        if hi == lo {
            return self.pair_correlation(lo);
        }
        let sigma = self.sigma();
        if sigma == 0.0 {
            return 1.0;
        }
        let mut cuts = vec![lo, hi];
        let mut add_kinks = |offset: f64, max_order: usize| {
            let first = ((lo - offset) / sigma).ceil().max(1.0) as usize;
            let last = (((hi - offset) / sigma).floor().max(0.0) as usize).min(max_order);
            for order in first..=last {
                let c = offset + order as f64 * sigma;
                if c > lo && c < hi {
                    cuts.push(c);
                }
            }
        };
        match *self {
            Self::Limit { .. } => add_kinks(0.0, usize::MAX),
            Self::Ring { n, length, .. } => {
                add_kinks(0.0, n - 1);
                add_kinks(length - n as f64 * sigma, n - 1);
            }
        }
        cuts.sort_by(f64::total_cmp);
        let panel = sigma.min(self.mean_free_path()) / 8.0;
        let f = |x: f64| self.pair_correlation(x);
        let mut total = 0.0;
        for piece in cuts.windows(2) {
            let (a, b) = (piece[0], piece[1]);
            let panels = ((b - a) / panel).ceil().max(1.0) as usize;
            let h = (b - a) / panels as f64;
            for i in 0..panels {
                total += gauss_legendre5(&f, a + i as f64 * h, a + (i + 1) as f64 * h);
            }
        }
        total / (hi - lo)
    }
}

/// Contact value of the elastic hard-rod pair correlation \[1\],
/// g(sigma+) = 1/(1 - rho sigma): paper Eq. (pressure2), the virial form of
/// Tonks' equation of state P = rho T (1 + rho sigma g(sigma+)).
pub fn pair_contact_value(rho: f64, sigma: f64) -> f64 {
    1.0 / (1.0 - rho * sigma)
}

/// S(k) \[1\] from a binned pair correlation, paper §IV.E:
/// S(k) = 1 + 2 rho' ∫_0^inf (g(x) - 1) cos(k x) dx, with g(x) = 0 on
/// [0, lo) (the hard core: lo = sigma, or 0 for point particles), g = g_b on
/// bin b = [lo + b w, lo + (b + 1) w) and g = 1 beyond the last bin; each
/// bin's cosine integrated exactly. `pair_density` is rho' [1/length]
/// ((N - 1)/L for g normalised on a ring of N rods), k in [1/length].
///
/// On a ring with the bins reaching L/2 and k = 2 pi n/L this is exact for
/// g measured from rightward distances only (g(x) = g(L - x)): per
/// configuration it equals |sum_j e^{i k x_j}|^2/N up to the replacement of
/// each pair's cos(k x) by its bin average (a relative error ~ (k w)^2/24).
pub fn structure_factor_from_pair_correlation(
    k: f64,
    pair_density: f64,
    lo: f64,
    width: f64,
    g: &[f64],
) -> f64 {
    // ∫_a^b cos(k x) dx = (b - a) cos(k (a + b)/2) sinc(k (b - a)/2).
    let cos_integral =
        |a: f64, b: f64| (b - a) * (0.5 * k * (a + b)).cos() * sinc(0.5 * k * (b - a));
    let mut integral = -cos_integral(0.0, lo);
    for (b, &gb) in g.iter().enumerate() {
        let a = lo + b as f64 * width;
        integral += (gb - 1.0) * cos_integral(a, a + width);
    }
    1.0 + 2.0 * pair_density * integral
}

/// ln Gamma(z) for z >= 1/2 \[1\], Lanczos' approximation with g = 7 and nine
/// coefficients (Lanczos, SIAM J. Numer. Anal. B 1, 86 (1964); coefficients
/// of Godfrey, as in Numerical Recipes 3rd ed. §6.1): relative error about
/// 1e-15.
fn ln_gamma(z: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    debug_assert!(z >= 0.5);
    let z = z - 1.0;
    let mut a = C[0];
    let t = z + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (z + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (z + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ln Gamma at integers against ln (n-1)! summed exactly, and at 1/2
    /// against ln sqrt(pi).
    #[test]
    fn ln_gamma_matches_log_factorials() {
        let mut ln_fact = 0.0f64;
        for n in 1..400usize {
            if n > 1 {
                ln_fact += ((n - 1) as f64).ln();
            }
            let err = (ln_gamma(n as f64) - ln_fact).abs();
            assert!(err < 1e-13 * ln_fact.max(1.0), "n = {n}: {err:e}");
        }
        let half = 0.5 * std::f64::consts::PI.ln();
        assert!((ln_gamma(0.5) - half).abs() < 1e-14);
    }
}
