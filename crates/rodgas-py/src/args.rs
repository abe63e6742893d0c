//! Keyword arguments -> validated `Params`, `Controls` and `ObserverConfig`.
//!
//! The keywords are the CLI flags in snake_case (`bath_temperature`,
//! `guard_tc`, `no_collisions`, ...), with the CLI's defaults, and every
//! error is a `ValueError` carrying the CLI's one-line message.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use rodgas::observe::ObserverConfig;
use rodgas::{BathKind, Controls, Params};

/// Which keywords a function takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// The state point only (`theory`).
    Physics,
    /// The state point and what an engine needs (`Simulation`): dt, seed, the guard.
    Engine,
    /// Everything `rodgas run` takes (`run`, `sweep`).
    Run,
}

/// How a keyword's value is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Count,
    Real,
    Bath,
    Flag,
    Observers,
}

/// One keyword: its name, kind, the smallest scope that takes it, its unit
/// and its help (the CLI's).
pub struct Key {
    pub name: &'static str,
    pub sweepable: bool,
    pub kind: Kind,
    pub scope: Scope,
    pub unit: &'static str,
    pub help: &'static str,
}

const fn key(
    name: &'static str,
    sweepable: bool,
    kind: Kind,
    scope: Scope,
    unit: &'static str,
    help: &'static str,
) -> Key {
    Key {
        name,
        sweepable,
        kind,
        scope,
        unit,
        help,
    }
}

use Kind::*;
use Scope::{Engine as E, Physics as P, Run as R};

/// Every keyword, in the order of `rodgas run --help`.
pub const KEYS: &[Key] = &[
    key("n", true, Count, P, "", "Number of rods N"),
    key("length", true, Real, P, "length", "Ring circumference L"),
    key("density", true, Real, P, "1/length", "Number density rho = N/L: sets L = N/rho (instead of length)"),
    key("sigma", true, Real, P, "length", "Rod length sigma"),
    key("mass", true, Real, P, "mass", "Rod mass m"),
    key("restitution", true, Real, P, "", "Coefficient of restitution r in [0, 1]"),
    key("gamma", true, Real, P, "1/time", "Bath friction gamma"),
    key("bath_temperature", true, Real, P, "energy", "Bath temperature T_b"),
    key("bath", false, Bath, P, "", "Bath: kramers (the paper's), andersen or kicks"),
    key("andersen_rate", true, Real, P, "1/time", "Andersen redraw rate nu per rod (with bath='andersen')"),
    key("no_collisions", false, Flag, P, "", "Free rods: collisions off (rods pass through each other)"),
    key("dt", true, Real, E, "time", "Bath step tau (default: automatic from the state point)"),
    key("warmup", false, Real, R, "time", "Warm-up time before measuring"),
    key("time", false, Real, R, "time", "Production (measured) time"),
    key("seed", false, Count, E, "", "Master seed"),
    key("blocks", false, Count, R, "", "Number of blocks for the block-averaged errors (>= 4)"),
    key("guard_tc", false, Real, E, "time", "TC collapse-guard contact time t_c (default: 1e-6 lambda sqrt(m/T_b))"),
    key("max_events_per_step", false, Count, E, "", "Hard cap on events in one bath step (an error beyond it)"),
    key("observers", false, Observers, R, "", "Observers: 'all', 'none', or a list / comma list of velocity_pdf, spacing_pdf, collision_time_pdf, structure_factor, velocity_structure, msd (the thermodynamic scalars are always measured)"),
    key("no_observers", false, Flag, R, "", "Same as observers='none'"),
];

/// The keywords `sweep` can vary (as `rodgas sweep`).
pub fn sweepable_keys() -> Vec<&'static str> {
    KEYS.iter().filter(|k| k.sweepable).map(|k| k.name).collect()
}

/// A keyword's value as the CLI shows it in messages (`restitution=1`,
/// `n=40`); the Python repr where it is no number.
pub fn display_value(key: &str, v: &Bound<'_, PyAny>) -> String {
    let kind = KEYS.iter().find(|k| k.name == key).map(|k| k.kind);
    match kind {
        Some(Kind::Count) => count(key, v).map(|c| c.to_string()),
        Some(Kind::Real) => real(key, v).map(|x| x.to_string()),
        _ => Err(bad("")),
    }
    .unwrap_or_else(|_| shown(v))
}

