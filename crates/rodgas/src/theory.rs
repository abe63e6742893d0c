//! Closed forms: theory overlays and test targets (DESIGN §4).
//!
//! Every function is pure (no I/O) and documents its formula, its units and
//! its source. "The paper" is Cecconi, Diotallevi, Marini Bettolo Marconi &
//! Puglisi, "Fluid-like behavior of a one-dimensional granular gas"; equation
//! labels such as Eq. (Tg) are those of its LaTeX source in `paper/`.
//!
//! Units as in [`crate::params`]: k_B = 1 so temperatures are energies,
//! T_g = m <v^2>; rates are per unit time; lengths in the units of `length`.
//!
//! Two families of results live here:
//! - **exact** forms for elastic rods (r = 1) in equilibrium with a bath,
//!   which is the classical hard-rod gas: Tonks' equation of state (and its
//!   finite-N ring version), the hard-rod collision rate, Percus' S(k), the
//!   spacing distribution, Maxwellian velocities, the Ornstein-Uhlenbeck MSD
//!   of free rods, Harris' single-file law;
//! - the paper's **mean-field approximations** for r < 1: Eq. (Tg) for the
//!   granular temperature, Eq. (pressure) for the equation of state, and the
//!   compressibility derived from them.
//!
//! [`summary`] collects the scalars under the names the simulation uses in
//! `summary.json`, each marked exact or approximate.
//!
//! ```
//! use rodgas::{theory, Params};
//! // The paper's state point: N = L = 40, sigma = gamma = 0.2, T_b = 1, r = 0.6.
//! let p = Params::default();
//! let t_g = theory::granular_temperature(&p);
//! assert!((t_g - 0.432_040_800_333_096).abs() < 1e-12);
//! // Elastic rods equilibrate at the bath temperature and obey Tonks' law.
//! let elastic = Params { restitution: 1.0, ..p };
//! assert_eq!(theory::granular_temperature(&elastic), 1.0);
//! assert!((theory::pressure(&elastic) - 40.0 / 32.0).abs() < 1e-14);
//! ```

use crate::engine::FAST_COLLISION_SPEED;
use crate::params::{BathKind, Params};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------
// Helpers on the state point
// ---------------------------------------------------------------------------

/// Whether rods actually collide: collisions switched on and at least two
/// rods (a single rod on a ring has no neighbour; the engine treats it as
/// free).
pub fn collisions_active(p: &Params) -> bool {
    p.collisions && p.n > 1
}

/// The dissipation factor 1 - r^2 \[1\], written (1 - r)(1 + r) so that it is
/// accurate for r close to 1.
pub fn dissipation_factor(restitution: f64) -> f64 {
    (1.0 - restitution) * (1.0 + restitution)
}

/// 1 - rho sigma = F/L [1], computed from the free length (one rounding).
fn packing_complement(p: &Params) -> f64 {
    p.free_length() / p.length
}

/// Whether the bath brings the velocities to the Maxwellian at T_b (Kramers
/// with gamma > 0, Andersen with nu > 0); the kicks bath never does.
fn bath_thermalizes(p: &Params) -> bool {
    match p.bath {
        BathKind::Kramers => p.gamma > 0.0,
        BathKind::Andersen => p.andersen_rate > 0.0,
        BathKind::Kicks => false,
    }
}

/// Whether the stationary state is the equilibrium hard-rod (or ideal) gas
/// at T_b > 0: no dissipation (r = 1, or no collisions) and a thermalizing bath.
fn is_equilibrium(p: &Params) -> bool {
    (p.restitution == 1.0 || !collisions_active(p))
        && bath_thermalizes(p)
        && p.bath_temperature > 0.0
}

// ---------------------------------------------------------------------------
// 1. Granular temperature
// ---------------------------------------------------------------------------

/// Positive root of s y^3 + y^2 = 1, given c = s^{1/3} in [0, +inf].
///
/// Returns (y, u) with y in [0, 1] and u = s y (the ratio of collisional
/// losses to the bath exchange, u = T_b/T_g - 1). For c <= 1 Newton runs on
/// f(y) = s y^3 + y^2 - 1; for c > 1 on g(z) = z^3 + e z^2 - 1 with
/// z = c y, e = c^{-2}, so that neither form overflows. Both are increasing
/// and convex on (0, inf) with the root in (0, 1] and f(1), g(1) >= 0, so
/// Newton from 1 decreases monotonically to the root: no overshoot, no
/// bracketing needed; it stops when an iterate no longer decreases.
fn scaled_cubic_root(c: f64) -> (f64, f64) {
    debug_assert!(c >= 0.0, "c = {c}");
    fn newton(mut w: f64, f: impl Fn(f64) -> (f64, f64)) -> f64 {
        for _ in 0..200 {
            let (val, der) = f(w);
            if val <= 0.0 || der <= 0.0 {
                break;
            }
            let next = w - val / der;
            if next >= w || next.is_nan() {
                break;
            }
            w = next;
        }
        w
    }
    if c <= 1.0 {
        let s = c * c * c;
        let y = newton(1.0, |y| {
            ((s * y + 1.0) * y * y - 1.0, (3.0 * s * y + 2.0) * y)
        });
        (y, s * y)
    } else {
        let e = 1.0 / (c * c); // may underflow to 0: then z = 1
        let z = newton(1.0, |z| ((z + e) * z * z - 1.0, (3.0 * z + 2.0 * e) * z));
        // u = s y = c^2 z, may be +inf when c is (u is only used through
        // 3 - 4/(2 + u), which handles it).
        (z / c, c * c * z)
    }
}

