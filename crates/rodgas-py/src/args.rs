//! Keyword arguments -> validated `Params`, `Controls` and `ObserverConfig`.
//!
//! The keywords are the command-line flags in snake_case, taken from the
//! library's parameter table ([`rodgas::params::PARAMETERS`]: `--bath-temperature`
//! is `bath_temperature`, `--guard-tc` is `guard_tc`, the switch
//! `--no-collisions` is `no_collisions=True`), plus `observers` and
//! `no_observers`. Values go to `Params::from_values` and
//! `Controls::from_values`, which validate them once: every error is a
//! `ValueError` carrying the CLI's one-line message.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use rodgas::observe::ObserverConfig;
use rodgas::params::{ParamError, ParamKind, ParamSpec, ParamValue, Section, PARAMETERS};
use rodgas::{Controls, Params};

/// Which keywords a function takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// The state point only (`theory`, `curve`).
    Physics,
    /// The state point and what an engine needs (`Simulation`): the run
    /// controls except [`RUN_ONLY`].
    Engine,
    /// Everything `rodgas run` takes (`run`, `sweep`).
    Run,
}

/// Run controls that only the run loop uses (not a `Simulation`).
pub const RUN_ONLY: [&str; 4] = ["warmup", "time", "blocks", "max_steps"];

/// The keyword of a table entry: its flag in snake_case.
pub fn keyword(spec: &ParamSpec) -> String {
    spec.flag.replace('-', "_")
}

/// The keywords beside the table's: the observer switches of `run`.
pub const OBSERVERS: &str = "observers";
pub const NO_OBSERVERS: &str = "no_observers";

/// Help of the observer keywords (as `rodgas run --help`).
pub fn observers_help() -> String {
    format!(
        "Observers: 'all', 'none', a comma list or a list of {} (the thermodynamic scalars are always measured)",
        ObserverConfig::switch_names().join(", ")
    )
}
pub const NO_OBSERVERS_HELP: &str = "Same as observers='none'";

/// The scope of a table entry.
pub fn scope_of(spec: &ParamSpec) -> Scope {
    match spec.section() {
        Section::Physics => Scope::Physics,
        Section::Controls if RUN_ONLY.contains(&spec.key) => Scope::Run,
        Section::Controls => Scope::Engine,
    }
}

fn in_scope(of: Scope, scope: Scope) -> bool {
    match scope {
        Scope::Physics => of == Scope::Physics,
        Scope::Engine => of != Scope::Run,
        Scope::Run => true,
    }
}

/// The keywords of `scope`, in the order of `rodgas run --help`.
pub fn keywords(scope: Scope) -> Vec<String> {
    let mut out: Vec<String> = PARAMETERS
        .iter()
        .filter(|s| in_scope(scope_of(s), scope))
        .map(keyword)
        .collect();
    if scope == Scope::Run {
        out.extend([OBSERVERS.to_string(), NO_OBSERVERS.to_string()]);
    }
    out
}

/// The keywords `sweep` can vary (as `rodgas sweep`).
pub fn sweepable_keys() -> Vec<String> {
    PARAMETERS
        .iter()
        .filter(|s| s.sweepable)
        .map(keyword)
        .collect()
}

/// A validated state point, run controls and observers.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub params: Params,
    pub controls: Controls,
    pub observers: ObserverConfig,
}

