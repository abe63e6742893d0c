//! Transport closed forms: the velocity autocorrelation of free rods, the
//! collective diffusion coefficient and the relaxation of density modes,
//! Lebowitz–Percus' tagged-rod diffusion without bath, and the
//! Williams–MacKintosh limit of the granular temperature.
//!
//! Units as in [`crate::params`] (k_B = 1). The MSD forms these feed
//! (Harris, Alexander–Pincus–Kollmann, Lebowitz–Percus R(t)) are in
//! [`super::msd_single_file_general`], [`super::msd_single_file`] and
//! [`super::msd_lebowitz_percus`].

use crate::theory::{dissipation_factor, mean_abs_velocity};

/// Normalised velocity autocorrelation of a free rod C(t) = e^{-rate |t|}
/// \[1\]: the stationary Ornstein-Uhlenbeck process of the Kramers bath
/// (rate = gamma; Uhlenbeck & Ornstein, Phys. Rev. 36, 823 (1930)), also
/// the Andersen bath's (rate = nu, Poisson redraws).
pub fn vacf_free(t: f64, rate: f64) -> f64 {
    (-rate * t.abs()).exp()
}

/// Long-time tail of the normalised VACF implied by single-file
/// subdiffusion R(t) = A sqrt(t) \[1\]: since R(t) = 2 int_0^t (t - s)
/// <v(s) v(0)> ds, C(t) = R''(t)/(2 <v^2>) = -A t^{-3/2}/(8 <v^2>), with
/// <v^2> = T/m. Negative, its integral from t to infinity cancelling the
/// positive part of C (no normal self-diffusion). With
/// A = (2/rho) sqrt(D0 S(0)/pi) ([`super::msd_single_file_general`] at
/// t = 1) this is the tail of the paper's §V.A cage effect.
pub fn vacf_single_file_tail(t: f64, prefactor: f64, temperature: f64, mass: f64) -> f64 {
    -prefactor / (8.0 * temperature / mass) * t.powf(-1.5)
}

/// Collective diffusion coefficient in the overdamped regime,
/// D = D0/S(0) [length^2/time] (paper Appendix A: Eq. (collective) with
/// S(0) = (T_b/rho) d rho/d mu), D0 = T_b/(m gamma) the free-rod
/// coefficient ([`super::diffusion_coefficient_free`]). For elastic hard
/// rods S(0) = (1 - rho sigma)^2 ([`super::percus_structure_factor_k0`]).
pub fn collective_diffusion_overdamped(free_diffusion: f64, structure_factor_k0: f64) -> f64 {
    free_diffusion / structure_factor_k0
}

/// Slow relaxation rate of the density mode k [1/time] in damped-sound
/// hydrodynamics: the continuity equation d_t rho + d_x j = 0 with the
/// momentum balance d_t j = -gamma j - c^2 d_x rho (friction gamma,
/// isothermal sound speed squared c^2 = (dP/d rho)/m = T/(m S(0)) for a
/// fluid in equilibrium) give omega^2 + i gamma omega - c^2 k^2 = 0, whose
/// slow root decays at
///
/// Gamma(k) = (gamma/2) (1 - sqrt(1 - 4 c^2 k^2/gamma^2)) = c^2 k^2/gamma (1 + c^2 k^2/gamma^2 + ...).
///
/// As k -> 0, Gamma/k^2 -> c^2/gamma = D0/S(0), paper Appendix A
/// ([`collective_diffusion_overdamped`]). NaN when 2 c k > gamma (the mode
/// is an underdamped sound wave: no diffusive decay). Viscous and kinetic
/// corrections of relative order (k lambda)^2 are left out.
pub fn density_relaxation_rate(k: f64, gamma: f64, sound_speed_squared: f64) -> f64 {
    let x = 4.0 * sound_speed_squared * k * k / (gamma * gamma);
    if x > 1.0 {
        return f64::NAN;
    }
    // (gamma/2)(1 - sqrt(1 - x)) = (gamma/2) x/(1 + sqrt(1 - x)), no cancellation.
    0.5 * gamma * x / (1.0 + (1.0 - x).sqrt())
}