/// Positive root T_g = x^2 of a x^3 + x^2 - T_b = 0, x = sqrt(T_g) \[energy\].
///
/// This is paper Eq. (Tg) written as a cubic: with
/// a = (1 - r^2)/(2 gamma) * rho/(1 - rho sigma) / sqrt(m) [energy^{-1/2}],
/// T_g (1 + a sqrt(T_g)) = T_b. For a >= 0 and T_b > 0 the root is unique
/// (the left side increases from 0 to inf). `a` may be 0 (T_g = T_b) or
/// +inf (T_g = 0); any finite a and T_b work without overflow: the solver
/// uses only c = a^{1/3} T_b^{1/6} (see the crate source for the scaling).
/// T_b = 0 gives 0.
pub fn solve_temperature_cubic(a: f64, bath_temperature: f64) -> f64 {
    assert!(a >= 0.0, "a must be >= 0, got {a}");
    assert!(
        bath_temperature >= 0.0,
        "bath_temperature must be >= 0, got {bath_temperature}"
    );
    if bath_temperature == 0.0 {
        return 0.0;
    }
    let c = a.cbrt() * bath_temperature.cbrt().sqrt();
    let (y, _) = scaled_cubic_root(c);
    // (T_b y) y: the intermediate exceeds the result, so no spurious underflow.
    bath_temperature * y * y
}

/// The self-consistent stationary temperature and the loss ratio
/// u = T_b/T_g - 1 (u = +inf for the kicks bath; 0 without dissipation).
fn temperature_balance(p: &Params) -> (f64, f64) {
    let t_b = p.bath_temperature;
    let dissipation = if collisions_active(p) {
        dissipation_factor(p.restitution)
    } else {
        0.0
    };
    match p.bath {
        BathKind::Kicks => {
            // gamma T_b = (1 - r^2)/(2 lambda) T_g^{3/2}/sqrt(m)
            let omega_zero = p.gamma == 0.0 || t_b == 0.0;
            if dissipation == 0.0 {
                // No losses: heating without bound, or nothing happens and
                // the temperature stays at its initial value (drawn at T_b).
                return if omega_zero {
                    (t_b, 0.0)
                } else {
                    (f64::INFINITY, 0.0)
                };
            }
            if omega_zero {
                return (0.0, f64::INFINITY);
            }
            let x = p.gamma.cbrt()
                * t_b.cbrt()
                * (2.0 * p.mean_free_path()).cbrt()
                * p.mass.cbrt().sqrt()
                / dissipation.cbrt();
            (x * x, f64::INFINITY)
        }
        BathKind::Kramers | BathKind::Andersen => {
            // Energy exchange rate with the bath: d<m v^2/2>/dt = g_eff (T_b - T_g)
            // with g_eff = gamma (Kramers) or nu/2 (Andersen).
            let g_eff = match p.bath {
                BathKind::Kramers => p.gamma,
                _ => 0.5 * p.andersen_rate,
            };
            if dissipation == 0.0 || t_b == 0.0 {
                return (t_b, 0.0);
            }
            if g_eff == 0.0 {
                // Free cooling with nothing to heat: T_g -> 0.
                return (0.0, f64::INFINITY);
            }
            // c = s^{1/3}, s = a sqrt(T_b), a = (1 - r^2)/(2 g_eff lambda sqrt m),
            // as a product of cube roots (no overflow for any valid input).
            let c = dissipation.cbrt() * t_b.cbrt().sqrt()
                / ((2.0 * g_eff).cbrt() * p.mean_free_path().cbrt() * p.mass.cbrt().sqrt());
            let (y, u) = scaled_cubic_root(c);
            (t_b * y * y, u)
        }
    }
}

