//! The closed-form scalars of `rodgas theory`, named as the simulation's
//! observables in summary.json.

use super::*;
use crate::kinematics::FAST_COLLISION_SPEED;
use crate::observables::Observable;
use crate::params::{BathKind, Params};
use serde::{Deserialize, Serialize};

/// One closed-form scalar, named as the simulation's observable of the same
/// quantity in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TheoryValue {
    /// Observable name (`temperature`, `pressure`, ...): [`Observable::name`].
    pub name: String,
    pub value: f64,
    /// Units, e.g. "energy (k_B = 1)": [`Observable::unit`].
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
    let mut out = Vec::new();
    let mut push = |name: Observable, value: f64, source: &str, exact: bool| {
        if value.is_finite() {
            out.push(TheoryValue {
                name: name.name().to_string(),
                value,
                unit: name.unit().to_string(),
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
    push(Observable::Temperature, t_g, t_source, eq);
    // No stationary state (heating without bound): nothing that depends on T_g.
    let steady = t_g.is_finite();

    if steady && !collisions_active(p) {
        // Free rods: the ideal gas at T_g.
        let ideal = "ideal gas (free rods)";
        push(Observable::Pressure, rho * t_g, ideal, eq);
        push(Observable::PressureKinetic, rho * t_g, ideal, eq);
        push(Observable::PressureCollisional, 0.0, ideal, true);
        push(Observable::Compressibility, 1.0 / (rho * t_g), ideal, eq);
        push(Observable::CollisionRate, 0.0, ideal, true);
        push(Observable::CollisionRateFast, 0.0, ideal, true);
    } else if steady && eq {
        let p_exact = elastic_pressure_finite_n(p);
        let finite_n = "N elastic rods on a ring: T_b (1/L + (N-1)/(L - N sigma)) (Tonks 1936)";
        push(Observable::Pressure, p_exact, finite_n, true);
        push(Observable::PressureKinetic, rho * t_b, "rho T_b", true);
        push(
            Observable::PressureCollisional,
            p_exact - rho * t_b,
            finite_n,
            true,
        );
        push(
            Observable::Compressibility,
            elastic_compressibility(rho, p.sigma, t_b),
            "Tonks: (1 - rho sigma)^2/(rho T_b), thermodynamic limit",
            false,
        );
        push(
            Observable::CollisionRate,
            elastic_collision_rate(p),
            "elastic rods: (N-1)/F sqrt(T_b/(pi m))",
            true,
        );
        push(
            Observable::CollisionRateFast,
            elastic_collision_rate_above(p, fast_speed),
            "elastic rods: (N-1)/F sqrt(T_b/(pi m)) exp(-m u0^2/(4 T_b))",
            true,
        );
    } else if steady {
        push(
            Observable::Pressure,
            pressure(p),
            "paper Eq. (pressure)",
            false,
        );
        push(
            Observable::PressureKinetic,
            pressure_kinetic(p),
            "paper Eq. (Ptot): rho T_g",
            false,
        );
        push(
            Observable::PressureCollisional,
            pressure_collisional(p),
            "paper Eq. (excpressure)",
            false,
        );
        push(
            Observable::Compressibility,
            compressibility(p),
            "paper Eq. (compressibilita) from Eqs. (pressure), (Tg)",
            false,
        );
        let flux =
            (p.n as f64 - 1.0) / p.free_length() * collisions::mean_approach_flux(t_g, p.mass);
        push(
            Observable::CollisionRate,
            flux,
            "molecular chaos at T_g: (N-1)/F sqrt(T_g/(pi m))",
            false,
        );
        push(
            Observable::CollisionRateFast,
            flux * (-p.mass * fast_speed * fast_speed / (4.0 * t_g)).exp(),
            "molecular chaos at T_g: (N-1)/F sqrt(T_g/(pi m)) exp(-m u0^2/(4 T_g))",
            false,
        );
        push(
            Observable::EnergyFluctuation,
            energy_fluctuation_independent(p.n, GAUSSIAN_KURTOSIS),
            "paper Eq. (enerflut): 2/N (Gaussian reference)",
            false,
        );
    }

    // Equilibrium (or free rods): Maxwellian velocities, exact in equilibrium.
    if steady && (eq || !collisions_active(p)) {
        if eq {
            push(
                Observable::Kurtosis,
                GAUSSIAN_KURTOSIS,
                "Maxwellian velocities",
                true,
            );
        }
        push(
            Observable::EnergyFluctuation,
            energy_fluctuation_independent(p.n, GAUSSIAN_KURTOSIS),
            "paper Eq. (enerflut): 2/N",
            eq,
        );
    }
    if steady && !collisions_active(p) {
        push(
            Observable::StructureFactorK0,
            1.0,
            "ideal gas: independent uniform positions",
            eq,
        );
    }
    if collisions_active(p) && steady {
        push(
            Observable::CollisionRatePaper,
            collision_rate_estimate(p),
            "paper Eq. (tauc): sqrt(T_g/m)/lambda",
            false,
        );
        push(
            Observable::MeanFreeTime,
            p.mean_free_path() * (p.mass / t_g).sqrt(),
            "paper Eq. (tauc): tau_c = lambda sqrt(m/T_g)",
            false,
        );
    }
    if collisions_active(p) {
        push(
            Observable::MeanFreePath,
            p.mean_free_path(),
            "lambda = (L - N sigma)/N, paper Eq. (tauc)",
            true,
        );
        push(
            Observable::PressureTonks,
            tonks_pressure(p.n, p.length, p.sigma, t_b),
            "Tonks, Phys. Rev. 50, 955 (1936), at T_b",
            false,
        );
        push(
            Observable::PressureElasticExact,
            elastic_pressure_finite_n(p),
            "N elastic rods on a ring at T_b",
            eq,
        );
        push(
            Observable::CompressibilityElastic,
            elastic_compressibility(rho, p.sigma, t_b),
            "Tonks: (1 - rho sigma)^2/(rho T_b)",
            false,
        );
        push(
            Observable::StructureFactorK0,
            percus_structure_factor_k0(rho, p.sigma),
            "paper Eq. (sk_elastic) at k = 0: (1 - rho sigma)^2, elastic",
            false,
        );
    }
    push(
        Observable::DiffusionCoefficientFree,
        diffusion_coefficient_free(p),
        "D0 = T_b/(m gamma) (Andersen: T_b/(m nu))",
        true,
    );
    out
}
