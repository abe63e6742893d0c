//! `rodgas.Simulation`: one system stepped from Python, for observables
//! written in a notebook loop.

use crate::args::{self, Scope};
use crate::convert::to_py;
use crate::detach::{self, Watch};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rodgas::observe::ObserverConfig;
use rodgas::{Engine, Params};

/// An engine error as a Python exception: bad parameters are `ValueError`,
/// a collapse that exceeded the event cap is `RuntimeError`.
pub fn engine_error(e: rodgas::EngineError) -> PyErr {
    match e {
        rodgas::EngineError::Param(p) => PyValueError::new_err(p.to_string()),
        other => pyo3::exceptions::PyRuntimeError::new_err(other.to_string()),
    }
}

/// One system of rods on a ring, advanced bath step by bath step.
///
/// Keyword arguments are those of `rodgas.run` that concern the dynamics
/// (the state point, dt, seed, guard_tc, max_events_per_step). The system
/// starts, like `rodgas.run`, in an equilibrium hard-rod configuration with
/// Maxwellian velocities drawn from the seed, so that stepping a Simulation
/// through the warm-up and production of `run` with the same arguments
/// visits the same states (bit for bit; at r = 1 an observer that records
/// collisions switches `run`'s engine from the ghost ordering to the event
/// loop, the same states to rounding).
#[pyclass(module = "rodgas._rodgas", subclass)]
pub struct Simulation {
    engine: Engine,
    params: Params,
}

impl Simulation {
    /// Take `k` bath steps with the GIL released, stopping early (and
    /// raising) on Ctrl-C. Returns the steps taken.
    fn run_steps(&mut self, py: Python<'_>, k: u64, progress: Option<Py<PyAny>>) -> PyResult<u64> {
        let engine = &mut self.engine;
        let (taken, watch, err) = py.detach(move || {
            let mut watch = Watch::new(progress);
            let mut taken = 0u64;
            while taken < k {
                if let Err(e) = engine.step() {
                    return (taken, watch, Some(e));
                }
                taken += 1;
                if !watch.tick(taken, k) {
                    break;
                }
            }
            watch.finish(taken, k);
            (taken, watch, None)
        });
        if let Some(e) = err {
            return Err(engine_error(e));
        }
        watch.into_result()?;
        Ok(taken)
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let spec = args::spec(kwargs, Scope::Engine, &ObserverConfig::scalars_only())?;
        rodgas::budget::check_engine_memory(&spec.params, None)
            .map_err(|e| engine_error(e.into()))?;
        let engine = Engine::new(&spec.params, &spec.controls).map_err(engine_error)?;
        Ok(Self {
            engine,
            params: spec.params,
        })
    }

    /// Take `k` bath steps (default 1). The GIL is released meanwhile;
    /// Ctrl-C raises KeyboardInterrupt within a fraction of a second (the
    /// steps already taken stay taken). `progress`: None or a callable
    /// `f(done, k)` called every 50 ms or so.
    #[pyo3(signature = (k = 1, progress = None))]
    fn step(&mut self, py: Python<'_>, k: u64, progress: Option<Bound<'_, PyAny>>) -> PyResult<()> {
        let cb = detach::callback(progress)?;
        self.run_steps(py, k, cb).map(|_| ())
    }

    /// Advance by `time` [time]: round(time / dt) bath steps, as the run
    /// loop rounds its warm-up. Returns the number of steps taken.
    #[pyo3(signature = (time, progress = None))]
    fn advance(
        &mut self,
        py: Python<'_>,
        time: f64,
        progress: Option<Bound<'_, PyAny>>,
    ) -> PyResult<u64> {
        if !(time.is_finite() && time >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "time must be a finite number >= 0, got {time}"
            )));
        }
        let steps = (time / self.engine.dt()).round();
        if steps > 1e15 {
            return Err(PyValueError::new_err(format!(
                "time must be at most 1e15 bath steps, got time/dt = {steps:e}"
            )));
        }
        let cb = detach::callback(progress)?;
        self.run_steps(py, steps as u64, cb)
    }

    /// Unwrapped rod centres x_i [length], in label order (= spatial order
    /// around the ring), float64 array of shape (N,). A copy.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.engine.state().x)
    }

    /// Rod centres wrapped into [0, L) [length], float64 array of shape (N,).
    #[getter]
    fn wrapped_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.engine.state();
        let w: Vec<f64> = (0..s.n()).map(|i| s.wrapped(i)).collect();
        PyArray1::from_vec(py, w)
    }

    /// Velocities v_i [length/time], float64 array of shape (N,). A copy.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.engine.state().v)
    }

    /// Simulated time since the start [time].
    #[getter]
    fn time(&self) -> f64 {
        self.engine.state().time
    }

    /// The bath step tau in use [time].
    #[getter]
    fn dt(&self) -> f64 {
        self.engine.dt()
    }

    /// Number of rods N.
    #[getter]
    fn n(&self) -> usize {
        self.params.n
    }

    /// The engine's counters (steps, collisions, fast_collisions,
    /// guard_triggers, ...), as in summary.json's "counters".
    #[getter]
    fn counters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.engine.counters())
    }

    /// The state point, as in summary.json's "params".
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.params)
    }

    fn __repr__(&self) -> String {
        let p = &self.params;
        format!(
            "Simulation(n={}, length={}, restitution={}, bath={:?}, dt={}, time={}, steps={})",
            p.n,
            p.length,
            p.restitution,
            p.bath.name(),
            self.engine.dt(),
            self.engine.state().time,
            self.engine.counters().steps
        )
    }
}
