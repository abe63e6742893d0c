//! The granular temperature: paper Eq. (Tg) solved as a cubic, and its
//! Andersen and kicks counterparts.

use super::{collisions_active, dissipation_factor};
use crate::model::bath::Bath;
use crate::params::Params;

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
pub(super) fn temperature_balance(p: &Params) -> (f64, f64) {
    let t_b = p.bath_temperature;
    // The paper's balance assumes one restitution for every impact; a law
    // that depends on the impact has no such closed form here (NaN).
    let dissipation = if collisions_active(p) {
        p.model()
            .law
            .constant_restitution()
            .map_or(f64::NAN, dissipation_factor)
    } else {
        0.0
    };
    match Bath::of(p).energy_exchange_rate() {
        None => {
            // Constant power (kicks): gamma T_b = (1 - r^2)/(2 lambda) T_g^{3/2}/sqrt(m)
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
        Some(g_eff) => {
            // Energy exchange with the bath: d<m v^2/2>/dt = g_eff (T_b - T_g)
            // with g_eff = gamma (Kramers) or nu/2 (Andersen).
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
}
