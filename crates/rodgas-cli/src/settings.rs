//! Raw settings and their resolution into validated configuration.
//!
//! Two stages, as in ripgrep: the flags and the TOML file are first gathered
//! as *raw* text or TOML values keyed by their snake_case name
//! ([`Settings`]); only then are they parsed, checked and turned into a
//! validated [`Spec`] (`Params`, `Controls`, `ObserverConfig`). Every error
//! names the parameter and the rule it breaks, on one line.
//!
//! Precedence: built-in defaults < `--config FILE.toml` < flags.
//!
//! A value may be a single number, a comma list (`10,20,40`) or an inclusive
//! range `start:stop:count` (`0.6:1.0:5` gives 0.6, 0.7, 0.8, 0.9, 1.0;
//! append `:log` for geometric spacing). Lists and ranges are only accepted by
//! `rodgas sweep`, on one parameter. Range values are rounded to 12
//! significant digits (so 0.6:1.0:5 gives exactly 0.7, not 0.7000000000000001);
//! values of `n` are rounded to the nearest whole number.

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use rodgas::observe::ObserverConfig;
use rodgas::{BathKind, Controls, Params};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The physics flags (shared by `run`, `sweep` and `theory`). Values are kept
/// as text here and parsed in [`Settings::resolve`], so that lists and ranges
/// work for `sweep` and every error message is ours.
#[derive(Args, Debug, Clone, Default)]
pub struct PhysicsArgs {
    /// TOML file with the same keys as the flags (snake_case: n, length,
    /// sigma, ..., [observers], [guard]); flags override it.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Number of rods N [default: 40].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub n: Option<String>,
    /// Ring circumference L [length] [default: 40].
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub length: Option<String>,
    /// Number density rho = N/L [1/length]: sets L = N/rho (instead of --length).
    #[arg(long, value_name = "RHO", allow_hyphen_values = true)]
    pub density: Option<String>,
    /// Rod length sigma [length] [default: 0.2].
    #[arg(long, value_name = "SIGMA", allow_hyphen_values = true)]
    pub sigma: Option<String>,
    /// Rod mass m [mass] [default: 1].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub mass: Option<String>,
    /// Coefficient of restitution r in [0, 1] [default: 0.6].
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub restitution: Option<String>,
    /// Bath friction gamma [1/time] [default: 0.2].
    #[arg(long, value_name = "GAMMA", allow_hyphen_values = true)]
    pub gamma: Option<String>,
    /// Bath temperature T_b [energy] [default: 1].
    #[arg(long, value_name = "T_B", allow_hyphen_values = true)]
    pub bath_temperature: Option<String>,
    /// Bath: kramers (the paper's), andersen or kicks [default: kramers].
    #[arg(long, value_name = "KIND")]
    pub bath: Option<String>,
    /// Andersen redraw rate nu per rod [1/time] (with --bath andersen) [default: 1].
    #[arg(long, value_name = "NU", allow_hyphen_values = true)]
    pub andersen_rate: Option<String>,
    /// Free rods: collisions off (rods pass through each other).
    #[arg(long)]
    pub no_collisions: bool,
}

