//! Sweeps: the `sweep:` section of an experiment file and `--sweep KEY=a,b,c` on the
//! command line. Each axis is a dotted key an experiment may set with a list of values;
//! the axes expand as a product into the points of a [`Sweep`](super::Sweep), each point
//! an ordinary [`Experiment`](super::Experiment) resolved as if its file had set those
//! values.
//!
//! Invariants:
//! - every point is typed and checked exactly like a file that wrote its values (types,
//!   references, did-you-mean), and an error in a value points at that value in the
//!   `sweep:` section, or at the `--sweep` argument;
//! - points are the product in axis order (the first axis outermost); axes keep the file's
//!   order, and a `--sweep` axis replaces the file's axis of the same key in place or is
//!   appended;
//! - a value's label (what run ids, Parquet and reports show) is the value as written,
//!   never a path resolved against the working directory, so labels are the same on any
//!   machine; relative paths are resolved against the file that holds them when applied;
//! - keys that change no outcome (`name`, `description`, `output`, `report`) cannot be
//!   swept, so two points never differ only in spelling.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use yaml_serde::Value;

use super::diag::{ConfigError, KeyPath, Location, Seg};
use super::load::{self, Loaded, Override};

/// Keys (first segment) a sweep may not vary: they change no outcome, or are the sweep.
const NOT_SWEEPABLE: [&str; 6] = [
    "name",
    "description",
    "output",
    "report",
    "sweep",
    "extends",
];
/// Keys whose values are paths relative to the file that writes them.
const PATH_KEYS: [&str; 3] = ["domain", "scenario", "mmo.file"];
/// At most this many values on one axis.
const MAX_VALUES: usize = 1000;
/// At most this many points in a sweep.
const MAX_POINTS: usize = 10_000;

/// One value of an axis, typed as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AxisValue {
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number with a fraction.
    Float(f64),
    /// Anything else, by its label (a string, a path, a list such as `[a, b]`).
    Text(String),
}

impl AxisValue {
    fn of_yaml(v: &Value) -> AxisValue {
        match v {
            Value::Bool(b) => AxisValue::Bool(*b),
            Value::Number(n) => match n.as_i64() {
                Some(i) => AxisValue::Int(i),
                None => AxisValue::Float(n.as_f64().unwrap_or(f64::NAN)),
            },
            Value::String(s) => AxisValue::Text(s.clone()),
            other => AxisValue::Text(flow(other)),
        }
    }

    /// The label: `0.5`, `true`, `gbfs`, `[sam_range_up, hp_up]`.
    pub fn label(&self) -> String {
        match self {
            AxisValue::Bool(b) => b.to_string(),
            AxisValue::Int(i) => i.to_string(),
            AxisValue::Float(x) => x.to_string(),
            AxisValue::Text(s) => s.clone(),
        }
    }

    /// The value as a number, for plots: integers and floats.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            AxisValue::Int(i) => Some(*i as f64),
            AxisValue::Float(x) => Some(*x),
            _ => None,
        }
    }
}