/// Stationary granular temperature T_g = m <v^2> \[energy\], k_B = 1.
///
/// **Kramers bath** — paper Eq. (Tg), solved self-consistently:
///
/// T_g = T_b / (1 + (1 - r^2)/(2 gamma) * rho/(1 - rho sigma) * sqrt(T_g/m)).
///
/// Derivation (paper Eq. (collis)): d<m v^2/2>/dt = gamma (T_b - T_g) - w,
/// with the collisional loss per rod w = (1 - r^2)/8 m<dv^2>/tau_c,
/// tau_c = lambda sqrt(m/T_g) (Eq. (tauc)) and m<dv^2> = 4 T_g (the mean
/// squared approach speed of colliding pairs, weighted by the collision
/// flux, for Maxwellian rods). So w = (1 - r^2)/(2 lambda) T_g^{3/2}/sqrt(m)
/// and, with x = sqrt(T_g), a x^3 + x^2 - T_b = 0 where
/// a = (1 - r^2)/(2 gamma lambda sqrt m); see [`solve_temperature_cubic`].
/// It is a mean-field estimate (exact only for r = 1, where T_g = T_b).
///
/// Two remarks on the paper's factors. (i) The paper motivates
/// m<dv^2> = 4 T_g by velocity correlations; for independent Maxwellians it
/// is in fact exact as the flux-weighted mean, `<u^3>/<u>` over approaching
/// pairs = 4T/m. (ii) A collision dissipates (1 - r^2) m u^2/4, so
/// w = (1 - r^2)/8 m<dv^2>/tau_c holds when 1/tau_c is the rate at which one
/// rod takes part in collisions (each collision counted for both rods),
/// whereas the text after Eq. (Ptot) defines 1/tau_c = M_c/(N t_ob) (each
/// counted once), a factor 2 apart. Both enter only through the estimate
/// tau_c = lambda sqrt(m/T_g), itself approximate (the exact elastic rates
/// are sqrt(1/pi) and 2 sqrt(1/pi) times 1/tau_c); we keep Eq. (Tg) as
/// published.
///
/// **Kicks bath** (white noise without friction, dv = sqrt(2 gamma T_b/m) dW;
/// Williams & MacKintosh, PRE 54, R9 (1996), the gamma -> 0 limit at fixed
/// Omega = gamma T_b): the injected power per rod Omega balances the same w,
/// so T_g = [2 Omega lambda sqrt(m)/(1 - r^2)]^{2/3}. Elastic or free rods
/// heat without bound: +inf.
///
/// **Andersen bath** (this code's extension, not in the paper): redraws at
/// rate nu give d<m v^2/2>/dt = nu (T_b - T_g)/2, so the balance
/// nu (T_b - T_g)/2 = w is Eq. (Tg) with gamma replaced by nu/2.
///
/// Limits: r = 1, free rods or N = 1 give T_b; T_b = 0 gives 0; without
/// any bath (gamma = 0 or nu = 0) inelastic rods cool to 0 and elastic ones
/// keep their initial temperature, which the engine draws at T_b, so T_b is
/// returned.
pub fn granular_temperature(p: &Params) -> f64 {
    temperature_balance(p).0
}

// ---------------------------------------------------------------------------
// 2. Pressure
// ---------------------------------------------------------------------------

/// Kinetic (ideal) pressure rho T_g [energy/length], the first term of paper
/// Eq. (Ptot), with T_g from [`granular_temperature`].
pub fn pressure_kinetic(p: &Params) -> f64 {
    p.density() * granular_temperature(p)
}

/// Collisional (excess) pressure [energy/length], paper Eq. (excpressure):
/// P_exc = rho^2 sigma T_g/(1 - rho sigma), with T_g from [`granular_temperature`];
/// 0 without collisions.
///
/// Note: for r < 1 the impulse of a collision is m (1 + r)/2 u, and the
/// paper's derivation replaces it by m u; a molecular-chaos estimate would
/// carry an extra factor (1 + r)/2. We follow the paper. Exact (Tonks) for r = 1.
pub fn pressure_collisional(p: &Params) -> f64 {
    if !collisions_active(p) {
        return 0.0;
    }
    let rho = p.density();
    rho * p.sigma * granular_temperature(p) / p.mean_free_path()
}

/// Equation of state [energy/length], paper Eq. (pressure):
/// P = T_g rho/(1 - rho sigma) = T_g/lambda, with T_g from Eq. (Tg)
/// ([`granular_temperature`]); the sum of [`pressure_kinetic`] and
/// [`pressure_collisional`]. Reduces to Tonks for r = 1 (thermodynamic
/// limit; see [`elastic_pressure_finite_n`] for the exact finite-N ring).
/// Free rods: the ideal gas rho T_g.
pub fn pressure(p: &Params) -> f64 {
    let t_g = granular_temperature(p);
    if !collisions_active(p) {
        return p.density() * t_g;
    }
    t_g / p.mean_free_path()
}

/// Tonks' equation of state P = N T/(L - N sigma) [energy/length] for
/// elastic hard rods in the thermodynamic limit (Tonks, Phys. Rev. 50, 955
/// (1936)). Requires N sigma < L.
pub fn tonks_pressure(n: usize, length: f64, sigma: f64, temperature: f64) -> f64 {
    let n = n as f64;
    n * temperature / (length - n * sigma)
}

/// Exact pressure of N elastic rods on a ring of length L at temperature
/// T_b [energy/length]: P = T_b (1/L + (N - 1)/(L - N sigma)).
///
/// From the canonical configurational integral Z = L F^{N-1}/(N-1)!,
/// F = L - N sigma (one rod's position times the uniform partition of F into
/// N gaps), P = T d ln Z/dL (DESIGN §4; Tonks, Phys. Rev. 50, 955 (1936) for
/// the method). It equals the virial pressure the simulation measures; it
/// tends to [`tonks_pressure`] as N grows (they differ by 0.5% at N = L = 40,
/// sigma = 0.2). Free rods (or N = 1): N T_b/L.
pub fn elastic_pressure_finite_n(p: &Params) -> f64 {
    let t_b = p.bath_temperature;
    if !collisions_active(p) {
        return p.density() * t_b;
    }
    t_b * (1.0 / p.length + (p.n as f64 - 1.0) / p.free_length())
}

// ---------------------------------------------------------------------------
// 3. Compressibility
// ---------------------------------------------------------------------------

