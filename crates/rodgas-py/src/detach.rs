//! Long Rust work with the GIL released: other Python threads run meanwhile,
//! and the work checks for Ctrl-C (and other signal handlers that raise)
//! every [`CHECK_EVERY`], so that `KeyboardInterrupt` arrives promptly.

use pyo3::prelude::*;
use std::time::{Duration, Instant};

/// How often detached work re-attaches to run Python's signal handlers and
/// the progress callback.
pub const CHECK_EVERY: Duration = Duration::from_millis(50);

/// What detached work calls as it goes (`tick`): signal checks and the
/// optional Python progress callback `callback(done, total)`, each at most
/// every [`CHECK_EVERY`].
pub struct Watch {
    last: Instant,
    callback: Option<Py<PyAny>>,
    /// The first Python exception seen (KeyboardInterrupt, or one raised by
    /// the callback): the work stops and it is raised afterwards.
    pub error: Option<PyErr>,
}

impl Watch {
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        Self {
            last: Instant::now(),
            callback,
            error: None,
        }
    }

    /// Whether to go on; `done` of `total` units of work are finished.
    /// Cheap when called often: it attaches to Python at most every
    /// [`CHECK_EVERY`].
    pub fn tick(&mut self, done: u64, total: u64) -> bool {
        if self.error.is_some() {
            return false;
        }
        if self.last.elapsed() < CHECK_EVERY {
            return true;
        }
        self.last = Instant::now();
        self.check(done, total)
    }

    /// Check signals and call the callback now.
    pub fn check(&mut self, done: u64, total: u64) -> bool {
        let res = Python::attach(|py| -> PyResult<()> {
            py.check_signals()?;
            if let Some(cb) = &self.callback {
                cb.call1(py, (done, total))?;
            }
            Ok(())
        });
        if let Err(e) = res {
            self.error = Some(e);
            return false;
        }
        true
    }

    /// The end of the work: the callback sees the final count once (a bar
    /// reaches 100%) unless the work stopped on an exception.
    pub fn finish(&mut self, done: u64, total: u64) {
        if self.error.is_none() && self.callback.is_some() {
            self.check(done, total);
        }
    }

    /// The exception to raise, if any.
    pub fn into_result(self) -> PyResult<()> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// A progress argument from Python: `None` or a callable `f(done, total)`.
pub fn callback(progress: Option<Bound<'_, PyAny>>) -> PyResult<Option<Py<PyAny>>> {
    match progress {
        None => Ok(None),
        Some(p) if p.is_none() => Ok(None),
        Some(p) if p.is_callable() => Ok(Some(p.unbind())),
        Some(p) => Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "progress must be a callable f(done, total) or None, got {}",
            p.get_type().name()?
        ))),
    }
}