/// The run controls and observer switches (shared by `run` and `sweep`).
#[derive(Args, Debug, Clone, Default)]
pub struct ControlArgs {
    /// Bath step tau [time] [default: automatic from the state point].
    #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Warm-up time before measuring [time] [default: 500].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub warmup: Option<String>,
    /// Production (measured) time [time] [default: 5000].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub time: Option<String>,
    /// Master seed [default: 1].
    #[arg(long, value_name = "SEED", allow_hyphen_values = true)]
    pub seed: Option<String>,
    /// Number of blocks for the block-averaged errors (>= 4) [default: 32].
    #[arg(long, value_name = "B", allow_hyphen_values = true)]
    pub blocks: Option<String>,
    /// TC collapse-guard contact time t_c [time] [default: 1e-6 lambda sqrt(m/T_b)].
    #[arg(long, value_name = "TC", allow_hyphen_values = true)]
    pub guard_tc: Option<String>,
    /// Hard cap on events in one bath step (an error beyond it) [default: 5e7].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub max_events_per_step: Option<String>,
    /// Observers: all, none, or a comma list (velocity_pdf, spacing_pdf,
    /// collision_time_pdf, structure_factor, velocity_structure, msd). The
    /// thermodynamic scalars are always measured. Their settings are keys of
    /// the [observers] table of --config (bins, ranges, sampling in bath
    /// steps; sampling defaults from the mean free time tau_c: snapshots
    /// every tau_c/4, S(k) every 2 tau_c or more, MSD every step
    /// (msd_every = 1) with time origins msd_origin_every = min(tau_c,
    /// 1/gamma)/20 apart at short lags).
    /// [default: all for run, none for sweep]
    #[arg(long, value_name = "LIST", conflicts_with = "no_observers")]
    pub observers: Option<String>,
    /// Same as --observers none.
    #[arg(long)]
    pub no_observers: bool,
}

/// How a value is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// A whole number >= 0.
    Count,
    /// A real number (checked for finiteness etc. by the library).
    Real,
    /// A bath name.
    Bath,
    /// true/false.
    Bool,
}

/// Every key a config file (and the flags) may set, with its kind and whether
/// `sweep` may vary it.
const KEYS: &[(&str, Kind, bool)] = &[
    ("n", Kind::Count, true),
    ("length", Kind::Real, true),
    ("density", Kind::Real, true),
    ("sigma", Kind::Real, true),
    ("mass", Kind::Real, true),
    ("restitution", Kind::Real, true),
    ("gamma", Kind::Real, true),
    ("bath_temperature", Kind::Real, true),
    ("bath", Kind::Bath, false),
    ("andersen_rate", Kind::Real, true),
    ("collisions", Kind::Bool, false),
    ("dt", Kind::Real, true),
    ("warmup", Kind::Real, false),
    ("time", Kind::Real, false),
    ("seed", Kind::Count, false),
    ("blocks", Kind::Count, false),
    ("guard.tc", Kind::Real, false),
    ("guard.max_events_per_step", Kind::Count, false),
];

fn kind_of(key: &str) -> Option<(Kind, bool)> {
    KEYS.iter()
        .find(|(k, _, _)| *k == key)
        .map(|&(_, kind, sweep)| (kind, sweep))
}

/// The keys `sweep` can vary.
pub fn sweepable_keys() -> Vec<&'static str> {
    KEYS.iter().filter(|k| k.2).map(|k| k.0).collect()
}

/// A raw value and where it came from (for messages).
#[derive(Debug, Clone)]
enum RawValue {
    Text(String),
    Toml(toml::Value),
}

#[derive(Debug, Clone)]
struct Raw {
    value: RawValue,
    /// "" for a flag, " (in FILE)" for a config file.
    origin: String,
}

/// A parsed value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Count(u64),
    Real(f64),
    Bath(BathKind),
    Bool(bool),
}