/// Isothermal compressibility chi_T = (1/rho) d rho/dP at fixed T_b
/// [length/energy], paper Eq. (compressibilita), with P(rho) of Eq.
/// (pressure) and T_g(rho) of Eq. (Tg).
///
/// Implicit differentiation of a(rho) x^3 + x^2 = T_b, where
/// a ∝ rho/(1 - rho sigma) so that rho(1 - rho sigma) a' = a, gives
/// dP/d rho = T_g (2 + u)/((2 + 3u)(1 - rho sigma)^2), u = a sqrt(T_g) =
/// T_b/T_g - 1, hence
///
/// chi_T = (1 - rho sigma)^2/(rho T_g) * (2 + 3u)/(2 + u).
///
/// u = 0 (r = 1) is the elastic [`elastic_compressibility`]; the kicks bath
/// is u -> inf (factor 3). Free rods: the ideal gas 1/(rho T_g).
pub fn compressibility(p: &Params) -> f64 {
    let (t_g, u) = temperature_balance(p);
    let rho = p.density();
    if !collisions_active(p) {
        return 1.0 / (rho * t_g);
    }
    let phi = packing_complement(p);
    // (2 + 3u)/(2 + u) = 3 - 4/(2 + u), finite for u = inf.
    phi * phi / (rho * t_g) * (3.0 - 4.0 / (2.0 + u))
}

/// Elastic hard-rod compressibility chi_T = (1 - rho sigma)^2/(rho T_b)
/// [length/energy]: 1/(rho dP/d rho) of Tonks' law (Tonks, Phys. Rev. 50,
/// 955 (1936)), thermodynamic limit.
pub fn elastic_compressibility(rho: f64, sigma: f64, bath_temperature: f64) -> f64 {
    let phi = 1.0 - rho * sigma;
    phi * phi / (rho * bath_temperature)
}

// ---------------------------------------------------------------------------
// 4. Collision rates
// ---------------------------------------------------------------------------

/// Mean approach flux of two independent Maxwellians at T: <u theta(u)> =
/// sqrt(T/(pi m)) [length/time], u = v_{i-1} - v_i ~ N(0, 2T/m).
fn mean_approach_flux(temperature: f64, mass: f64) -> f64 {
    (temperature / (PI * mass)).sqrt()
}

/// The paper's estimate of the collision rate per rod, 1/tau_c =
/// sqrt(T_g/m)/lambda [1/time], paper Eq. (tauc), with T_g from
/// [`granular_temperature`]; 0 without collisions.
///
/// For elastic rods the exact rate (each collision counted once, per rod) is
/// sqrt(T/(pi m))/lambda ([`elastic_collision_rate_limit`]), so this estimate
/// is sqrt(pi) = 1.77 times too large; the rate at which one given rod takes
/// part in collisions is twice the exact one, 1.13 sqrt(T/m)/lambda.
pub fn collision_rate_estimate(p: &Params) -> f64 {
    if !collisions_active(p) {
        return 0.0;
    }
    (granular_temperature(p) / p.mass).sqrt() / p.mean_free_path()
}

/// Exact collision rate per rod of N elastic rods at T_b on a ring
/// [1/time] (total collisions per unit time divided by N, each collision
/// counted once, the estimator `collision_rate` of DESIGN §3):
///
/// (N - 1)/F * sqrt(T_b/(pi m)).
///
/// (N - 1)/F is the contact density of one gap (the gaps are a uniform
/// partition of F, so one gap's pdf at 0 is (N - 1)/F), sqrt(T_b/(pi m)) the
/// mean approach speed <u theta(u)> of two independent Maxwellians; there are
/// N gaps. Equilibrium hard-rod statistics (Tonks 1936; the contact theorem).
/// 0 without collisions.
pub fn elastic_collision_rate(p: &Params) -> f64 {
    elastic_collision_rate_above(p, 0.0)
}

/// Exact rate per rod of elastic collisions with approach speed above
/// `speed` [1/time]: (N - 1)/F * sqrt(T_b/(pi m)) * exp(-m speed^2/(4 T_b)),
/// since the contact flux of approach speed u is u p(u), u ~ N(0, 2 T_b/m).
/// This is the guard-independent `collision_rate_fast` of DESIGN §3 with
/// speed = FAST_COLLISION_SPEED sqrt(T_b/m).
pub fn elastic_collision_rate_above(p: &Params, speed: f64) -> f64 {
    if !collisions_active(p) || p.bath_temperature == 0.0 {
        return 0.0;
    }
    let t_b = p.bath_temperature;
    (p.n as f64 - 1.0) / p.free_length()
        * mean_approach_flux(t_b, p.mass)
        * (-p.mass * speed * speed / (4.0 * t_b)).exp()
}

/// Thermodynamic limit of [`elastic_collision_rate`]:
/// sqrt(T/(pi m))/lambda [1/time] per rod, lambda the mean free path.
pub fn elastic_collision_rate_limit(mean_free_path: f64, temperature: f64, mass: f64) -> f64 {
    mean_approach_flux(temperature, mass) / mean_free_path
}