fn in_scope(k: &Key, scope: Scope) -> bool {
    match scope {
        Scope::Physics => k.scope == Scope::Physics,
        Scope::Engine => k.scope != Scope::Run,
        Scope::Run => true,
    }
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

fn shown(v: &Bound<'_, PyAny>) -> String {
    match v.cast::<PyString>() {
        Ok(s) => format!("\"{}\"", s.to_string_lossy()),
        Err(_) => v
            .repr()
            .map(|r| r.to_string_lossy().into_owned())
            .unwrap_or_else(|_| "?".into()),
    }
}

/// A real number: a Python int or float (numpy scalars too) or, as on the
/// command line, a string holding one.
fn real(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(bad(format!("{key} must be a number, got {}", shown(v))));
    }
    if let Ok(s) = v.cast::<PyString>() {
        let s = s.to_string_lossy();
        return s
            .trim()
            .parse::<f64>()
            .map_err(|_| bad(format!("{key} must be a number, got \"{s}\"")));
    }
    v.extract::<f64>()
        .map_err(|_| bad(format!("{key} must be a number, got {}", shown(v))))
}

/// A whole number >= 0 (an integral float such as 40.0 is accepted, as the
/// CLI accepts `--n 40.0`).
fn count(key: &str, v: &Bound<'_, PyAny>) -> PyResult<u64> {
    let rule = || {
        bad(format!(
            "{key} must be a whole number >= 0, got {}",
            shown(v)
        ))
    };
    if v.is_instance_of::<PyBool>() {
        return Err(rule());
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<u64>().map_err(|_| rule());
    }
    let x = if v.is_instance_of::<PyFloat>() || v.cast::<PyString>().is_ok() {
        real(key, v).map_err(|_| rule())?
    } else {
        match v.extract::<u64>() {
            Ok(c) => return Ok(c),
            Err(_) => v.extract::<f64>().map_err(|_| rule())?,
        }
    };
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 1.8e19 {
        Ok(x as u64)
    } else {
        Err(bad(format!("{key} must be a whole number >= 0, got {x}")))
    }
}

fn flag(key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    v.cast::<PyBool>()
        .map(|b| b.is_true())
        .map_err(|_| bad(format!("{key} must be True or False, got {}", shown(v))))
}

fn bath(v: &Bound<'_, PyAny>) -> PyResult<BathKind> {
    let rule = || {
        bad(format!(
            "bath must be one of kramers, andersen, kicks, got {}",
            shown(v)
        ))
    };
    let s = v.cast::<PyString>().map_err(|_| rule())?.to_string_lossy();
    match s.to_ascii_lowercase().as_str() {
        "kramers" => Ok(BathKind::Kramers),
        "andersen" => Ok(BathKind::Andersen),
        "kicks" => Ok(BathKind::Kicks),
        _ => Err(rule()),
    }
}

/// The observer switches: the boolean fields of `ObserverConfig`.
pub fn observer_names() -> Vec<String> {
    let v = serde_json::to_value(ObserverConfig::all()).expect("ObserverConfig serialises");
    v.as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, v)| v.is_boolean())
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default()
}

/// `observers`: "all", "none", a comma list, or a list of names.
fn observers(base: &ObserverConfig, v: &Bound<'_, PyAny>) -> PyResult<ObserverConfig> {
    let names = observer_names();
    let on: Vec<String> = if let Ok(s) = v.cast::<PyString>() {
        let s = s.to_string_lossy();
        match s.trim() {
            "all" => names.clone(),
            "none" | "" => vec![],
            list => list
                .split(',')
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty())
                .collect(),
        }
    } else if v.is_none() {
        vec![]
    } else {
        v.extract::<Vec<String>>().map_err(|_| {
            bad(format!(
                "observers must be 'all', 'none', a comma list or a list of names, got {}",
                shown(v)
            ))
        })?
    };
    for name in &on {
        if !names.contains(name) {
            return Err(bad(format!(
                "observers has no observer `{name}` (expected all, none or a comma list of: {})",
                names.join(", ")
            )));
        }
    }
    let mut json = serde_json::to_value(base).expect("ObserverConfig serialises");
    let obj = json.as_object_mut().expect("ObserverConfig is a struct");
    for name in &names {
        obj.insert(name.clone(), serde_json::Value::Bool(on.contains(name)));
    }
    serde_json::from_value(json).map_err(|e| bad(format!("observers {e}")))
}