impl Value {
    fn real(self) -> f64 {
        match self {
            Value::Count(c) => c as f64,
            Value::Real(x) => x,
            _ => f64::NAN,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Count(c) => write!(f, "{c}"),
            Value::Real(x) => write!(f, "{x}"),
            Value::Bath(b) => write!(f, "{}", b.name()),
            Value::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// A validated single state point with its run controls and observers.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub params: Params,
    pub controls: Controls,
    pub observers: ObserverConfig,
}

/// Settings gathered from a config file and the flags, not yet checked.
#[derive(Debug, Clone, Default)]
pub struct Settings {
    values: BTreeMap<&'static str, Raw>,
    observers_table: Option<(toml::Table, String)>,
    observers_flag: Option<String>,
}

fn static_key(key: &str) -> &'static str {
    KEYS.iter().find(|k| k.0 == key).map(|k| k.0).unwrap()
}

impl Settings {
    /// Gather the config file (if any), then the flags on top.
    pub fn gather(physics: &PhysicsArgs, controls: Option<&ControlArgs>) -> Result<Self> {
        let mut s = match &physics.config {
            Some(path) => Self::from_file(path)?,
            None => Self::default(),
        };
        let mut flag = |key: &str, v: &Option<String>| {
            if let Some(text) = v {
                s.values.insert(
                    static_key(key),
                    Raw {
                        value: RawValue::Text(text.clone()),
                        origin: String::new(),
                    },
                );
            }
        };
        flag("n", &physics.n);
        flag("length", &physics.length);
        flag("density", &physics.density);
        flag("sigma", &physics.sigma);
        flag("mass", &physics.mass);
        flag("restitution", &physics.restitution);
        flag("gamma", &physics.gamma);
        flag("bath_temperature", &physics.bath_temperature);
        flag("bath", &physics.bath);
        flag("andersen_rate", &physics.andersen_rate);
        if physics.no_collisions {
            flag("collisions", &Some("false".into()));
        }
        if let Some(c) = controls {
            flag("dt", &c.dt);
            flag("warmup", &c.warmup);
            flag("time", &c.time);
            flag("seed", &c.seed);
            flag("blocks", &c.blocks);
            flag("guard.tc", &c.guard_tc);
            flag("guard.max_events_per_step", &c.max_events_per_step);
            if c.no_observers {
                s.observers_flag = Some("none".into());
            } else if let Some(o) = &c.observers {
                s.observers_flag = Some(o.clone());
            }
        }
        Ok(s)
    }