fn bad(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

fn param_error(e: ParamError) -> PyErr {
    bad(e.to_string())
}

fn shown(v: &Bound<'_, PyAny>) -> String {
    match v.cast::<PyString>() {
        Ok(s) => format!("\"{}\"", s.to_string_lossy()),
        Err(_) => v
            .repr()
            .map(|r| r.to_string_lossy().into_owned())
            .unwrap_or_else(|_| "?".into()),
    }
}

/// A Python value as a value of `spec`'s kind: numbers (numpy scalars too)
/// directly, a string as the command line reads it.
pub fn value(spec: &ParamSpec, v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    let wrong = || {
        param_error(ParamError::new(
            spec.key,
            format!("must be {}, got {}", spec.kind.expected(), shown(v)),
        ))
    };
    if let Ok(s) = v.cast::<PyString>() {
        if spec.kind == ParamKind::Bool {
            return Err(wrong());
        }
        return spec.parse(s.to_string_lossy().trim()).map_err(param_error);
    }
    match spec.kind {
        ParamKind::Bool => {
            // The keyword is the switch: True sets the opposite of the default.
            let on = v.cast::<PyBool>().map_err(|_| wrong())?.is_true();
            let default = matches!(spec.default_value(), Some(ParamValue::Bool(true)));
            Ok(ParamValue::Bool(if on { !default } else { default }))
        }
        _ if v.is_instance_of::<PyBool>() => Err(wrong()),
        ParamKind::Count if v.is_instance_of::<PyInt>() => match v.extract::<u64>() {
            Ok(c) => Ok(ParamValue::Count(c)),
            Err(_) => {
                let x: f64 = v.extract().map_err(|_| wrong())?;
                spec.count_from_f64(x).map_err(param_error)
            }
        },
        ParamKind::Count => match v.extract::<u64>() {
            Ok(c) if !v.is_instance_of::<PyFloat>() => Ok(ParamValue::Count(c)),
            _ => {
                let x: f64 = v.extract().map_err(|_| wrong())?;
                spec.count_from_f64(x).map_err(param_error)
            }
        },
        ParamKind::Real => v
            .extract::<f64>()
            .map(ParamValue::Real)
            .map_err(|_| wrong()),
        ParamKind::Bath => Err(wrong()),
    }
}

/// A keyword's value as the CLI shows it in messages (`restitution=1`);
/// the Python repr where it is no value of the keyword's kind.
pub fn display_value(key: &str, v: &Bound<'_, PyAny>) -> String {
    PARAMETERS
        .iter()
        .find(|s| keyword(s) == key)
        .and_then(|s| value(s, v).ok())
        .map_or_else(|| shown(v), |x| x.to_string())
}

/// `observers`: "all", "none", a comma list, or a list of names
/// ([`ObserverConfig::with_observers`]).
fn observers(base: &ObserverConfig, v: &Bound<'_, PyAny>) -> PyResult<ObserverConfig> {
    let list = if let Ok(s) = v.cast::<PyString>() {
        s.to_string_lossy().into_owned()
    } else if v.is_none() {
        "none".to_string()
    } else {
        v.extract::<Vec<String>>()
            .map_err(|_| {
                bad(format!(
                    "observers must be 'all', 'none', a comma list or a list of names, got {}",
                    shown(v)
                ))
            })?
            .join(",")
    };
    base.with_observers(&list).map_err(param_error)
}

/// Read the keywords of `scope` from `kwargs` (missing ones keep the CLI's
/// defaults) and validate them once. `default_observers` is the observer
/// set when `observers` is not given.
pub fn spec(
    kwargs: Option<&Bound<'_, PyDict>>,
    scope: Scope,
    default_observers: &ObserverConfig,
) -> PyResult<Spec> {
    let mut values: Vec<(&'static str, ParamValue)> = Vec::new();
    let mut obs = default_observers.clone();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let name: String = k.extract()?;
            if scope == Scope::Run && name == OBSERVERS {
                obs = observers(&obs, &v)?;
                continue;
            }
            if scope == Scope::Run && name == NO_OBSERVERS {
                let on = v
                    .cast::<PyBool>()
                    .map_err(|_| {
                        bad(format!(
                            "no_observers must be True or False, got {}",
                            shown(&v)
                        ))
                    })?
                    .is_true();
                if on {
                    obs = obs.with_observers("none").map_err(param_error)?;
                }
                continue;
            }
            let Some(spec) = PARAMETERS
                .iter()
                .find(|s| keyword(s) == name && in_scope(scope_of(s), scope))
            else {
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument `{name}` (known: {})",
                    keywords(scope).join(", ")
                )));
            };
            // None keeps the default (dt=None and guard_tc=None: automatic).
            if !v.is_none() {
                values.push((spec.key, value(spec, &v)?));
            }
        }
    }
    let params = Params::from_values(&values).map_err(param_error)?;
    let controls = Controls::from_values(&values, &params).map_err(param_error)?;
    if scope == Scope::Run {
        obs.validate().map_err(|e| bad(format!("observers.{e}")))?;
    }
    Ok(Spec {
        params,
        controls,
        observers: obs,
    })
}