/// Read the keywords of `scope` from `kwargs` (missing ones keep the CLI's
/// defaults) and validate them once. `default_observers` is the observer
/// set when `observers` is not given.
pub fn spec(
    kwargs: Option<&Bound<'_, PyDict>>,
    scope: Scope,
    default_observers: &ObserverConfig,
) -> PyResult<Spec> {
    let mut p = Params::default();
    let mut c = Controls::default();
    let mut obs = default_observers.clone();
    let (mut length, mut density) = (None, None);
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let name: String = k.extract()?;
            let Some(key) = KEYS.iter().find(|x| x.name == name && in_scope(x, scope)) else {
                let known: Vec<&str> = KEYS
                    .iter()
                    .filter(|x| in_scope(x, scope))
                    .map(|x| x.name)
                    .collect();
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument `{name}` (known: {})",
                    known.join(", ")
                )));
            };
            let k = key.name;
            match k {
                "n" => {
                    let n = count(k, &v)?;
                    p.n = usize::try_from(n)
                        .map_err(|_| bad(format!("n must be <= {}, got {n}", usize::MAX)))?;
                }
                "length" => length = Some(real(k, &v)?),
                "density" => density = Some(real(k, &v)?),
                "sigma" => p.sigma = real(k, &v)?,
                "mass" => p.mass = real(k, &v)?,
                "restitution" => p.restitution = real(k, &v)?,
                "gamma" => p.gamma = real(k, &v)?,
                "bath_temperature" => p.bath_temperature = real(k, &v)?,
                "bath" => p.bath = bath(&v)?,
                "andersen_rate" => p.andersen_rate = real(k, &v)?,
                "no_collisions" => p.collisions = !flag(k, &v)?,
                "dt" => {
                    c.dt = if v.is_none() {
                        None
                    } else {
                        Some(real(k, &v)?)
                    }
                }
                "warmup" => c.warmup = real(k, &v)?,
                "time" => c.time = real(k, &v)?,
                "seed" => c.seed = count(k, &v)?,
                "blocks" => c.blocks = usize::try_from(count(k, &v)?).unwrap_or(usize::MAX),
                "guard_tc" => {
                    c.guard.tc = if v.is_none() {
                        None
                    } else {
                        Some(real("guard.tc", &v)?)
                    }
                }
                "max_events_per_step" => {
                    c.guard.max_events_per_step = count("guard.max_events_per_step", &v)?
                }
                "observers" => obs = observers(&obs, &v)?,
                "no_observers" => {
                    if flag(k, &v)? {
                        obs = observers(&obs, &PyString::new(v.py(), "none"))?
                    }
                }
                _ => unreachable!("every key is handled"),
            }
        }
    }
    match (length, density) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "density conflicts with length: give one of them (L = N/density)",
            ))
        }
        (Some(l), None) => p.length = l,
        (None, Some(rho)) => {
            if !(rho.is_finite() && rho > 0.0) {
                return Err(bad(format!(
                    "density must be a finite number > 0, got {rho}"
                )));
            }
            p.length = p.n as f64 / rho;
        }
        (None, None) => {}
    }
    p.validate().map_err(|e| bad(e.to_string()))?;
    if scope != Scope::Physics {
        rodgas::run::layout(&p, &c).map_err(|e| bad(e.to_string()))?;
    }
    if scope == Scope::Run {
        obs.validate().map_err(|e| bad(format!("observers.{e}")))?;
    }
    Ok(Spec {
        params: p,
        controls: c,
        observers: obs,
    })
}
