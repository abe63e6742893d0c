//! What the physics tests (`tests/elastic.rs`, `tests/edges.rs`) share:
//! the thermodynamic scalars of a run and the statistical check.

use rodgas::observe::{Observer, Thermo};
use rodgas::results::Observable;
use rodgas::run::{self, RunOutcome};
use rodgas::{Controls, Estimate, Params};

/// Run with the Thermo observer only: the outcome, and its scalars by name.
pub fn scalars(p: &Params, c: &Controls) -> (RunOutcome, impl Fn(Observable) -> Estimate) {
    let layout = run::layout(p, c).unwrap();
    let mut thermo = Thermo::new(&layout);
    let out = run::run(p, c, &mut [&mut thermo as &mut dyn Observer], |_| true).unwrap();
    let o = out.clone();
    (out, move |k: Observable| {
        o.get(k).unwrap_or_else(|| panic!("no {k}"))
    })
}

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
