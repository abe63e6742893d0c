//! Long Rust work with the GIL released: other Python threads run meanwhile,
//! and the work checks for Ctrl-C (and other signal handlers that raise)
//! every [`CHECK_EVERY`], so that `KeyboardInterrupt` arrives promptly. A
//! progress callback that returns False stops the work too (without an
//! exception).

use pyo3::prelude::*;
use pyo3::types::PyBool;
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
    /// Whether the callback returned False: the work stops, no exception.
    pub stopped: bool,
}

impl Watch {
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        Self {
            last: Instant::now(),
            callback,
            error: None,
            stopped: false,
        }
    }

    /// Whether to go on; `done` of `total` units of work are finished.
    /// Cheap when called often: it attaches to Python at most every
    /// [`CHECK_EVERY`].
    pub fn tick(&mut self, done: u64, total: u64) -> bool {
        if self.halted() {
            return false;
        }
        if self.last.elapsed() < CHECK_EVERY {
            return true;
        }
        self.last = Instant::now();
        self.check(done, total)
    }

    /// Check signals and call the callback now; whether to go on.
    pub fn check(&mut self, done: u64, total: u64) -> bool {
        let res = Python::attach(|py| -> PyResult<bool> {
            py.check_signals()?;
            if let Some(cb) = &self.callback {
                let r = cb.call1(py, (done, total))?;
                let r = r.bind(py);
                let stop = r.is_instance_of::<PyBool>() && !r.is_truthy()?;
                return Ok(!stop);
            }
            Ok(true)
        });
        match res {
            Ok(go_on) => {
                self.stopped |= !go_on;
                go_on
            }
            Err(e) => {
                self.error = Some(e);
                false
            }
        }
    }

    /// Whether the work is to stop: an exception, or the callback returned False.
    pub fn halted(&self) -> bool {
        self.error.is_some() || self.stopped
    }

    /// The end of the work: the callback sees the final count once (a bar
    /// reaches 100%) unless the work was stopped.
    pub fn finish(&mut self, done: u64, total: u64) {
        if !self.halted() && self.callback.is_some() {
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

/// A progress argument from Python: `None` or a callable `f(done, total)`
/// (returning False stops the work).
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