    /// Read a TOML config file. Unknown keys are errors that name the key.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("config cannot read {}", path.display()))?;
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            let msg = e.message().replace('\n', " ");
            match line {
                Some(l) => anyhow!("config {} line {l}: {msg}", path.display()),
                None => anyhow!("config {}: {msg}", path.display()),
            }
        })?;
        let origin = format!(" (in {})", path.display());
        let mut s = Self::default();
        let known = || {
            let mut k: Vec<&str> = KEYS
                .iter()
                .map(|k| k.0)
                .filter(|k| !k.starts_with("guard."))
                .collect();
            k.extend(["[observers]", "[guard]"]);
            k.join(", ")
        };
        for (key, value) in table {
            match key.as_str() {
                "observers" => match value {
                    toml::Value::Table(t) => s.observers_table = Some((t, origin.clone())),
                    _ => bail!("observers must be a table ([observers]){origin}"),
                },
                "guard" => {
                    let toml::Value::Table(t) = value else {
                        bail!("guard must be a table ([guard]){origin}");
                    };
                    for (gk, gv) in t {
                        let full = format!("guard.{gk}");
                        if kind_of(&full).is_none() {
                            bail!(
                                "config key `{full}` is unknown{origin} (known keys in [guard]: tc, max_events_per_step)"
                            );
                        }
                        s.values.insert(
                            static_key(&full),
                            Raw {
                                value: RawValue::Toml(gv),
                                origin: origin.clone(),
                            },
                        );
                    }
                }
                k if kind_of(k).is_some() && !k.starts_with("guard.") => {
                    s.values.insert(
                        static_key(k),
                        Raw {
                            value: RawValue::Toml(value),
                            origin: origin.clone(),
                        },
                    );
                }
                k => bail!(
                    "config key `{k}` is unknown{origin} (known keys: {})",
                    known()
                ),
            }
        }
        Ok(s)
    }

    /// All values given for `key` (one, or several for a list or range).
    pub fn values(&self, key: &str) -> Result<Option<Vec<Value>>> {
        let Some(raw) = self.values.get(key) else {
            return Ok(None);
        };
        let (kind, _) = kind_of(key).expect("known key");
        parse_values(key, kind, raw).map(Some)
    }

    /// The single value of `key`; a list here is an error.
    pub fn single(&self, key: &str) -> Result<Option<Value>> {
        match self.values(key)? {
            None => Ok(None),
            Some(v) if v.len() == 1 => Ok(Some(v[0])),
            Some(v) => bail!(
                "{key} takes one value here, got {} (lists and ranges vary a parameter in `rodgas sweep`, one parameter at a time)",
                v.len()
            ),
        }
    }

    /// Keys given with more than one value, in the order of [`KEYS`].
    pub fn listed_keys(&self) -> Result<Vec<&'static str>> {
        let mut out = Vec::new();
        for &(key, _, _) in KEYS {
            if let Some(v) = self.values(key)? {
                if v.len() > 1 || self.is_list_syntax(key) {
                    out.push(key);
                }
            }
        }
        Ok(out)
    }

    fn is_list_syntax(&self, key: &str) -> bool {
        match self.values.get(key).map(|r| &r.value) {
            Some(RawValue::Text(t)) => t.contains(',') || t.contains(':'),
            Some(RawValue::Toml(toml::Value::Array(_))) => true,
            Some(RawValue::Toml(toml::Value::String(t))) => t.contains(',') || t.contains(':'),
            _ => false,
        }
    }

    /// Whether anything at all was set (by a file or a flag).
    pub fn any(&self) -> bool {
        !self.values.is_empty() || self.observers_table.is_some() || self.observers_flag.is_some()
    }

    /// Whether `key` was given at all.
    pub fn has(&self, key: &str) -> bool {
        self.values.contains_key(key)
    }

    /// Resolve into a validated state point. `overrides` replace single
    /// values (a sweep's point); `default_observers` is the subcommand's
    /// default observer set.
    pub fn resolve(
        &self,
        overrides: &[(&str, Value)],
        default_observers: &ObserverConfig,
    ) -> Result<Spec> {
        let params = self.params(overrides)?;
        let controls = self.controls(overrides)?;
        rodgas::run::layout(&params, &controls)?;
        let observers = self.observers(default_observers)?;
        Ok(Spec {
            params,
            controls,
            observers,
        })
    }

    fn get(&self, overrides: &[(&str, Value)], key: &str) -> Result<Option<Value>> {
        if let Some((_, v)) = overrides.iter().find(|(k, _)| *k == key) {
            return Ok(Some(*v));
        }
        self.single(key)
    }

    /// The validated physics (only): for `theory`.
    pub fn params(&self, overrides: &[(&str, Value)]) -> Result<Params> {
        let mut p = Params::default();
        let real =
            |key: &str| -> Result<Option<f64>> { Ok(self.get(overrides, key)?.map(Value::real)) };
        if let Some(Value::Count(n)) = self.get(overrides, "n")? {
            p.n =
                usize::try_from(n).map_err(|_| anyhow!("n must be <= {}, got {n}", usize::MAX))?;
        }
        match (real("length")?, real("density")?) {
            (Some(_), Some(_)) => {
                bail!("density conflicts with length: give one of them (L = N/density)")
            }
            (Some(l), None) => p.length = l,
            (None, Some(rho)) => {
                if !(rho.is_finite() && rho > 0.0) {
                    bail!("density must be a finite number > 0, got {rho}");
                }
                p.length = p.n as f64 / rho;
            }
            (None, None) => {}
        }
        if let Some(x) = real("sigma")? {
            p.sigma = x;
        }
        if let Some(x) = real("mass")? {
            p.mass = x;
        }
        if let Some(x) = real("restitution")? {
            p.restitution = x;
        }
        if let Some(x) = real("gamma")? {
            p.gamma = x;
        }
        if let Some(x) = real("bath_temperature")? {
            p.bath_temperature = x;
        }
        if let Some(Value::Bath(b)) = self.get(overrides, "bath")? {
            p.bath = b;
        }
        if let Some(x) = real("andersen_rate")? {
            p.andersen_rate = x;
        }
        if let Some(Value::Bool(b)) = self.get(overrides, "collisions")? {
            p.collisions = b;
        }
        p.validate()?;
        Ok(p)
    }

    fn controls(&self, overrides: &[(&str, Value)]) -> Result<Controls> {
        let mut c = Controls::default();
        let get = |key: &str| self.get(overrides, key);
        if let Some(v) = get("dt")? {
            c.dt = Some(v.real());
        }
        if let Some(v) = get("warmup")? {
            c.warmup = v.real();
        }
        if let Some(v) = get("time")? {
            c.time = v.real();
        }
        if let Some(Value::Count(s)) = get("seed")? {
            c.seed = s;
        }
        if let Some(Value::Count(b)) = get("blocks")? {
            c.blocks = usize::try_from(b).unwrap_or(usize::MAX);
        }
        if let Some(v) = get("guard.tc")? {
            c.guard.tc = Some(v.real());
        }
        if let Some(Value::Count(k)) = get("guard.max_events_per_step")? {
            c.guard.max_events_per_step = k;
        }
        Ok(c)
    }

    fn observers(&self, base: &ObserverConfig) -> Result<ObserverConfig> {
        let mut cfg = base.clone();
        if let Some((table, origin)) = &self.observers_table {
            cfg = overlay_observers(&cfg, table, origin)?;
        }
        if let Some(list) = &self.observers_flag {
            cfg = switch_observers(&cfg, list)?;
        }
        crate::point::validate_observers(&cfg)?;
        Ok(cfg)
    }
}

