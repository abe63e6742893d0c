//! Mean-square displacements: free rods in the bath (Ornstein-Uhlenbeck),
//! ballistic and normal limits, single-file diffusion (Harris, Alexander &
//! Pincus, Kollmann) and the Lebowitz-Percus tagged rod.

use crate::model::bath::Bath;
use crate::params::Params;
use std::f64::consts::PI;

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
/// (docs/physics.md §4; Uhlenbeck & Ornstein, Phys. Rev. 36, 823 (1930)) and also the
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
    Bath::of(p).relaxation_rate()
}

/// MSD of free (non-colliding) rods at T_b [length^2], docs/physics.md §4:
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

#[cfg(test)]
mod tests {
    use super::*;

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
