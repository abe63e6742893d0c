//! The statistical check shared by the physics tests (`tests/elastic.rs`,
//! `tests/edges.rs`).

use rodgas::Estimate;

/// |value - expected| < 6 stderr and < `rel` relative (HOOMD's
/// assert_close); the standard error must be positive and finite.
pub fn assert_close(name: &str, e: Estimate, expected: f64, rel: f64) {
    let z = e.z(expected);
    eprintln!(
        "{name}: {:.6e} ± {:.3e} vs {expected:.6e} (z = {z:.2})",
        e.mean, e.stderr
    );
    assert!(
        e.stderr > 0.0 && e.stderr.is_finite(),
        "{name}: bad stderr {}",
        e.stderr
    );
    assert!(
        z.abs() < 6.0,
        "{name}: {} ± {} vs {expected}, z = {z}",
        e.mean,
        e.stderr
    );
    assert!(
        ((e.mean - expected) / expected).abs() < rel,
        "{name}: {} vs {expected}: relative error above {rel}",
        e.mean
    );
}
