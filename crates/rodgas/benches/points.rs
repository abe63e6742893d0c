//! The state points of the issue-5 targets, shared by `benches/engine.rs`
//! and `examples/profile_md.rs` (included by `#[path]` in both).

use rodgas::Params;

/// The paper's dilute point at N rods, L = N, r = 0.6.
pub fn paper(n: usize) -> Params {
    Params {
        n,
        length: n as f64,
        restitution: 0.6,
        ..Params::default()
    }
}

/// The dense, collision-heavy point: N = 160, L = 40, r = 0.6.
pub fn dense() -> Params {
    Params {
        n: 160,
        length: 40.0,
        restitution: 0.6,
        ..Params::default()
    }
}

/// Pure event-driven MD: no friction, no noise, rho sigma = 0.5.
pub fn elastic_md() -> Params {
    Params {
        n: 4096,
        length: 4096.0 * 0.2 / 0.5,
        restitution: 1.0,
        gamma: 0.0,
        bath_temperature: 0.0,
        ..Params::default()
    }
}