/// A YAML value on one line: `[a, b]`, `{k: v}`.
fn flow(v: &Value) -> String {
    match v {
        Value::Sequence(s) => format!("[{}]", s.iter().map(flow).collect::<Vec<_>>().join(", ")),
        Value::Mapping(m) => format!(
            "{{{}}}",
            m.iter()
                .map(|(k, v)| format!("{}: {}", flow(k), flow(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Value::Null => "null".into(),
        Value::Tagged(t) => flow(&t.value),
        other => AxisValue::of_yaml(other).label(),
    }
}

/// The Parquet type of an axis: the narrowest that holds all its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisType {
    /// Every value is `true` or `false`.
    Bool,
    /// Every value is an integer.
    Int,
    /// Every value is a number.
    Float,
    /// Otherwise: the labels.
    Text,
}

impl AxisType {
    /// The type that holds every value of `values`.
    pub fn of(values: &[&AxisValue]) -> AxisType {
        let all = |f: fn(&AxisValue) -> bool| !values.is_empty() && values.iter().all(|v| f(v));
        if all(|v| matches!(v, AxisValue::Bool(_))) {
            AxisType::Bool
        } else if all(|v| matches!(v, AxisValue::Int(_))) {
            AxisType::Int
        } else if all(|v| matches!(v, AxisValue::Int(_) | AxisValue::Float(_))) {
            AxisType::Float
        } else {
            AxisType::Text
        }
    }
}

/// The column of an axis in battles.parquet and trials.parquet: `sweep.` and its key.
pub fn column_of(key: &str) -> String {
    format!("sweep.{key}")
}

/// One value of an axis with where it was written.
#[derive(Debug, Clone)]
struct Entry {
    /// As parsed (paths still as written).
    raw: Value,
    /// The typed value.
    value: AxisValue,
    /// Where it was written.
    site: Location,
}

/// One sweep axis: a key and its values.
#[derive(Debug, Clone)]
pub struct Axis {
    /// The dotted key as written (`inconsistency.threshold`).
    pub key: String,
    path: KeyPath,
    /// Relative paths in the values resolve against this directory.
    dir: PathBuf,
    /// Where the key was written.
    key_site: Location,
    entries: Vec<Entry>,
}

impl Axis {
    /// The values, in order.
    pub fn values(&self) -> impl Iterator<Item = &AxisValue> {
        self.entries.iter().map(|e| &e.value)
    }

    /// The axis's Parquet type.
    pub fn kind(&self) -> AxisType {
        AxisType::of(&self.values().collect::<Vec<_>>())
    }
}

/// Takes the `sweep:` section out of `doc` and parses its axes.
pub(super) fn take_axes(doc: &mut Loaded, diags: &mut Vec<ConfigError>) -> Vec<Axis> {
    let at = KeyPath::root().key("sweep");
    let section = match &mut doc.value {
        Value::Mapping(m) => m.remove("sweep"),
        _ => None,
    };
    let Some(section) = section else {
        return Vec::new();
    };
    let Value::Mapping(m) = section else {
        diags.push(
            doc.diag(&at, format!("`sweep` is {}", load::kind_name(&section)))
                .expected("a mapping of dotted keys to lists of values"),
        );
        return Vec::new();
    };
    let mut axes = Vec::new();
    for (k, v) in &m {
        let Value::String(key) = k else {
            diags.push(
                doc.diag(&at, "a sweep key is not a string")
                    .expected("a dotted key"),
            );
            continue;
        };
        let kat = at.key(key);
        let dir = doc.holder_dir(&kat).unwrap_or_default();
        let site = |p: &KeyPath| doc.locate(p, false);
        let path = match checked_key(key) {
            Ok(p) => p,
            Err(e) => {
                diags.push(e.at(doc.locate(&kat, true)));
                continue;
            }
        };
        let entries = match v {
            Value::Sequence(list) => list
                .iter()
                .enumerate()
                .map(|(i, raw)| entry(raw, site(&kat.index(i))))
                .collect(),
            Value::Mapping(spec) => match values_of(spec) {
                Ok(Spec::Values(list)) => list
                    .iter()
                    .enumerate()
                    .map(|(i, raw)| entry(raw, site(&kat.key("values").index(i))))
                    .collect(),
                Ok(Spec::Range(list)) => {
                    let s = site(&kat);
                    list.into_iter().map(|raw| entry(&raw, s.clone())).collect()
                }
                Err(e) => {
                    diags.push(e.at(site(&kat)));
                    continue;
                }
            },
            other => {
                diags.push(
                    doc.diag(&kat, format!("the values are {}", load::kind_name(other)))
                        .expected("a list of values, {values: [...]} or {from, to, step}"),
                );
                continue;
            }
        };
        match axis(key, path, dir, doc.locate(&kat, true), entries) {
            Ok(a) => axes.push(a),
            Err(e) => diags.push(e.at(site(&kat))),
        }
    }
    axes
}

/// Parses `--sweep KEY=a,b,c` arguments (each value is YAML; commas inside brackets or
/// quotes do not split); paths in them are relative to the working directory.
pub(super) fn parse_cli(args: &[String], diags: &mut Vec<ConfigError>) -> Vec<Axis> {
    let mut axes = Vec::new();
    for arg in args {
        let shown = format!("--sweep {arg}");
        let site = Location {
            file: shown.clone(),
            line: 0,
            column: 0,
            excerpt: None,
        };
        let Some((key, raw)) = arg.split_once('=') else {
            diags.push(
                ConfigError::file_level(&shown, "a sweep needs `=`")
                    .expected("KEY=A,B,C, e.g. --sweep inconsistency.threshold=0.5,1,2"),
            );
            continue;
        };
        let key = key.trim();
        let path = match checked_key(key) {
            Ok(p) => p,
            Err(e) => {
                diags.push(e.at(site));
                continue;
            }
        };
        let mut entries = Vec::new();
        for piece in split_top_level(raw) {
            match yaml_serde::from_str::<Value>(piece) {
                Ok(v) => entries.push(entry(&v, site.clone())),
                Err(e) => diags.push(
                    ConfigError::file_level(
                        &shown,
                        format!("`{}` is not a YAML value: {e}", piece.trim()),
                    )
                    .expected("comma-separated YAML values, e.g. 0.5,1,2 or [a,b],[c]"),
                ),
            }
        }
        match axis(key, path, PathBuf::new(), site.clone(), entries) {
            Ok(a) => axes.push(a),
            Err(e) => diags.push(e.at(site)),
        }
    }
    axes
}

/// `--sweep` axes replace the file's axis of the same key in place, or are appended.
pub(super) fn combine(mut file: Vec<Axis>, cli: Vec<Axis>) -> Vec<Axis> {
    for a in cli {
        match file.iter_mut().find(|f| f.path == a.path) {
            Some(slot) => *slot = a,
            None => file.push(a),
        }
    }
    file
}

/// The overrides that set point `choice` (one value index per axis).
pub(super) fn overrides(axes: &[Axis], choice: &[usize]) -> Vec<Override> {
    axes.iter()
        .zip(choice)
        .map(|(a, &i)| {
            let e = &a.entries[i];
            Override {
                path: a.path.clone(),
                value: resolved(a, &e.raw),
                arg: format!("{}={}", a.key, e.value.label()),
                site: Some(e.site.clone()),
                key_site: Some(a.key_site.clone()),
            }
        })
        .collect()
}

/// Every combination of value indices, the first axis outermost.
pub(super) fn product(axes: &[Axis]) -> Result<Vec<Vec<usize>>, String> {
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.entries.len()))
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| format!("the sweep has more than {MAX_POINTS} points"))?;
    let mut out = Vec::with_capacity(total);
    for mut k in 0..total {
        let mut choice = vec![0; axes.len()];
        for (slot, a) in choice.iter_mut().zip(axes).rev() {
            *slot = k % a.entries.len();
            k /= a.entries.len();
        }
        out.push(choice);
    }
    Ok(out)
}

