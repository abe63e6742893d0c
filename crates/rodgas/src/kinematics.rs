//! Pure kinematics of friction flights and contact times.
//!
//! All rods share the friction rate gamma, so between kicks a rod moves as
//! v(t) = v0 e^{-gamma t}, x(t) = x0 + v0 phi(t) with
//! phi(t) = (1 - e^{-gamma t})/gamma (phi(t) = t for gamma = 0), and the gap of
//! a pair closes as g(t) = g0 - u0 phi(t), u0 = v_left - v_right the approach
//! speed. The forms below use `expm1`/`ln_1p`, so they stay exact to rounding
//! as gamma -> 0.

/// Approach speed, in units of sqrt(T_b/m) (of sqrt(1/m) when T_b = 0),
/// above which a collision counts as "fast": the rate of fast collisions
/// does not depend on the collapse guard (docs/physics.md §3).
pub const FAST_COLLISION_SPEED: f64 = 1e-3;

/// phi(t) = (1 - e^{-gamma t})/gamma \[time\]: the distance covered per unit of
/// initial velocity in a friction flight of duration t.
#[inline(always)]
pub fn flight_distance_factor(gamma: f64, t: f64) -> f64 {
    if gamma == 0.0 {
        t
    } else {
        -(-gamma * t).exp_m1() / gamma
    }
}

/// Inverse of [`flight_distance_factor`]: the time t >= 0 with phi(t) = d, or
/// `None` when friction stops the flight first (gamma d >= 1).
#[inline(always)]
pub fn flight_time_for_factor(gamma: f64, d: f64) -> Option<f64> {
    if gamma == 0.0 {
        return Some(d);
    }
    let x = gamma * d;
    if x >= 1.0 {
        None
    } else {
        Some(-(-x).ln_1p() / gamma)
    }
}

/// Time to contact of a pair whose gap is `gap` (>= 0 when valid) and whose
/// approach speed is `approach` (v_left - v_right), both at the same instant,
/// under a common friction gamma: t* = -ln(1 - gamma g/u)/gamma (docs/physics.md §2).
/// `None` when they do not approach or friction stops them first.
#[inline(always)]
pub fn time_to_contact(gamma: f64, gap: f64, approach: f64) -> Option<f64> {
    if approach <= 0.0 {
        return None;
    }
    if gap <= 0.0 {
        return Some(0.0);
    }
    flight_time_for_factor(gamma, gap / approach)
}

/// Whether a pair collides within a horizon of `phi_horizon` = phi(horizon):
/// g < u phi(horizon). No transcendental function is needed.
#[inline(always)]
pub fn collides_within(gap: f64, approach: f64, phi_horizon: f64) -> bool {
    approach > 0.0 && gap < approach * phi_horizon
}

/// Post-collision velocities of a pair (paper Eq. collision):
/// v_l' = v_l - (1+r)/2 (v_l - v_r), v_r' = v_r + (1+r)/2 (v_l - v_r).
#[inline(always)]
pub fn collide(v_left: f64, v_right: f64, restitution: f64) -> (f64, f64) {
    let dv = 0.5 * (1.0 + restitution) * (v_left - v_right);
    (v_left - dv, v_right + dv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_limits() {
        assert_eq!(flight_distance_factor(0.0, 2.5), 2.5);
        // gamma -> 0 is continuous.
        let t = 0.3;
        assert!((flight_distance_factor(1e-300, t) - t).abs() < 1e-15);
        // phi = t - gamma t^2/2 + O(gamma^2 t^3)
        assert!((flight_distance_factor(1e-9, t) - (t - 0.5e-9 * t * t)).abs() < 1e-18);
        // gamma t large saturates at 1/gamma.
        assert!((flight_distance_factor(2.0, 100.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn contact_time_inverts_the_flight() {
        for &gamma in &[0.0, 1e-12, 0.2, 5.0] {
            for &(g, u) in &[(0.1, 1.0), (1e-9, 3.0), (0.05, 0.5)] {
                if let Some(t) = time_to_contact(gamma, g, u) {
                    let closed = u * flight_distance_factor(gamma, t);
                    assert!(
                        (closed - g).abs() <= 1e-12 * g.max(1e-12),
                        "{gamma} {g} {u}"
                    );
                }
            }
        }
        assert_eq!(time_to_contact(1.0, 2.0, 1.0), None); // friction stops first
        assert_eq!(time_to_contact(0.2, 0.1, -1.0), None);
    }

    #[test]
    fn collision_conserves_momentum_and_restitutes() {
        let (a, b) = collide(1.3, -0.4, 0.6);
        assert!((a + b - 0.9).abs() < 1e-15);
        assert!(((b - a) - 0.6 * 1.7).abs() < 1e-15);
        let (a, b) = collide(1.0, 0.0, 1.0);
        assert_eq!((a, b), (0.0, 1.0));
    }
}