// ---------------------------------------------------------------------------
// 5. Velocities of elastic rods
// ---------------------------------------------------------------------------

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
/// N^{-1/2} sum_j v_j e^{-ikj} (DESIGN §3).
pub fn velocity_structure_elastic(temperature: f64, mass: f64) -> f64 {
    temperature / mass
}

/// Maxwellian velocity pdf sqrt(m/(2 pi T)) exp(-m v^2/(2T)) [time/length].
pub fn maxwell_pdf(v: f64, temperature: f64, mass: f64) -> f64 {
    let var = temperature / mass;
    (-0.5 * v * v / var).exp() / (2.0 * PI * var).sqrt()
}

/// Five-point Gauss-Legendre rule on [lo, hi] (exact for degree 9).
fn gauss_legendre5(f: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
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

// ---------------------------------------------------------------------------
// 6. Static structure factor
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// 7. Spacing distribution
// ---------------------------------------------------------------------------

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
/// DESIGN §4), so one gap is F times a Beta(1, N - 1) variable. Mean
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

// ---------------------------------------------------------------------------
// 8. Collision-time distribution
// ---------------------------------------------------------------------------

/// The paper's exponential law for the time t between successive
/// collisions of one rod [1/time]: rate exp(-rate t) for t >= 0, i.e.
/// exp(-t/tau_c)/tau_c with tau_c = 1/rate (paper §IV, Fig. 8).
///
/// `rate` is the rate at which one given rod takes part in collisions:
/// each collision involves two rods, so it is twice the per-rod
/// `collision_rate` (e.g. 2 [`elastic_collision_rate`]). The law is
/// approximate even for elastic rods (the free time depends on the rod's
/// speed).
pub fn collision_time_pdf(t: f64, rate: f64) -> f64 {
    if t < 0.0 {
        return 0.0;
    }
    rate * (-rate * t).exp()
}

/// Bin average of [`collision_time_pdf`] over [lo, hi] (lo < hi) [1/time]:
/// -exp(-rate t_lo) expm1(-rate (t_hi - t_lo))/(hi - lo), t clamped at 0.
/// lo = hi gives the pdf at lo.
pub fn collision_time_pdf_bin(lo: f64, hi: f64, rate: f64) -> f64 {
    if hi == lo {
        return collision_time_pdf(lo, rate);
    }
    let (a, b) = (lo.max(0.0), hi.max(0.0));
    -(-rate * a).exp() * (-rate * (b - a)).exp_m1() / (hi - lo)
}

// ---------------------------------------------------------------------------
// 9. Mean-square displacement
// ---------------------------------------------------------------------------

/// phi(x) = (x - 1 + e^{-x})/x^2 for x = gamma t >= 0 (phi(0) = 1/2),
/// accurate for every x: its Taylor series sum_{k>=0} (-x)^k/(k+2)! below
/// x = 0.5 (the direct form cancels there), x + expm1(-x) above.
fn ou_shape(x: f64) -> f64 {
    if x < 0.5 {
        let mut term = 0.5; // (-x)^0/2!
        let mut sum = 0.5;
        for k in 1..30 {
            term *= -x / (k as f64 + 2.0);
            sum += term;
            if term.abs() < 1e-18 * sum {
                break;
            }
        }
        sum
    } else {
        (x + (-x).exp_m1()) / (x * x)
    }
}

/// MSD of a free particle whose velocity is a stationary process with
/// autocorrelation (T/m) e^{-rate |t|} [length^2]:
/// R(t) = 2 (T/(m rate)) (t - (1 - e^{-rate t})/rate).
///
/// This is the exact Ornstein-Uhlenbeck (Kramers, rate = gamma) result
/// (DESIGN §4; Uhlenbeck & Ornstein, Phys. Rev. 36, 823 (1930)) and also the
/// Andersen one (rate = nu: velocities decorrelate by Poisson redraws).
/// Written as 2 (T/m) t^2 phi(rate t), stable for small rate t; rate = 0
/// gives the ballistic T t^2/m.
pub fn msd_ornstein_uhlenbeck(t: f64, temperature: f64, mass: f64, rate: f64) -> f64 {
    let x = rate * t;
    if x < 0.5 {
        2.0 * temperature / mass * t * t * ou_shape(x)
    } else {
        2.0 * temperature / (mass * rate) * (t + (-x).exp_m1() / rate)
    }
}

/// The rate at which a free rod's velocity decorrelates [1/time]: gamma
/// (Kramers), nu (Andersen); None for the kicks bath (no stationary state).
pub fn velocity_relaxation_rate(p: &Params) -> Option<f64> {
    match p.bath {
        BathKind::Kramers => Some(p.gamma),
        BathKind::Andersen => Some(p.andersen_rate),
        BathKind::Kicks => None,
    }
}

/// MSD of free (non-colliding) rods at T_b [length^2], DESIGN §4:
/// R(t) = 2 (T_b/(m gamma)) (t - (1 - e^{-gamma t})/gamma) (exact
/// Ornstein-Uhlenbeck; paper §V.B, Fig. 10 circles); see
/// [`msd_ornstein_uhlenbeck`]. Andersen: gamma -> nu. Kicks: NaN (the
/// velocity diffuses without bound; no stationary MSD).
pub fn msd_free(t: f64, p: &Params) -> f64 {
    match velocity_relaxation_rate(p) {
        Some(rate) => msd_ornstein_uhlenbeck(t, p.bath_temperature, p.mass, rate),
        None => f64::NAN,
    }
}

/// Ballistic MSD R(t) = T t^2/m [length^2] (paper §V.B: R ~ <v^2> t^2 for
/// t << 1/gamma, tau_c).
pub fn msd_ballistic(t: f64, temperature: f64, mass: f64) -> f64 {
    temperature * t * t / mass
}

/// Normal diffusion R(t) = 2 D0 t [length^2], D0 in length^2/time.
pub fn msd_normal(t: f64, diffusion_coefficient: f64) -> f64 {
    2.0 * diffusion_coefficient * t
}

/// Free-particle diffusion coefficient D0 = T_b/(m gamma) [length^2/time]
/// (Einstein; the paper's D_0 = T/gamma with m = 1). Andersen: T_b/(m nu).
/// +inf without friction (kicks, gamma = 0 or nu = 0).
pub fn diffusion_coefficient_free(p: &Params) -> f64 {
    match velocity_relaxation_rate(p) {
        Some(rate) if rate > 0.0 => p.bath_temperature / (p.mass * rate),
        _ => f64::INFINITY,
    }
}

/// Single-file MSD of Alexander & Pincus (Phys. Rev. B 18, 2011 (1978)) and
/// Kollmann (Phys. Rev. Lett. 90, 180602 (2003)), long times [length^2]:
/// R(t) = (2/rho) sqrt(D0 S(0) t/pi), S(0) the k -> 0 structure factor.
/// For hard rods S(0) = (1 - rho sigma)^2 gives Harris' law; the paper's §V.B
/// suggests inelastic rods (larger S(0)) have a larger prefactor.
pub fn msd_single_file_general(
    t: f64,
    rho: f64,
    diffusion_coefficient: f64,
    structure_factor_k0: f64,
) -> f64 {
    2.0 / rho * (diffusion_coefficient * structure_factor_k0 * t / PI).sqrt()
}

/// Harris' single-file law, paper Eq. (singlefile) (Harris, J. Appl. Prob.
/// 2, 323 (1965)), for t >> 1/gamma, tau_c [length^2]:
/// R(t) = 2 lambda sqrt(D0 t/pi), D0 = [`diffusion_coefficient_free`],
/// lambda the mean free path (stationary starts). Exact asymptote for
/// elastic rods.
pub fn msd_single_file(t: f64, p: &Params) -> f64 {
    2.0 * p.mean_free_path() * (diffusion_coefficient_free(p) * t / PI).sqrt()
}

/// Mean speed <|v|> = sqrt(2T/(pi m)) of a 1D Maxwellian [length/time].
pub fn mean_abs_velocity(temperature: f64, mass: f64) -> f64 {
    (2.0 * temperature / (PI * mass)).sqrt()
}

/// Lebowitz-Percus tagged-rod MSD without bath (Lebowitz & Percus,
/// Phys. Rev. 155, 122 (1967)), paper Eq. (eq:percus), long times
/// [length^2]: R(t) = 2 D_coll t = lambda <|v|> t with <|v|> =
/// sqrt(2T/(pi m)) ([`mean_abs_velocity`]).
///
/// The paper's text says "<|v|> = sqrt(T/2 pi m)", which is half the mean
/// speed of a Maxwellian; its Eq. (fabia), D_coll = lambda sqrt(T/(2 pi m)),
/// is nonetheless right, because D_coll = lambda <|v|>/2. We use the
/// correct <|v|>, consistent with Eq. (fabia).
pub fn msd_lebowitz_percus(t: f64, mean_free_path: f64, temperature: f64, mass: f64) -> f64 {
    mean_free_path * mean_abs_velocity(temperature, mass) * t
}

// ---------------------------------------------------------------------------
// 10. Summary for `rodgas theory`
// ---------------------------------------------------------------------------

/// One closed-form scalar, named as the simulation's observable of the same
/// quantity in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TheoryValue {
    /// Observable name (`temperature`, `pressure`, ...).
    pub name: String,
    pub value: f64,
    /// Units, e.g. "energy (k_B = 1)".
    pub unit: String,
    /// Where the formula comes from.
    pub source: String,
    /// True when the value is exact for the simulated system at this state
    /// point (finite N, this bath), so a simulation must agree within its
    /// errors; false for approximations (the paper's mean-field forms,
    /// thermodynamic-limit forms at finite N) and for elastic references
    /// quoted at an inelastic state point.
    pub exact: bool,
}