/// Isothermal sound speed squared c^2 = T/(m S(0)) [length^2/time^2] of a
/// fluid in equilibrium at temperature T (dP/d rho = T/S(0), the
/// compressibility equation; for hard rods S(0) = (1 - rho sigma)^2 and
/// this is the derivative of Tonks' P = rho T/(1 - rho sigma)).
pub fn isothermal_sound_speed_squared(
    temperature: f64,
    mass: f64,
    structure_factor_k0: f64,
) -> f64 {
    temperature / (mass * structure_factor_k0)
}

/// Lebowitz–Percus coefficient D_coll = lambda <|v|>/2 = lambda sqrt(T/(2 pi m))
/// [length^2/time], paper Eq. (eq:fabia) (Lebowitz & Percus, Phys. Rev.
/// 155, 122 (1967)): elastic hard rods without bath, Maxwellian at T,
/// R(t) = 2 D_coll t at long times ([`super::msd_lebowitz_percus`]; the
/// paper's text misprints <|v|> = sqrt(T/(2 pi m)) for sqrt(2T/(pi m))).
/// lambda = (1 - rho sigma)/rho.
pub fn lebowitz_percus_diffusion(mean_free_path: f64, temperature: f64, mass: f64) -> f64 {
    0.5 * mean_free_path * mean_abs_velocity(temperature, mass)
}

/// Williams–MacKintosh granular temperature \[energy\] (Williams &
/// MacKintosh, Phys. Rev. E 54, R9 (1996)): point rods (sigma -> 0) heated
/// by white-noise kicks of power Omega = gamma T_b per rod without friction,
/// the limit gamma -> 0, sigma -> 0 at fixed Omega of paper Eq. (Tg) (§III.B):
/// Omega = (1 - r^2)/2 rho T_g^{3/2}/sqrt(m), so
///
/// T_g = [2 Omega sqrt(m) / ((1 - r^2) rho)]^{2/3}.
///
/// `injection` is the power Omega that reaches the internal motion; in
/// the centre-of-mass frame of N rods it is Omega (N - 1)/N whether or not
/// the mean kick is removed (the centre of mass takes Omega/N per rod).
/// The pressure of that limit is the ideal rho T_g: paper Eq.
/// (excpressure) vanishes with sigma. +inf for r = 1.
pub fn williams_mackintosh_temperature(
    injection: f64,
    density: f64,
    restitution: f64,
    mass: f64,
) -> f64 {
    let d = dissipation_factor(restitution);
    (2.0 * injection * mass.sqrt() / (d * density)).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_relaxation_tends_to_d0_over_s0() {
        // c^2 = 1/0.64, gamma = 4: Gamma/k^2 -> c^2/gamma as k -> 0, and
        // the first correction is c^2 k^2/gamma^2.
        let (c2, gamma) = (1.0 / 0.64, 4.0);
        for k in [1e-4, 1e-2, 0.3] {
            let d = density_relaxation_rate(k, gamma, c2) / (k * k);
            let first = c2 / gamma * (1.0 + c2 * k * k / (gamma * gamma));
            assert!(
                (d - first).abs() < 3.0 * first * (c2 * k * k / (gamma * gamma)).powi(2) + 1e-15
            );
        }
        assert!(density_relaxation_rate(2.0, gamma, c2).is_nan());
        assert_eq!(
            collective_diffusion_overdamped(0.25, 0.64),
            isothermal_sound_speed_squared(1.0, 1.0, 0.64) / gamma
        );
    }

    #[test]
    fn williams_mackintosh_matches_the_issue_example() {
        // Omega = 1, rho = 1, r = 0.8: T_g = (2/0.36)^{2/3} = 3.1368...
        let t = williams_mackintosh_temperature(1.0, 1.0, 0.8, 1.0);
        assert!((t - (2.0f64 / 0.36).powf(2.0 / 3.0)).abs() < 1e-12);
        assert!((t - 3.1368).abs() < 1e-4);
        // Lebowitz-Percus at lambda = 0.8, T = 1: 0.8 / sqrt(2 pi).
        let d = lebowitz_percus_diffusion(0.8, 1.0, 1.0);
        assert!((d - 0.8 / (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-15);
    }
}
