//! The equation of state: the paper's pressure and its kinetic and
//! collisional parts, Tonks' law and the exact finite-N ring, and the
//! compressibility derived from them.

use super::temperature::{granular_temperature, temperature_balance};
use super::{collisions_active, packing_complement};
use crate::params::Params;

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
/// N gaps), P = T d ln Z/dL (docs/physics.md §4; Tonks, Phys. Rev. 50, 955 (1936) for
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
