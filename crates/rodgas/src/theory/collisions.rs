//! Collision rates (the paper's estimate and the exact elastic hard-rod
//! contact flux) and the distribution of times between a rod's collisions.

use super::collisions_active;
use super::temperature::granular_temperature;
use crate::params::Params;
use std::f64::consts::PI;

/// Mean approach flux of two independent Maxwellians at T: <u theta(u)> =
/// sqrt(T/(pi m)) [length/time], u = v_{i-1} - v_i ~ N(0, 2T/m).
pub(super) fn mean_approach_flux(temperature: f64, mass: f64) -> f64 {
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
/// counted once, the estimator `collision_rate` of docs/physics.md §3):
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
/// This is the guard-independent `collision_rate_fast` of docs/physics.md §3 with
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