/// The values of point `choice`.
pub(super) fn values(axes: &[Axis], choice: &[usize]) -> Vec<AxisValue> {
    axes.iter()
        .zip(choice)
        .map(|(a, &i)| a.entries[i].value.clone())
        .collect()
}

/// A value with its relative paths resolved against the axis's directory.
fn resolved(a: &Axis, raw: &Value) -> Value {
    let key = a.key.as_str();
    let join = |v: &Value| match v {
        Value::String(s) if s != "none" => {
            Value::String(load::normalize(&a.dir.join(s)).display().to_string())
        }
        other => other.clone(),
    };
    let one_novelty = matches!(&a.path.0[..], [Seg::Key(k), Seg::Index(_)] if k == "novelties");
    if PATH_KEYS.contains(&key) || one_novelty {
        return join(raw);
    }
    if key == "novelties" {
        if let Value::Sequence(s) = raw {
            return Value::Sequence(s.iter().map(join).collect());
        }
    }
    raw.clone()
}

/// A key error, located later.
struct KeyError {
    message: String,
    expected: String,
}

impl KeyError {
    fn at(self, location: Location) -> ConfigError {
        let mut e = ConfigError::file_level(&location.file, self.message).expected(self.expected);
        e.location = location;
        e
    }
}

fn checked_key(key: &str) -> Result<KeyPath, KeyError> {
    let path = KeyPath::parse_dotted(key).ok_or_else(|| KeyError {
        message: format!("`{key}` is not a key path"),
        expected: "a dotted key such as inconsistency.threshold or novelties[0].strength.fixed"
            .into(),
    })?;
    if let Some(Seg::Key(first)) = path.0.first() {
        if NOT_SWEEPABLE.contains(&first.as_str()) {
            return Err(KeyError {
                message: format!("`{key}` changes no outcome, so it cannot be a sweep axis"),
                expected: "a key that changes the runs, e.g. inconsistency.threshold, \
                           repair.budget, planner.search, scenario, mmo.only, strength"
                    .into(),
            });
        }
    }
    Ok(path)
}