/// The names of the observer switches: the boolean fields of `ObserverConfig`.
pub fn observer_names(cfg: &ObserverConfig) -> Vec<String> {
    let v = serde_json::to_value(cfg).expect("ObserverConfig serialises");
    v.as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, v)| v.is_boolean())
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default()
}

/// Apply an `[observers]` table on top of `base` (keys it does not name keep
/// their value in `base`).
fn overlay_observers(
    base: &ObserverConfig,
    table: &toml::Table,
    origin: &str,
) -> Result<ObserverConfig> {
    let mut v = serde_json::to_value(base)?;
    let obj = v.as_object_mut().expect("ObserverConfig is a struct");
    for (k, val) in table {
        if !obj.contains_key(k) {
            let known: Vec<&String> = obj.keys().collect();
            bail!(
                "config key `observers.{k}` is unknown{origin} (known keys in [observers]: {})",
                known
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        obj.insert(k.clone(), serde_json::to_value(val)?);
    }
    serde_json::from_value(v).map_err(|e| anyhow!("observers {e}{origin}"))
}

/// `--observers all|none|a,b,c`.
fn switch_observers(base: &ObserverConfig, list: &str) -> Result<ObserverConfig> {
    let names = observer_names(base);
    let mut v = serde_json::to_value(base)?;
    let obj = v.as_object_mut().expect("ObserverConfig is a struct");
    let list = list.trim();
    let on: Vec<&str> = match list {
        "all" => names.iter().map(String::as_str).collect(),
        "none" | "" => vec![],
        _ => list
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect(),
    };
    for name in &on {
        if !names.iter().any(|n| n == name) {
            bail!(
                "observers has no observer `{name}` (expected all, none or a comma list of: {})",
                names.join(", ")
            );
        }
    }
    for name in &names {
        obj.insert(
            name.clone(),
            serde_json::Value::Bool(on.contains(&name.as_str())),
        );
    }
    serde_json::from_value(v).map_err(|e| anyhow!("observers {e}"))
}

fn parse_values(key: &str, kind: Kind, raw: &Raw) -> Result<Vec<Value>> {
    let origin = &raw.origin;
    match &raw.value {
        RawValue::Text(t) => parse_text(key, kind, t, origin),
        RawValue::Toml(v) => match v {
            toml::Value::Array(items) => {
                if items.is_empty() {
                    bail!("{key} must not be an empty list{origin}");
                }
                items
                    .iter()
                    .map(|item| parse_toml_scalar(key, kind, item, origin))
                    .collect()
            }
            toml::Value::String(t) => parse_text(key, kind, t, origin),
            other => Ok(vec![parse_toml_scalar(key, kind, other, origin)?]),
        },
    }
}

fn parse_toml_scalar(key: &str, kind: Kind, v: &toml::Value, origin: &str) -> Result<Value> {
    match (kind, v) {
        (Kind::Real, toml::Value::Float(x)) => Ok(Value::Real(*x)),
        (Kind::Real, toml::Value::Integer(i)) => Ok(Value::Real(*i as f64)),
        (Kind::Count, toml::Value::Integer(i)) => count_from_f64(key, *i as f64, origin),
        (Kind::Count, toml::Value::Float(x)) => count_from_f64(key, *x, origin),
        (Kind::Bool, toml::Value::Boolean(b)) => Ok(Value::Bool(*b)),
        (_, toml::Value::String(s)) => parse_scalar(key, kind, s, origin),
        (kind, other) => bail!(
            "{key} must be {}, got {}{origin}",
            expected(kind),
            other.to_string().replace('\n', " ")
        ),
    }
}

fn expected(kind: Kind) -> &'static str {
    match kind {
        Kind::Count => "a whole number >= 0",
        Kind::Real => "a number",
        Kind::Bath => "one of kramers, andersen, kicks",
        Kind::Bool => "true or false",
    }
}

fn parse_text(key: &str, kind: Kind, text: &str, origin: &str) -> Result<Vec<Value>> {
    let t = text.trim();
    if t.contains(',') {
        let items: Vec<&str> = t
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect();
        if items.is_empty() {
            bail!("{key} must not be an empty list{origin}");
        }
        return items
            .iter()
            .map(|s| parse_scalar(key, kind, s, origin))
            .collect();
    }
    if t.contains(':') && matches!(kind, Kind::Real | Kind::Count) {
        return parse_range(key, kind, t, origin);
    }
    Ok(vec![parse_scalar(key, kind, t, origin)?])
}

fn parse_scalar(key: &str, kind: Kind, s: &str, origin: &str) -> Result<Value> {
    match kind {
        Kind::Real => s
            .parse::<f64>()
            .map(Value::Real)
            .map_err(|_| anyhow!("{key} must be a number, got \"{s}\"{origin}")),
        Kind::Count => {
            if let Ok(c) = s.parse::<u64>() {
                return Ok(Value::Count(c));
            }
            match s.parse::<f64>() {
                Ok(x) => count_from_f64(key, x, origin),
                Err(_) => bail!("{key} must be a whole number >= 0, got \"{s}\"{origin}"),
            }
        }
        Kind::Bath => match s.to_ascii_lowercase().as_str() {
            "kramers" => Ok(Value::Bath(BathKind::Kramers)),
            "andersen" => Ok(Value::Bath(BathKind::Andersen)),
            "kicks" => Ok(Value::Bath(BathKind::Kicks)),
            _ => bail!("bath must be one of kramers, andersen, kicks, got \"{s}\"{origin}"),
        },
        Kind::Bool => match s {
            "true" => Ok(Value::Bool(true)),
            "false" => Ok(Value::Bool(false)),
            _ => bail!("{key} must be true or false, got \"{s}\"{origin}"),
        },
    }
}

fn count_from_f64(key: &str, x: f64, origin: &str) -> Result<Value> {
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 1.8e19 {
        Ok(Value::Count(x as u64))
    } else {
        bail!("{key} must be a whole number >= 0, got {x}{origin}")
    }
}

/// Most values a range may give.
pub const MAX_POINTS: usize = 100_000;

/// Round to 12 significant digits (range values print cleanly).
fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

fn parse_range(key: &str, kind: Kind, t: &str, origin: &str) -> Result<Vec<Value>> {
    let parts: Vec<&str> = t.split(':').map(str::trim).collect();
    let rule = || {
        format!("{key} range must be start:stop:count or start:stop:count:log, got \"{t}\"{origin}")
    };
    if !(parts.len() == 3 || parts.len() == 4) {
        bail!(rule());
    }
    let num = |s: &str| -> Result<f64> {
        let x: f64 = s
            .parse()
            .map_err(|_| anyhow!("{key} range bound must be a number, got \"{s}\"{origin}"))?;
        if !x.is_finite() {
            bail!("{key} range bound must be a finite number, got {x}{origin}");
        }
        Ok(x)
    };
    let (a, b) = (num(parts[0])?, num(parts[1])?);
    let count: usize = parts[2].parse().map_err(|_| {
        anyhow!(
            "{key} range count must be a whole number >= 2, got \"{}\"{origin}",
            parts[2]
        )
    })?;
    if count < 2 {
        bail!("{key} range count must be >= 2, got {count}{origin}");
    }
    if count > MAX_POINTS {
        bail!("{key} range count must be <= {MAX_POINTS}, got {count}{origin}");
    }
    let log = match parts.get(3) {
        None | Some(&"lin") => false,
        Some(&"log") => true,
        Some(_) => bail!(rule()),
    };
    if log && !(a > 0.0 && b > 0.0) {
        bail!("{key} log range bounds must be > 0, got {a} and {b}{origin}");
    }
    let m = (count - 1) as f64;
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let t = i as f64 / m;
        let x = if i == 0 {
            a
        } else if i == count - 1 {
            b
        } else if log {
            (a.ln() + (b.ln() - a.ln()) * t).exp()
        } else {
            a + (b - a) * t
        };
        let x = round12(x);
        out.push(match kind {
            Kind::Count => count_from_f64(key, x.round(), origin)?,
            _ => Value::Real(x),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(key: &'static str, t: &str) -> Settings {
        let mut s = Settings::default();
        s.values.insert(
            key,
            Raw {
                value: RawValue::Text(t.into()),
                origin: String::new(),
            },
        );
        s
    }

    #[test]
    fn ranges_are_inclusive_and_clean() {
        let v = text("restitution", "0.6:1.0:5")
            .values("restitution")
            .unwrap()
            .unwrap();
        assert_eq!(v, [0.6, 0.7, 0.8, 0.9, 1.0].map(Value::Real).to_vec());
        let v = text("n", "10:1000:3:log").values("n").unwrap().unwrap();
        assert_eq!(
            v,
            vec![Value::Count(10), Value::Count(100), Value::Count(1000)]
        );
        let v = text("n", "10,20, 40").values("n").unwrap().unwrap();
        assert_eq!(v.len(), 3);
    }

    #[test]
    fn single_rejects_lists() {
        let e = text("n", "10,20").single("n").unwrap_err().to_string();
        assert!(e.starts_with("n takes one value"), "{e}");
    }

    #[test]
    fn observer_settings_from_a_table() {
        let all = ObserverConfig::all();
        let t: toml::Table = toml::from_str("msd_every = 4\nmsd_origin_every = 50\n").unwrap();
        let c = overlay_observers(&all, &t, "").unwrap();
        assert_eq!((c.msd_every, c.msd_origin_every), (4, Some(50)));
        assert_eq!(c.snapshot_every, None);
        let t: toml::Table = toml::from_str("msd_origin_every = 0\n").unwrap();
        let c = overlay_observers(&all, &t, "").unwrap();
        let e = crate::point::validate_observers(&c)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("observers.msd_origin_every must be >= 1"),
            "{e}"
        );
    }

    #[test]
    fn observer_switches() {
        let all = ObserverConfig::all();
        let c = switch_observers(&all, "msd,velocity_pdf").unwrap();
        let v = serde_json::to_value(&c).unwrap();
        assert_eq!(v["msd"], true);
        assert_eq!(v["spacing_pdf"], false);
        assert!(switch_observers(&all, "foo").is_err());
        assert_eq!(
            switch_observers(&all, "none").unwrap(),
            ObserverConfig::scalars_only()
        );
    }
}
