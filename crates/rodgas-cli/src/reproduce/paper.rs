//! The paper's parameters and reported numbers, in one place (Cecconi,
//! Diotallevi, Marini Bettolo Marconi & Puglisi, §III–V and Figs. 1–10).
//!
//! The state points ([`super::plan`]) are built from these; the checks and
//! figures read each point's own parameters back from its `summary.json`
//! and use these constants only for what is not a state point: theory
//! curves over a continuous density, and the paper's quoted values.

use rodgas::Params;

/// Rod length sigma.
pub const SIGMA: f64 = 0.2;
/// Bath friction gamma.
pub const GAMMA: f64 = 0.2;
/// Bath temperature T_b (k_B = 1).
pub const BATH_TEMPERATURE: f64 = 1.0;
/// Rod mass m.
pub const MASS: f64 = 1.0;
/// The restitutions of the figures: the elastic reference first.
pub const RESTITUTIONS: [f64; 3] = [1.0, 0.8, 0.6];
/// The inelastic restitutions, which have mean-field theory curves.
pub const INELASTIC: [f64; 2] = [0.8, 0.6];
/// The restitution of the single-r comparisons: Figs. 3 and 10, and the
/// kurtosis quoted for Fig. 4.
pub const STRONG: f64 = 0.6;
/// Ring length of the density sweep (Figs. 1–3).
pub const DENSITY_L: f64 = 40.0;
/// N = L of the large system (Figs. 4, 6–10).
pub const LARGE_N: usize = 1000;
/// Rods of the theory curves drawn over a continuous packing fraction
/// (the closed forms depend on the density only, up to 1/N).
pub const THEORY_N: usize = 1000;
/// ⟨v⁴⟩/⟨v²⟩² the paper reports at r = 0.6 (text of Fig. 4).
pub const KURTOSIS_STRONG: f64 = 3.3;

/// A state point of the paper: N rods on a ring of length L at restitution
/// r, with the common sigma, gamma, T_b and m in a Kramers bath.
pub fn params(n: usize, length: f64, restitution: f64) -> Params {
    Params {
        n,
        length,
        restitution,
        sigma: SIGMA,
        gamma: GAMMA,
        bath_temperature: BATH_TEMPERATURE,
        mass: MASS,
        ..Params::default()
    }
}

/// The parameters of a theory curve at packing fraction rho sigma = `rs`:
/// [`THEORY_N`] rods on a ring of length N sigma / rs.
pub fn at_packing(rs: f64, restitution: f64) -> Params {
    params(THEORY_N, THEORY_N as f64 * SIGMA / rs, restitution)
}

/// The common parameters, as the report states them.
pub fn describe() -> String {
    format!("σ = {SIGMA}, γ = {GAMMA}, T_b = {BATH_TEMPERATURE}, m = {MASS}, Kramers bath")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rodgas::BathKind;

    #[test]
    fn paper_points_are_kramers_with_the_common_parameters() {
        let p = params(40, DENSITY_L, 0.6);
        assert_eq!(
            (p.sigma, p.gamma, p.bath_temperature, p.mass, p.bath),
            (0.2, 0.2, 1.0, 1.0, BathKind::Kramers)
        );
        assert!(p.collisions && p.validate().is_ok());
        let q = at_packing(0.4, 0.8);
        assert!((q.density() * q.sigma - 0.4).abs() < 1e-12, "{q:?}");
    }
}