fn entry(raw: &Value, site: Location) -> Entry {
    Entry {
        raw: raw.clone(),
        value: AxisValue::of_yaml(raw),
        site,
    }
}

fn axis(
    key: &str,
    path: KeyPath,
    dir: PathBuf,
    key_site: Location,
    entries: Vec<Entry>,
) -> Result<Axis, KeyError> {
    if entries.is_empty() {
        return Err(KeyError {
            message: format!("the axis `{key}` has no values"),
            expected: "at least one value".into(),
        });
    }
    if entries.len() > MAX_VALUES {
        return Err(KeyError {
            message: format!("the axis `{key}` has {} values", entries.len()),
            expected: format!("at most {MAX_VALUES} values"),
        });
    }
    for (i, e) in entries.iter().enumerate() {
        let label = e.value.label();
        if entries[..i].iter().any(|o| o.value.label() == label) {
            return Err(KeyError {
                message: format!("the value `{label}` appears twice on the axis `{key}`"),
                expected: "distinct values".into(),
            });
        }
    }
    Ok(Axis {
        key: key.to_string(),
        path,
        dir,
        key_site,
        entries,
    })
}

enum Spec {
    Values(Vec<Value>),
    Range(Vec<Value>),
}

/// `{values: [...]}` or `{from, to, step}`.
fn values_of(spec: &yaml_serde::Mapping) -> Result<Spec, KeyError> {
    let keys: Vec<&str> = spec.keys().filter_map(Value::as_str).collect();
    let shape = KeyError {
        message: format!(
            "a sweep mapping has the keys [{}]",
            keys.iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        expected: "{values: [...]} or {from: A, to: B, step: S}".into(),
    };
    if keys == ["values"] {
        return match spec.get("values") {
            Some(Value::Sequence(s)) => Ok(Spec::Values(s.clone())),
            _ => Err(KeyError {
                message: "`values` is not a list".into(),
                expected: "values: [A, B, ...]".into(),
            }),
        };
    }
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    if sorted != ["from", "step", "to"] {
        return Err(shape);
    }
    let num = |k: &str| spec.get(k).and_then(Value::as_f64);
    let int = |k: &str| spec.get(k).and_then(Value::as_i64);
    let (Some(from), Some(to), Some(step)) = (num("from"), num("to"), num("step")) else {
        return Err(KeyError {
            message: "`from`, `to` and `step` must be numbers".into(),
            expected: "{from: 0.5, to: 2, step: 0.5}".into(),
        });
    };
    if !(step > 0.0 && from <= to && from.is_finite() && to.is_finite()) {
        return Err(KeyError {
            message: format!("the range from {from} to {to} by {step} is empty or endless"),
            expected: "from ≤ to and step > 0".into(),
        });
    }
    let count = ((to - from) / step + 1e-9).floor() + 1.0;
    if count > MAX_VALUES as f64 {
        return Err(KeyError {
            message: format!("the range has {count} values"),
            expected: format!("at most {MAX_VALUES} values"),
        });
    }
    let n = count as i64;
    let list = match (int("from"), int("step")) {
        (Some(f), Some(s)) => (0..n).map(|i| Value::from(f + i * s)).collect(),
        // from + i·step, rounded to 12 significant digits so 0.1 steps give 0.3, not
        // 0.30000000000000004.
        _ => (0..n)
            .map(|i| {
                let x = from + i as f64 * step;
                let x: f64 = format!("{x:.12e}").parse().unwrap_or(x);
                Value::from(x)
            })
            .collect(),
    };
    Ok(Spec::Range(list))
}

/// Splits `a,b,[c,d],"e,f"` at the commas outside brackets, braces and quotes.
fn split_top_level(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut quote, mut start) = (0i32, None, 0);
    for (i, c) in s.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_respects_brackets_and_quotes() {
        assert_eq!(split_top_level("0.5,1,2"), ["0.5", "1", "2"]);
        assert_eq!(split_top_level("[a,b],[c]"), ["[a,b]", "[c]"]);
        assert_eq!(split_top_level("'x,y',z"), ["'x,y'", "z"]);
    }

    #[test]
    fn ranges_are_rounded_and_typed() {
        let spec: yaml_serde::Mapping =
            yaml_serde::from_str("{from: 0.1, to: 0.5, step: 0.1}").expect("yaml");
        let Ok(Spec::Range(v)) = values_of(&spec) else {
            panic!("a range")
        };
        let labels: Vec<String> = v.iter().map(|x| AxisValue::of_yaml(x).label()).collect();
        assert_eq!(labels, ["0.1", "0.2", "0.3", "0.4", "0.5"]);
        let spec: yaml_serde::Mapping =
            yaml_serde::from_str("{from: 100, to: 400, step: 100}").expect("yaml");
        let Ok(Spec::Range(v)) = values_of(&spec) else {
            panic!("a range")
        };
        assert!(v
            .iter()
            .all(|x| matches!(AxisValue::of_yaml(x), AxisValue::Int(_))));
        assert_eq!(v.len(), 4);
    }

    #[test]
    fn product_is_first_axis_outermost() {
        let nowhere = Location {
            file: String::new(),
            line: 0,
            column: 0,
            excerpt: None,
        };
        let mk = |key: &str, n: usize| Axis {
            key: key.into(),
            path: KeyPath::parse_dotted(key).expect("key"),
            dir: PathBuf::new(),
            key_site: nowhere.clone(),
            entries: (0..n)
                .map(|i| entry(&Value::from(i as i64), nowhere.clone()))
                .collect(),
        };
        let axes = [mk("a", 2), mk("b", 3)];
        let p = product(&axes).expect("small");
        assert_eq!(p.len(), 6);
        assert_eq!(p[0], [0, 0]);
        assert_eq!(p[1], [0, 1]);
        assert_eq!(p[3], [1, 0]);
    }

    #[test]
    fn labels_and_types() {
        let v = |s: &str| AxisValue::of_yaml(&yaml_serde::from_str::<Value>(s).expect("yaml"));
        assert_eq!(v("1.0").label(), "1");
        assert_eq!(v("[a, b]").label(), "[a, b]");
        assert_eq!(AxisType::of(&[&v("1"), &v("2")]), AxisType::Int);
        assert_eq!(AxisType::of(&[&v("1"), &v("2.5")]), AxisType::Float);
        assert_eq!(AxisType::of(&[&v("gbfs"), &v("astar")]), AxisType::Text);
        assert!(checked_key("output.dir").is_err());
        assert!(checked_key("inconsistency.threshold").is_ok());
    }
}