/// The closed-form scalars at a (valid) state point, under the names of
/// `summary.json`'s observables: `temperature`, `pressure`,
/// `pressure_kinetic`, `pressure_collisional`, `compressibility`,
/// `collision_rate`, `collision_rate_fast`, `kurtosis` (elastic only),
/// `energy_fluctuation`; plus the references `collision_rate_paper`,
/// `mean_free_path`, `mean_free_time`, `pressure_tonks`,
/// `pressure_elastic_exact`, `compressibility_elastic`,
/// `diffusion_coefficient_free` and `structure_factor_k0`.
///
/// For elastic rods (or free rods) with a thermalizing bath the exact
/// equilibrium values are given (finite-N pressure and collision rate).
/// For r < 1 the paper's Eq. (Tg), (Ptot), (excpressure), (pressure) and the
/// derived chi_T; `collision_rate` is then the hard-rod contact flux at T_g,
/// (N - 1)/F sqrt(T_g/(pi m)) (molecular chaos, approximate), continuous
/// with the exact r = 1 value, while `collision_rate_paper` is Eq. (tauc).
/// Free rods get the ideal-gas values and no hard-rod references. Values
/// that are not finite (no stationary state, e.g. elastic rods under kicks)
/// are left out.
pub fn summary(p: &Params) -> Vec<TheoryValue> {
    const T_UNIT: &str = "energy (k_B = 1)";
    const P_UNIT: &str = "energy/length";
    const CHI_UNIT: &str = "length/energy";
    const RATE_UNIT: &str = "1/time (per rod)";
    let mut out = Vec::new();
    let mut push = |name: &str, value: f64, unit: &str, source: &str, exact: bool| {
        if value.is_finite() {
            out.push(TheoryValue {
                name: name.to_string(),
                value,
                unit: unit.to_string(),
                source: source.to_string(),
                exact,
            });
        }
    };
    let eq = is_equilibrium(p);
    let t_g = granular_temperature(p);
    let t_b = p.bath_temperature;
    let rho = p.density();
    let fast_speed = FAST_COLLISION_SPEED * (if t_b > 0.0 { t_b } else { 1.0 } / p.mass).sqrt();

    let t_source = match (eq, p.bath) {
        (true, _) => "equilibrium: T_g = T_b",
        (false, BathKind::Kramers) => "paper Eq. (Tg), self-consistent",
        (false, BathKind::Andersen) => {
            "Eq. (Tg) with gamma -> nu/2 (Andersen balance nu (T_b - T_g)/2 = w; rodgas extension)"
        }
        (false, BathKind::Kicks) => {
            "Williams & MacKintosh, PRE 54, R9 (1996): gamma T_b = (1-r^2)/(2 lambda) T_g^(3/2)/sqrt(m)"
        }
    };
    push("temperature", t_g, T_UNIT, t_source, eq);
    // No stationary state (heating without bound): nothing that depends on T_g.
    let steady = t_g.is_finite();

    if !steady {
    } else if !collisions_active(p) {
        // Free rods: the ideal gas at T_g.
        let ideal = "ideal gas (free rods)";
        push("pressure", rho * t_g, P_UNIT, ideal, eq);
        push("pressure_kinetic", rho * t_g, P_UNIT, ideal, eq);
        push("pressure_collisional", 0.0, P_UNIT, ideal, true);
        push("compressibility", 1.0 / (rho * t_g), CHI_UNIT, ideal, eq);
        push("collision_rate", 0.0, RATE_UNIT, ideal, true);
        push("collision_rate_fast", 0.0, RATE_UNIT, ideal, true);
        if eq {
            push(
                "kurtosis",
                GAUSSIAN_KURTOSIS,
                "1",
                "Maxwellian velocities",
                true,
            );
        }
        push(
            "energy_fluctuation",
            energy_fluctuation_independent(p.n, GAUSSIAN_KURTOSIS),
            "1",
            "paper Eq. (enerflut): 2/N",
            eq,
        );
        push(
            "structure_factor_k0",
            1.0,
            "1",
            "ideal gas: independent uniform positions",
            eq,
        );
    } else if eq {
        let p_exact = elastic_pressure_finite_n(p);
        let finite_n = "N elastic rods on a ring: T_b (1/L + (N-1)/(L - N sigma)) (Tonks 1936)";
        push("pressure", p_exact, P_UNIT, finite_n, true);
        push("pressure_kinetic", rho * t_b, P_UNIT, "rho T_b", true);
        push(
            "pressure_collisional",
            p_exact - rho * t_b,
            P_UNIT,
            finite_n,
            true,
        );
        push(
            "compressibility",
            elastic_compressibility(rho, p.sigma, t_b),
            CHI_UNIT,
            "Tonks: (1 - rho sigma)^2/(rho T_b), thermodynamic limit",
            false,
        );
        push(
            "collision_rate",
            elastic_collision_rate(p),
            RATE_UNIT,
            "elastic rods: (N-1)/F sqrt(T_b/(pi m))",
            true,
        );
        push(
            "collision_rate_fast",
            elastic_collision_rate_above(p, fast_speed),
            RATE_UNIT,
            "elastic rods: (N-1)/F sqrt(T_b/(pi m)) exp(-m u0^2/(4 T_b))",
            true,
        );
        push(
            "kurtosis",
            GAUSSIAN_KURTOSIS,
            "1",
            "Maxwellian velocities",
            true,
        );
        push(
            "energy_fluctuation",
            energy_fluctuation_independent(p.n, GAUSSIAN_KURTOSIS),
            "1",
            "paper Eq. (enerflut): 2/N",
            true,
        );
    } else {
        push(
            "pressure",
            pressure(p),
            P_UNIT,
            "paper Eq. (pressure)",
            false,
        );
        push(
            "pressure_kinetic",
            pressure_kinetic(p),
            P_UNIT,
            "paper Eq. (Ptot): rho T_g",
            false,
        );
        push(
            "pressure_collisional",
            pressure_collisional(p),
            P_UNIT,
            "paper Eq. (excpressure)",
            false,
        );
        push(
            "compressibility",
            compressibility(p),
            CHI_UNIT,
            "paper Eq. (compressibilita) from Eqs. (pressure), (Tg)",
            false,
        );
        let flux = (p.n as f64 - 1.0) / p.free_length() * mean_approach_flux(t_g, p.mass);
        push(
            "collision_rate",
            flux,
            RATE_UNIT,
            "molecular chaos at T_g: (N-1)/F sqrt(T_g/(pi m))",
            false,
        );
        push(
            "collision_rate_fast",
            flux * (-p.mass * fast_speed * fast_speed / (4.0 * t_g)).exp(),
            RATE_UNIT,
            "molecular chaos at T_g: (N-1)/F sqrt(T_g/(pi m)) exp(-m u0^2/(4 T_g))",
            false,
        );
        push(
            "energy_fluctuation",
            energy_fluctuation_independent(p.n, GAUSSIAN_KURTOSIS),
            "1",
            "paper Eq. (enerflut): 2/N (Gaussian reference)",
            false,
        );
    }

    if collisions_active(p) && steady {
        push(
            "collision_rate_paper",
            collision_rate_estimate(p),
            RATE_UNIT,
            "paper Eq. (tauc): sqrt(T_g/m)/lambda",
            false,
        );
        push(
            "mean_free_time",
            p.mean_free_path() * (p.mass / t_g).sqrt(),
            "time",
            "paper Eq. (tauc): tau_c = lambda sqrt(m/T_g)",
            false,
        );
    }
    if collisions_active(p) {
        push(
            "mean_free_path",
            p.mean_free_path(),
            "length",
            "lambda = (L - N sigma)/N, paper Eq. (tauc)",
            true,
        );
        push(
            "pressure_tonks",
            tonks_pressure(p.n, p.length, p.sigma, t_b),
            P_UNIT,
            "Tonks, Phys. Rev. 50, 955 (1936), at T_b",
            false,
        );
        push(
            "pressure_elastic_exact",
            elastic_pressure_finite_n(p),
            P_UNIT,
            "N elastic rods on a ring at T_b",
            eq,
        );
        push(
            "compressibility_elastic",
            elastic_compressibility(rho, p.sigma, t_b),
            CHI_UNIT,
            "Tonks: (1 - rho sigma)^2/(rho T_b)",
            false,
        );
        push(
            "structure_factor_k0",
            percus_structure_factor_k0(rho, p.sigma),
            "1",
            "paper Eq. (sk_elastic) at k = 0: (1 - rho sigma)^2, elastic",
            false,
        );
    }
    push(
        "diffusion_coefficient_free",
        diffusion_coefficient_free(p),
        "length^2/time",
        "D0 = T_b/(m gamma) (Andersen: T_b/(m nu))",
        true,
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scaled root solves s y^3 + y^2 = 1 (c <= 1) and z^3 + e z^2 = 1
    /// (c > 1) to a few ulps, for c from 1e-120 to 1e120 and +inf.
    #[test]
    fn scaled_cubic_root_solves_both_forms() {
        let mut c = 1e-120;
        while c < 1e120 {
            let (y, u) = scaled_cubic_root(c);
            assert!(y > 0.0 && y <= 1.0, "c = {c}: y = {y}");
            let residual = if c <= 1.0 {
                let s = c * c * c;
                assert!((u - s * y).abs() <= 1e-15 * u.max(f64::MIN_POSITIVE));
                s * y * y * y + y * y - 1.0
            } else {
                let z = c * y;
                let e = 1.0 / (c * c);
                z * z * z + e * z * z - 1.0
            };
            // y is returned as z/c: the round trip z = c y costs a few ulps.
            assert!(residual.abs() < 1e-15, "c = {c}: residual {residual}");
            c *= 1.37;
        }
        let (y, u) = scaled_cubic_root(f64::INFINITY);
        assert_eq!((y, u), (0.0, f64::INFINITY));
        assert_eq!(scaled_cubic_root(0.0), (1.0, 0.0));
    }

    /// phi(x) = (x - 1 + e^{-x})/x^2: the series branch agrees with the
    /// direct form where the latter is still accurate (x in [0.05, 0.5],
    /// cancellation error of the direct form <= 2 eps/x ~ 1e-14), and the two
    /// branches join continuously at x = 0.5.
    #[test]
    fn ou_shape_series_matches_direct_form() {
        for i in 1..=100 {
            let x = 0.05 + 0.45 * i as f64 / 100.0;
            let direct = (x - 1.0 + (-x).exp()) / (x * x);
            let rel = (ou_shape(x) - direct).abs() / direct;
            assert!(rel < 1e-13, "x = {x}: rel {rel}");
        }
        let below = ou_shape(0.5 - 1e-15);
        let above = ou_shape(0.5);
        assert!((below - above).abs() < 1e-15 * above);
        assert_eq!(ou_shape(0.0), 0.5);
        // Taylor: phi(x) = 1/2 - x/6 + x^2/24 - ...
        let x = 1e-6;
        assert!((ou_shape(x) - (0.5 - x / 6.0 + x * x / 24.0)).abs() < 1e-17);
    }
}
