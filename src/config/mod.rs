//! Configuration: typed, strict YAML schemas for experiments, domain folders, novelties and
//! fidelity presets; loading with `extends:` and `--set` overrides; validation that reports
//! every error with file, line, column and key path.
//!
//! Layering (later wins): struct defaults → base files (`extends:`) → the file → `--set`.
//! Invariants: references resolve relative to the file that holds them; nothing here runs
//! a simulation or reads PDDL beyond hashing the declared domain file; all errors are
//! [`ConfigError`] values, never panics.

pub mod cartpole;
pub mod diag;
pub mod domain;
pub mod experiment;
pub mod load;
pub mod novelty;
pub mod route;
pub mod sweep;
pub mod validate;

use std::path::{Path, PathBuf};

use serde::Serialize;
use sha2::{Digest, Sha256};
use yaml_serde::Value;

use crate::domains::Plugin;
use crate::world::preset::{HighPreset, MediumPreset};
use crate::world::Fidelity;
use crate::world::NoveltyVariant;
use crate::world::Scenario;
pub use diag::{ConfigError, KeyPath};
use domain::{DomainManifest, Mmo, MmoFile, ObservationMapping};
use experiment::ExperimentFile;
use load::{deserialize_collect, load_with_extends, Loaded, Override};
use novelty::{Novelty, NoveltyFile, NoveltyParams};
use validate::Checker;

/// A domain folder with every file it references, typed and checked.
#[derive(Debug, Clone, Serialize)]
pub struct DomainFolder {
    /// The folder, as the user's reference named it (normalised).
    #[serde(skip)]
    pub dir: PathBuf,
    /// The manifest.
    pub manifest: DomainManifest,
    /// The scenario.
    pub scenario: Scenario,
    /// The domain's MMO set.
    pub mmo: MmoFile,
    /// The observation mapping.
    pub observation: ObservationMapping,
    /// The medium-fidelity preset.
    pub medium: MediumPreset,
    /// The high-fidelity preset.
    pub high: HighPreset,
    /// SHA-256 of the PDDL+ domain file, if it exists yet.
    pub pddl_sha256: Option<String>,
    /// Path of the PDDL+ domain file.
    #[serde(skip)]
    pub pddl_path: PathBuf,
}

/// A CartPole domain folder (`plugin: cartpole`) with every file it references, typed and
/// checked.
#[derive(Debug, Clone, Serialize)]
pub struct CartPoleFolder {
    /// The folder, as the user's reference named it (normalised).
    #[serde(skip)]
    pub dir: PathBuf,
    /// The manifest.
    pub manifest: cartpole::CartPoleManifest,
    /// The domain's MMO set.
    pub mmo: MmoFile,
    /// The medium-fidelity preset.
    pub medium: crate::domains::cartpole::preset::Preset,
    /// The high-fidelity preset.
    pub high: crate::domains::cartpole::preset::Preset,
    /// SHA-256 of the PDDL+ domain file.
    pub pddl_sha256: String,
    /// Path of the PDDL+ domain file.
    #[serde(skip)]
    pub pddl_path: PathBuf,
}

/// A domain folder of any plug-in.
#[derive(Debug, Clone)]
pub enum AnyDomain {
    /// `plugin: military` (or no `plugin:`).
    Military(Box<DomainFolder>),
    /// `plugin: cartpole`.
    Cartpole(Box<CartPoleFolder>),
}

/// One entry of an experiment's `novelties` list.
#[derive(Debug, Clone, Serialize)]
pub struct NoveltyEntry {
    /// Label (unique within the experiment).
    pub name: String,
    /// The novelty, or `None` for a control campaign (`none`).
    pub novelty: Option<Novelty>,
}

/// An experiment with every reference resolved, typed and checked.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The experiment file after merging and overrides.
    pub file: ExperimentFile,
    /// The experiment file as shown to the user.
    pub display: String,
    /// The domain.
    pub domain: DomainFolder,
    /// The MMOs repair may use (selection applied).
    pub mmos: Vec<Mmo>,
    /// The novelties, in file order.
    pub novelties: Vec<NoveltyEntry>,
}

/// One point of a sweep: one value per axis, and the experiment they make.
#[derive(Debug, Clone)]
pub struct Point {
    /// One value per axis, in axis order.
    pub values: Vec<sweep::AxisValue>,
    /// The experiment with those values set.
    pub experiment: Experiment,
}

/// An experiment with its sweep expanded: the base (no axis value applied), the axes, and
/// one point per combination of their values. Without axes there is one point, the base.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The experiment as its file sets it, before any axis value.
    pub base: Experiment,
    /// The axes, in order.
    pub axes: Vec<sweep::Axis>,
    /// The points, in product order.
    pub points: Vec<Point>,
}

impl Sweep {
    /// The sweep of one experiment: no axes, one point.
    pub fn single(exp: Experiment) -> Sweep {
        Sweep {
            base: exp.clone(),
            axes: Vec::new(),
            points: vec![Point {
                values: Vec::new(),
                experiment: exp,
            }],
        }
    }

    /// The axis keys and labels of point `i`.
    pub fn labelled(&self, i: usize) -> Vec<(String, sweep::AxisValue)> {
        self.axes
            .iter()
            .zip(&self.points[i].values)
            .map(|(a, v)| (a.key.clone(), v.clone()))
            .collect()
    }
}

/// Rewrites relative path values of an experiment file against its directory.
fn rewrite_experiment_paths(v: &mut Value, dir: &Path) {
    let Value::Mapping(m) = v else { return };
    if let Some(Value::String(s)) = m.get_mut("domain") {
        *s = join(dir, s);
    }
    if let Some(Value::String(s)) = m.get_mut("scenario") {
        *s = join(dir, s);
    }
    if let Some(Value::Mapping(mmo)) = m.get_mut("mmo") {
        if let Some(Value::String(s)) = mmo.get_mut("file") {
            *s = join(dir, s);
        }
    }
    if let Some(Value::Sequence(list)) = m.get_mut("novelties") {
        for item in list {
            match item {
                Value::String(s) if s != "none" => *s = join(dir, s),
                Value::Mapping(n) => {
                    if let Some(Value::String(s)) = n.get_mut("extends") {
                        *s = join(dir, s);
                    }
                }
                _ => {}
            }
        }
    }
}

fn rewrite_manifest_paths(v: &mut Value, dir: &Path) {
    let Value::Mapping(m) = v else { return };
    for key in ["pddl", "scenario", "mmo", "observation"] {
        if let Some(Value::String(s)) = m.get_mut(key) {
            *s = join(dir, s);
        }
    }
    if let Some(Value::Mapping(f)) = m.get_mut("fidelity") {
        for key in ["medium", "high"] {
            if let Some(Value::String(s)) = f.get_mut(key) {
                *s = join(dir, s);
            }
        }
    }
}

fn no_rewrite(_: &mut Value, _: &Path) {}

fn join(dir: &Path, s: &str) -> String {
    load::normalize(&dir.join(s)).display().to_string()
}

/// Loads, resolves and checks an experiment file with its `--set` overrides; a file with a
/// `sweep:` section is refused (it is several experiments: [`load_sweep`]).
pub fn load_experiment(path: &Path, overrides: &[String]) -> Result<Experiment, Vec<ConfigError>> {
    let s = load_sweep(path, overrides, &[])?;
    if s.axes.is_empty() {
        return Ok(s.base);
    }
    Err(vec![ConfigError::file_level(
        &s.base.display,
        format!(
            "this experiment sweeps {} axes ({} points); this use takes one configuration",
            s.axes.len(),
            s.points.len()
        ),
    )
    .expected("an experiment without `sweep:`")])
}

/// Loads an experiment with its `--set` overrides and its sweep (the file's `sweep:`
/// section, with `--sweep KEY=a,b` axes replacing or adding axes), and resolves and checks
/// every point of the sweep (errors common to several points are reported once).
pub fn load_sweep(
    path: &Path,
    overrides: &[String],
    sweeps: &[String],
) -> Result<Sweep, Vec<ConfigError>> {
    let overrides = load::parse_overrides(overrides)?;
    let mut doc = load_with_extends(path, None, &rewrite_experiment_paths)?;
    let mut diags = Vec::new();
    let file_axes = sweep::take_axes(&mut doc, &mut diags);
    let cli_axes = sweep::parse_cli(sweeps, &mut diags);
    // Points are resolved even after an axis error, so every error is reported at once.
    let axes = sweep::combine(file_axes, cli_axes);
    load::apply_overrides(&mut doc, &overrides)?;
    let choices = sweep::product(&axes)
        .map_err(|m| vec![ConfigError::file_level(&doc.display(), m).expected("fewer values")])?;
    let mut points = Vec::new();
    for choice in &choices {
        let mut point = doc.clone();
        let set = sweep::overrides(&axes, choice, &rewrite_experiment_paths);
        let resolved =
            load::apply_overrides(&mut point, &set).and_then(|()| resolve_experiment(&point, &set));
        match resolved {
            Ok(experiment) => points.push(Point {
                values: sweep::values(&axes, choice),
                experiment,
            }),
            Err(errs) => {
                for e in errs {
                    if !diags.contains(&e) {
                        diags.push(e);
                    }
                }
            }
        }
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    // The base is the file without any axis value; a file that needs its axes to be
    // complete (e.g. `domain` given only by the sweep) takes its first point as the base.
    let base = if axes.is_empty() {
        points[0].experiment.clone()
    } else {
        resolve_experiment(&doc, &overrides).unwrap_or_else(|_| points[0].experiment.clone())
    };
    Ok(Sweep { base, axes, points })
}

fn resolve_experiment(
    doc: &Loaded,
    _overrides: &[Override],
) -> Result<Experiment, Vec<ConfigError>> {
    let mut diags = Vec::new();
    let Some(file) =
        load::deserialize_document::<ExperimentFile>(doc, &mut diags, EXPERIMENT_DOCUMENT_KEYS)
    else {
        return Err(diags);
    };
    validate::check_experiment(
        &mut Checker::new(doc, KeyPath::root(), &mut diags),
        &file,
        validate::Unit::Battle,
    );

    let domain_at = KeyPath::root().key("domain");
    let mut domain = match load_domain(Path::new(&file.domain), Some((doc, &domain_at))) {
        Ok(d) => Some(d),
        Err(mut d) => {
            diags.append(&mut d);
            None
        }
    };
    if let (Some(path), Some(d)) = (&file.scenario, domain.as_mut()) {
        let at = KeyPath::root().key("scenario");
        match load_scenario(Path::new(path), Some((doc, &at))) {
            Ok(s) => d.scenario = s,
            Err(mut e) => diags.append(&mut e),
        }
    }

    let mut novelties = Vec::new();
    for (i, raw) in file.novelties.iter().enumerate() {
        let at = KeyPath::root().key("novelties").index(i);
        match resolve_novelty_entry(doc, &at, raw, &file, domain.as_ref().map(|d| &d.scenario)) {
            Ok(n) => novelties.push(n),
            Err(mut d) => diags.append(&mut d),
        }
    }
    let mut names = std::collections::BTreeMap::new();
    for (i, n) in novelties.iter().enumerate() {
        if let Some(j) = names.insert(n.name.clone(), i) {
            diags.push(
                doc.diag(
                    &KeyPath::root().key("novelties").index(i),
                    format!(
                        "novelty name `{}` is already used by novelties[{j}]",
                        n.name
                    ),
                )
                .expected("unique novelty names (set `name:` in an inline novelty)"),
            );
        }
    }

    let mut mmos = Vec::new();
    if let Some(d) = &domain {
        let mmo_file = match &file.mmo.file {
            Some(p) => {
                let at = KeyPath::root().key("mmo").key("file");
                load_mmo_file(Path::new(p), Some((doc, &at)), Plugin::Military)
                    .map_err(|mut e| diags.append(&mut e))
                    .ok()
            }
            None => Some(d.mmo.clone()),
        };
        if let Some(set) = mmo_file {
            mmos = select_mmos(doc, &set, file.mmo.only.as_deref(), &mut diags);
        }
    }

    match (diags.is_empty(), domain) {
        (true, Some(domain)) => Ok(Experiment {
            display: doc.display(),
            file,
            domain,
            mmos,
            novelties,
        }),
        _ => Err(diags),
    }
}

/// The MMOs of `set` an experiment's `mmo.only` selects (all without it), reporting ids
/// the set lacks and an empty selection.
fn select_mmos(
    doc: &Loaded,
    set: &MmoFile,
    only: Option<&[String]>,
    diags: &mut Vec<ConfigError>,
) -> Vec<Mmo> {
    let Some(only) = only else {
        return set.mmos.clone();
    };
    let mut mmos = Vec::new();
    for (i, id) in only.iter().enumerate() {
        match set.mmos.iter().find(|m| &m.id == id) {
            Some(m) => mmos.push(m.clone()),
            None => {
                let ids: Vec<&str> = set.mmos.iter().map(|m| m.id.as_str()).collect();
                let mut dg = doc
                    .diag(
                        &KeyPath::root().key("mmo").key("only").index(i),
                        format!("no MMO `{id}`"),
                    )
                    .expected(format!(
                        "one of {}",
                        ids.iter()
                            .map(|s| format!("`{s}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                if let Some(s) = crate::diagnostic::did_you_mean(id, ids.iter().copied()) {
                    dg = dg.help(format!("did you mean `{s}`?"));
                }
                diags.push(dg);
            }
        }
    }
    if only.is_empty() {
        diags.push(
            doc.diag(&KeyPath::root().key("mmo").key("only"), "selects no MMO")
                .expected("at least one MMO id"),
        );
    }
    mmos
}

fn resolve_novelty_entry(
    doc: &Loaded,
    at: &KeyPath,
    raw: &Value,
    file: &ExperimentFile,
    scenario: Option<&Scenario>,
) -> Result<NoveltyEntry, Vec<ConfigError>> {
    let Some((ndoc, default_name)) = novelty_document(doc, at, raw)? else {
        return Ok(NoveltyEntry {
            name: "none".into(),
            novelty: None,
        });
    };
    if doc_plugin(&ndoc).is_some_and(|p| p != Plugin::Military.name()) {
        return Err(vec![wrong_plugin_novelty(doc, at, Plugin::Military)]);
    }
    let mut diags = Vec::new();
    let novelty = type_novelty(&ndoc, default_name, file.injection, scenario, &mut diags);
    // With an experiment-level `injection`, the onset was checked there already.
    if let (Some(n), true, None) = (&novelty, diags.is_empty(), file.injection) {
        let mut c = Checker::new(&ndoc, KeyPath::root(), &mut diags);
        validate::check_onset(
            &mut c,
            &KeyPath::root().key("onset"),
            n.onset,
            file.battles,
            validate::Unit::Battle,
        );
    }
    let mut novelty = novelty;
    if let (Some(x), Some(n)) = (file.strength, novelty.as_mut()) {
        fix_strength(doc, x, &n.name, &mut n.strength, &mut diags);
    }
    match novelty {
        Some(n) if diags.is_empty() => Ok(NoveltyEntry {
            name: n.name.clone(),
            novelty: Some(n),
        }),
        _ => Err(diags),
    }
}

/// Fixes novelty `name`'s strength at the experiment's `strength` x, reporting an x outside
/// its range at the experiment's key.
fn fix_strength(
    doc: &Loaded,
    x: f64,
    name: &str,
    s: &mut novelty::Strength,
    diags: &mut Vec<ConfigError>,
) {
    if !s.admits(x) {
        diags.push(
            doc.diag(
                &KeyPath::root().key("strength"),
                format!("strength {x} lies outside novelty `{name}`'s range"),
            )
            .expected(format!("{} ≤ strength ≤ {} ({})", s.min, s.max, s.param)),
        );
    }
    s.fixed = Some(x);
}

/// The document of one `novelties` entry and its default name (the file's stem), or
/// `None` for `none` (a control campaign).
pub(crate) fn novelty_document(
    doc: &Loaded,
    at: &KeyPath,
    raw: &Value,
) -> Result<Option<(Loaded, Option<String>)>, Vec<ConfigError>> {
    Ok(Some(match raw {
        Value::String(s) if s == "none" => return Ok(None),
        Value::String(s) => {
            let p = PathBuf::from(s);
            let stem = p.file_stem().map(|x| x.to_string_lossy().into_owned());
            (load_with_extends(&p, Some((doc, at)), &no_rewrite)?, stem)
        }
        Value::Mapping(_) => {
            let Some(sub) = doc.sub(at) else {
                return Err(vec![doc.diag(at, "cannot read this entry")]);
            };
            let mut chain = Vec::new();
            (load::extend_document(sub, &no_rewrite, &mut chain)?, None)
        }
        other => {
            return Err(vec![doc
                .diag(at, format!("a novelty entry is {}", load::kind_name(other)))
                .expected(
                    "a novelty file path, `none`, or an inline novelty mapping",
                )])
        }
    }))
}

/// A CartPole experiment, resolved and checked: the experiment file (its `battles` are the
/// episodes of a trial), the CartPole domain folder, the MMOs repair may use and the
/// novelties.
#[derive(Debug, Clone, Serialize)]
pub struct CartPoleExperiment {
    /// The experiment file after merging and overrides.
    pub file: ExperimentFile,
    /// The experiment file as shown to the user.
    pub display: String,
    /// The domain.
    pub domain: CartPoleFolder,
    /// The MMOs repair may use (selection applied).
    pub mmos: Vec<Mmo>,
    /// The novelties, in file order (`None`: a control trial).
    pub novelties: Vec<(String, Option<cartpole::CartPoleNovelty>)>,
}

/// Experiment keys that mean nothing on CartPole (the battlefield's scenario, the military
/// planner settings and the terminal-state score's parts); setting one is an error rather
/// than silently ignored.
const NOT_CARTPOLE: [(&str, Option<&str>, &str); 5] = [
    ("scenario", None, "CartPole has no battlefield"),
    (
        "planner",
        None,
        "the controller's planner is set in domain.yaml's `control:`",
    ),
    (
        "inconsistency",
        Some("variant"),
        "CartPole's score is the trajectory one",
    ),
    (
        "inconsistency",
        Some("weights"),
        "the weights are the terminal-state score's",
    ),
    (
        "inconsistency",
        Some("movement"),
        "the movement check is the battlefield's",
    ),
];

/// An experiment of any plug-in, resolved: the battlefield's as a sweep (one point without
/// one), CartPole's as one experiment.
#[derive(Debug, Clone)]
pub enum AnyExperiment {
    /// On a military domain.
    Military(Box<Sweep>),
    /// On a CartPole domain.
    Cartpole(Box<CartPoleExperiment>),
}

impl AnyExperiment {
    /// The experiment file after overrides.
    pub fn file(&self) -> &ExperimentFile {
        match self {
            AnyExperiment::Military(s) => &s.base.file,
            AnyExperiment::Cartpole(c) => &c.file,
        }
    }

    /// The experiment file as shown to the user.
    pub fn display(&self) -> &str {
        match self {
            AnyExperiment::Military(s) => &s.base.display,
            AnyExperiment::Cartpole(c) => &c.display,
        }
    }
}

/// Loads an experiment on the plug-in its domain names; `sweeps` are refused on CartPole.
pub fn load_any_experiment(
    path: &Path,
    overrides: &[String],
    sweeps: &[String],
) -> Result<AnyExperiment, Vec<ConfigError>> {
    // The plug-in is the one of the domain after `--set` (which may name another domain).
    let mut doc = load_with_extends(path, None, &rewrite_experiment_paths)?;
    load::apply_overrides(&mut doc, &load::parse_overrides(overrides)?)?;
    if experiment_plugin(&doc) != Some(Plugin::Cartpole) {
        return load_sweep(path, overrides, sweeps).map(|s| AnyExperiment::Military(Box::new(s)));
    }
    let swept = doc
        .value
        .as_mapping()
        .is_some_and(|m| m.contains_key("sweep"));
    if swept || !sweeps.is_empty() {
        let e = ConfigError::file_level(
            &doc.display(),
            "sweeps over a CartPole experiment are not supported yet",
        )
        .expected("no `sweep:` section and no --sweep on a cartpole experiment");
        return Err(vec![e]);
    }
    resolve_cartpole_experiment(&doc).map(|c| AnyExperiment::Cartpole(Box::new(c)))
}

/// The plug-in of the domain an experiment document names, if it names a readable one.
/// The keys of an experiment document its loaders take off before the schema sees it.
const EXPERIMENT_DOCUMENT_KEYS: &[&str] = &["extends", "sweep"];

fn experiment_plugin(doc: &Loaded) -> Option<Plugin> {
    let dir = doc.value.as_mapping()?.get("domain")?.as_str()?;
    plugin_of(&Path::new(dir).join("domain.yaml"), None).ok()
}

fn resolve_cartpole_experiment(doc: &Loaded) -> Result<CartPoleExperiment, Vec<ConfigError>> {
    let mut diags = Vec::new();
    let Some(file) =
        load::deserialize_document::<ExperimentFile>(doc, &mut diags, EXPERIMENT_DOCUMENT_KEYS)
    else {
        return Err(diags);
    };
    validate::check_experiment(
        &mut Checker::new(doc, KeyPath::root(), &mut diags),
        &file,
        validate::Unit::Episode,
    );
    for (key, sub, why) in NOT_CARTPOLE {
        let mut at = KeyPath::root().key(key);
        if let Some(s) = sub {
            at = at.key(s);
        }
        if load::get(&doc.value, &at.0).is_some() {
            diags.push(
                doc.diag(
                    &at,
                    format!("does not apply to a CartPole experiment: {why}"),
                )
                .expected("no such key in an experiment on a cartpole domain"),
            );
        }
    }
    let domain_at = KeyPath::root().key("domain");
    let domain = load_cartpole_domain(Path::new(&file.domain), Some((doc, &domain_at)))
        .map_err(|mut e| diags.append(&mut e))
        .ok();
    let mut novelties = Vec::new();
    for (i, raw) in file.novelties.iter().enumerate() {
        let at = KeyPath::root().key("novelties").index(i);
        let entry = match novelty_document(doc, &at, raw) {
            Err(mut e) => {
                diags.append(&mut e);
                continue;
            }
            Ok(None) => ("none".to_string(), None),
            Ok(Some((ndoc, default_name))) => {
                if doc_plugin(&ndoc) != Some(Plugin::Cartpole.name()) {
                    diags.push(wrong_plugin_novelty(doc, &at, Plugin::Cartpole));
                    continue;
                }
                let Some(mut n) = type_cartpole_novelty(&ndoc, default_name, &mut diags) else {
                    continue;
                };
                if let Some(onset) = file.injection {
                    n.onset = onset;
                } else {
                    let mut c = Checker::new(&ndoc, KeyPath::root(), &mut diags);
                    validate::check_onset(
                        &mut c,
                        &KeyPath::root().key("onset"),
                        n.onset,
                        file.battles,
                        validate::Unit::Episode,
                    );
                }
                if let Some(x) = file.strength {
                    fix_strength(doc, x, &n.name, &mut n.strength, &mut diags);
                    n.levels = None;
                }
                (n.name.clone(), Some(n))
            }
        };
        if let Some(j) = novelties.iter().position(|(name, _)| *name == entry.0) {
            diags.push(
                doc.diag(
                    &at,
                    format!(
                        "novelty name `{}` is already used by novelties[{j}]",
                        entry.0
                    ),
                )
                .expected("unique novelty names (set `name:` in an inline novelty)"),
            );
        }
        novelties.push(entry);
    }
    let mut mmos = Vec::new();
    if let Some(d) = &domain {
        let set = match &file.mmo.file {
            Some(p) => {
                let at = KeyPath::root().key("mmo").key("file");
                load_mmo_file(Path::new(p), Some((doc, &at)), Plugin::Cartpole)
                    .map_err(|mut e| diags.append(&mut e))
                    .ok()
            }
            None => Some(d.mmo.clone()),
        };
        if let Some(set) = set {
            mmos = select_mmos(doc, &set, file.mmo.only.as_deref(), &mut diags);
        }
    }
    match (diags.is_empty(), domain) {
        (true, Some(domain)) => Ok(CartPoleExperiment {
            display: doc.display(),
            file,
            domain,
            mmos,
            novelties,
        }),
        _ => Err(diags),
    }
}

/// The error of a novelty entry written for another plug-in than the experiment's domain.
fn wrong_plugin_novelty(doc: &Loaded, at: &KeyPath, want: Plugin) -> ConfigError {
    let other = Plugin::ALL.into_iter().find(|p| *p != want).unwrap_or(want);
    doc.diag(
        at,
        format!(
            "a {} novelty in an experiment on a {} domain",
            other.name(),
            want.name()
        ),
    )
    .expected(match want {
        Plugin::Military => "a military novelty file (without `plugin:`)".to_string(),
        Plugin::Cartpole => "a novelty file with `plugin: cartpole`".to_string(),
    })
}

/// The `plugin:` a document names at its top level, if any.
fn doc_plugin(doc: &Loaded) -> Option<&str> {
    doc.value.as_mapping()?.get("plugin")?.as_str()
}

/// Types and checks a CartPole novelty document.
fn type_cartpole_novelty(
    doc: &Loaded,
    default_name: Option<String>,
    diags: &mut Vec<ConfigError>,
) -> Option<cartpole::CartPoleNovelty> {
    let file = deserialize_collect::<cartpole::CartPoleNoveltyFile>(doc, &KeyPath::root(), diags)?;
    cartpole::check_novelty(
        &mut Checker::new(doc, KeyPath::root(), diags),
        &file,
        default_name,
    )
}

/// Types and checks a novelty document; `scenario` enables the cross-file checks.
fn type_novelty(
    doc: &Loaded,
    default_name: Option<String>,
    injection: Option<experiment::Onset>,
    scenario: Option<&Scenario>,
    diags: &mut Vec<ConfigError>,
) -> Option<Novelty> {
    let file = deserialize_collect::<NoveltyFile>(doc, &KeyPath::root(), diags)?;
    let before = diags.len();
    validate::check_novelty(&mut Checker::new(doc, KeyPath::root(), diags), &file);
    let params = type_params(doc, file.variant, diags)?;
    if let Some(s) = scenario {
        validate::check_novelty_params(&mut Checker::new(doc, KeyPath::root(), diags), &params, s);
    }
    if diags.len() > before {
        return None;
    }
    Some(Novelty {
        name: file
            .name
            .clone()
            .or(default_name)
            .unwrap_or_else(|| file.variant.name().to_string()),
        class: file.class,
        variant: file.variant,
        onset: injection.unwrap_or(file.onset),
        strength: file.strength,
        params,
    })
}

fn type_params(
    doc: &Loaded,
    variant: NoveltyVariant,
    diags: &mut Vec<ConfigError>,
) -> Option<NoveltyParams> {
    let at = KeyPath::root().key("params");
    Some(match variant {
        NoveltyVariant::NoFireEntity => {
            NoveltyParams::NoFireEntity(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::SamRange => NoveltyParams::SamRange(deserialize_collect(doc, &at, diags)?),
        NoveltyVariant::SamMobile => {
            NoveltyParams::SamMobile(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::TargetHardening => {
            NoveltyParams::TargetHardening(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::NoFireZone => {
            NoveltyParams::NoFireZone(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::CommShrink => {
            NoveltyParams::CommShrink(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::WeatherZone => {
            NoveltyParams::WeatherZone(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::DroneSwarm => {
            NoveltyParams::DroneSwarm(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::PatrolShift => {
            NoveltyParams::PatrolShift(deserialize_collect(doc, &at, diags)?)
        }
        NoveltyVariant::AdvancedFighter => {
            NoveltyParams::AdvancedFighter(deserialize_collect(doc, &at, diags)?)
        }
    })
}

/// Loads a typed, checked document of type `T` from `path` (with `extends:`).
fn load_typed<T: serde::de::DeserializeOwned>(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
    rewrite: &dyn Fn(&mut Value, &Path),
    check: &dyn Fn(&mut Checker, &T, &Loaded),
) -> Result<(T, Loaded), Vec<ConfigError>> {
    let doc = load_with_extends(path, site, rewrite)?;
    let mut diags = Vec::new();
    let Some(t) = deserialize_collect::<T>(&doc, &KeyPath::root(), &mut diags) else {
        return Err(diags);
    };
    check(
        &mut Checker::new(&doc, KeyPath::root(), &mut diags),
        &t,
        &doc,
    );
    if diags.is_empty() {
        Ok((t, doc))
    } else {
        Err(diags)
    }
}

/// Loads and checks a scenario file.
pub fn load_scenario(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<Scenario, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, s, _| {
        validate::check_scenario(c, s)
    })
    .map(|x| x.0)
}

/// Loads and checks an MMO file.
pub fn load_mmo_file(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
    plugin: Plugin,
) -> Result<MmoFile, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, m: &MmoFile, _| {
        validate::check_mmos(c, m, plugin);
        if plugin == Plugin::Cartpole {
            for (i, mmo) in m.mmos.iter().enumerate() {
                cartpole::check_mmo(c, &KeyPath::root().key("mmos").index(i), mmo);
            }
        }
    })
    .map(|x| x.0)
}

/// Loads and checks an observation mapping.
fn load_observation(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<ObservationMapping, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, o, _| {
        validate::check_observation(c, o)
    })
    .map(|x| x.0)
}

/// Loads and checks a medium-fidelity preset.
pub fn load_medium(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<MediumPreset, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, p: &MediumPreset, d| {
        validate::check_preset(c, &d.value, p.fidelity, Some(Fidelity::Medium));
        if p.weather.stay + p.weather.displace > 1.0 {
            c.err(
                &KeyPath::root().key("weather"),
                "stay + displace exceeds 1",
                "stay + displace ≤ 1",
            );
        }
        if p.max_ticks == 0 {
            c.err(&KeyPath::root().key("max_ticks"), "is 0", "max_ticks ≥ 1");
        }
    })
    .map(|x| x.0)
}

/// Loads and checks a high-fidelity preset.
pub fn load_high(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<HighPreset, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, p: &HighPreset, d| {
        validate::check_preset(c, &d.value, p.fidelity, Some(Fidelity::High));
        let k = &p.kinematics;
        if !(k.min_speed_mps <= k.cruise_speed_mps
            && k.cruise_speed_mps <= k.max_speed_mps
            && k.min_speed_mps > 0.0)
        {
            c.err(
                &KeyPath::root().key("kinematics"),
                "speeds out of order",
                "0 < min_speed_mps ≤ cruise_speed_mps ≤ max_speed_mps",
            );
        }
        if p.dt_s <= 0.0 {
            c.err(&KeyPath::root().key("dt_s"), "must be positive", "dt_s > 0");
        }
    })
    .map(|x| x.0)
}

/// Loads and checks a route file (`hydra-exp sim`); with a scenario, also its geometry
/// and entity references.
pub fn load_route(
    path: &Path,
    scenario: Option<&Scenario>,
) -> Result<route::RouteFile, Vec<ConfigError>> {
    load_typed(path, None, &no_rewrite, &|c, r, _| {
        route::check_route_file(c, r, scenario)
    })
    .map(|x| x.0)
}

/// Loads a domain folder (its domain.yaml and everything it names) and checks it.
pub fn load_domain(
    dir: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<DomainFolder, Vec<ConfigError>> {
    match load_any_domain(dir, site)? {
        AnyDomain::Military(d) => Ok(*d),
        AnyDomain::Cartpole(d) => Err(vec![not_military(&d.manifest.name, site)]),
    }
}

/// The error of an experiment whose domain is another plug-in's than the military one.
fn not_military(name: &str, site: Option<(&Loaded, &KeyPath)>) -> ConfigError {
    let message = format!(
        "domain `{name}` is a cartpole domain, where a military one is needed (a sweep's \
         points, and `hydra-exp sim`, stay on one plug-in)"
    );
    match site {
        Some((doc, at)) => doc.diag(at, message),
        None => ConfigError::file_level(name, message),
    }
    .expected("a domain folder with `plugin: military`")
}

/// Loads a domain folder by the plug-in its domain.yaml names.
pub fn load_any_domain(
    dir: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<AnyDomain, Vec<ConfigError>> {
    let manifest_path = dir.join("domain.yaml");
    match plugin_of(&manifest_path, site)? {
        Plugin::Military => {
            load_military_domain(dir, site).map(|d| AnyDomain::Military(Box::new(d)))
        }
        Plugin::Cartpole => {
            load_cartpole_domain(dir, site).map(|d| AnyDomain::Cartpole(Box::new(d)))
        }
    }
}

/// The plug-in a domain.yaml names (`military` without `plugin:`).
fn plugin_of(
    manifest_path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<Plugin, Vec<ConfigError>> {
    let doc = load_with_extends(manifest_path, site, &no_rewrite)?;
    let at = KeyPath::root().key("plugin");
    match doc.value.as_mapping().and_then(|m| m.get("plugin")) {
        None => Ok(Plugin::Military),
        Some(v) => {
            let names: Vec<&str> = Plugin::ALL.iter().map(|p| p.name()).collect();
            let expected = format!("one of {}", names.join(", "));
            let Some(name) = v.as_str() else {
                return Err(vec![doc
                    .diag(&at, format!("a plug-in name, found {}", load::kind_name(v)))
                    .expected(expected)]);
            };
            Plugin::parse(name).ok_or_else(|| {
                let mut e = doc
                    .diag(&at, format!("unknown plug-in `{name}`"))
                    .expected(expected);
                if let Some(s) = crate::diagnostic::did_you_mean(name, names.iter().copied()) {
                    e = e.help(format!("did you mean `{s}`?"));
                }
                vec![e]
            })
        }
    }
}

/// SHA-256 of a file no larger than the read limit, if it can be read.
fn file_sha256(path: &Path) -> Option<String> {
    match std::fs::metadata(path) {
        Ok(m) if m.len() <= load::MAX_FILE_BYTES => {
            std::fs::read(path).ok().map(|b| hex(&Sha256::digest(&b)))
        }
        _ => None,
    }
}

/// The plug-in's planning step on the folder's PDDL+ domain at `path`, for the manifest
/// `doc` ([`domains::planning::check`](crate::domains::planning::check)): an error at the
/// manifest's `pddl` key when the file cannot be read, does not parse or check, lacks an
/// action the plug-in reads its commands from, or does not ground the problem the plug-in
/// writes from the folder's prior. Catches a domain edited out of step with its plug-in
/// before any run, not in every run.
fn check_planning<M: crate::domains::planning::PlanningModel>(
    doc: &Loaded,
    path: &Path,
    m: &M,
    situation: &M::Situation,
) -> Option<ConfigError> {
    let at = KeyPath::root().key("pddl");
    let file = path.display().to_string();
    let expected = "a PDDL+ domain the plug-in can plan and act with";
    let fail = |why: String| Some(doc.diag(&at, why).expected(expected));
    // The configuration reader's bound and UTF-8 check, as for every file config reads.
    let Ok(load::Source { text, .. }) = load::read_source(path) else {
        return fail(format!("cannot read `{file}`"));
    };
    let domain = match crate::pddl::parse_domain(&text, &file) {
        Ok(d) => d,
        Err(d) => return fail(format!("`{file}` does not parse:\n{d}")),
    };
    let diags = crate::pddl::check::check_domain(&domain, Default::default());
    if crate::pddl::check::has_errors(&diags) {
        let shown: Vec<String> = diags.iter().map(|d| d.to_string()).collect();
        return fail(format!("`{file}` does not check:\n{}", shown.join("\n")));
    }
    crate::domains::planning::check(m, situation, &domain)
        .err()
        .and_then(|e| fail(format!("`{file}`: {e}")))
}

/// Loads and checks a CartPole domain folder: its manifest, MMO set, presets and PDDL+
/// domain (which must exist: the controller plans with it).
pub fn load_cartpole_domain(
    dir: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<CartPoleFolder, Vec<ConfigError>> {
    let manifest_path = dir.join("domain.yaml");
    let (manifest, doc) = load_typed::<cartpole::CartPoleManifest>(
        &manifest_path,
        site,
        &rewrite_manifest_paths,
        &|_, _, _| {},
    )?;
    let mut diags = Vec::new();
    // The manifest's own checks do not stop the files it names from being checked too.
    cartpole::check_manifest(
        &mut Checker::new(&doc, KeyPath::root(), &mut diags),
        &manifest,
    );
    let at = |k: &str| KeyPath::root().key(k);
    let mmo = load_mmo_file(
        Path::new(&manifest.mmo),
        Some((&doc, &at("mmo"))),
        Plugin::Cartpole,
    )
    .map_err(|mut e| diags.append(&mut e))
    .ok();
    let fid = |k: &str| KeyPath::root().key("fidelity").key(k);
    let mut preset = |f: Fidelity| {
        let path = match f {
            Fidelity::Medium => &manifest.fidelity.medium,
            Fidelity::High => &manifest.fidelity.high,
        };
        load_cartpole_preset(Path::new(path), Some((&doc, &fid(f.name()))), Some(f))
            .map_err(|mut e| diags.append(&mut e))
            .ok()
    };
    let medium = preset(Fidelity::Medium);
    let high = preset(Fidelity::High);
    let pddl_path = PathBuf::from(&manifest.pddl);
    let pddl_sha256 = file_sha256(&pddl_path);
    if pddl_sha256.is_none() {
        diags.push(
            doc.diag(&at("pddl"), format!("cannot read `{}`", manifest.pddl))
                .expected("the PDDL+ domain file the controller plans with"),
        );
    } else if let Some(preset) = &medium {
        use crate::domains::cartpole::planning::StepPlanning;
        use crate::domains::cartpole::problem::Horizon;
        let step = StepPlanning {
            model: manifest.prior,
            horizon: Horizon {
                steps: manifest.control.horizon_steps,
                tau: preset.tau_s,
            },
            limits: crate::domains::cartpole::control::ControlOptions::default().limits,
        };
        diags.extend(check_planning(
            &doc,
            &pddl_path,
            &step,
            &StepPlanning::at_rest(),
        ));
    }
    match (mmo, medium, high, pddl_sha256) {
        (Some(mmo), Some(medium), Some(high), Some(pddl_sha256)) if diags.is_empty() => {
            Ok(CartPoleFolder {
                dir: load::normalize(dir),
                manifest,
                mmo,
                medium,
                high,
                pddl_sha256,
                pddl_path,
            })
        }
        _ => Err(diags),
    }
}

/// Loads and checks a CartPole preset file; `fidelity`, when given, is the preset the
/// referring manifest expects.
pub fn load_cartpole_preset(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
    fidelity: Option<Fidelity>,
) -> Result<crate::domains::cartpole::preset::Preset, Vec<ConfigError>> {
    load_typed(path, site, &no_rewrite, &|c, p, _| {
        cartpole::check_preset(c, p, fidelity.map(Fidelity::name))
    })
    .map(|x| x.0)
}

/// Loads and checks a military domain folder.
fn load_military_domain(
    dir: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<DomainFolder, Vec<ConfigError>> {
    let manifest_path = dir.join("domain.yaml");
    let (manifest, doc) =
        load_typed::<DomainManifest>(&manifest_path, site, &rewrite_manifest_paths, &|_, _, _| {})?;
    let mut diags = Vec::new();
    let at = |k: &str| KeyPath::root().key(k);
    let scenario = load_scenario(Path::new(&manifest.scenario), Some((&doc, &at("scenario"))))
        .map_err(|mut e| diags.append(&mut e))
        .ok();
    let mmo = load_mmo_file(
        Path::new(&manifest.mmo),
        Some((&doc, &at("mmo"))),
        Plugin::Military,
    )
    .map_err(|mut e| diags.append(&mut e))
    .ok();
    let observation = load_observation(
        Path::new(&manifest.observation),
        Some((&doc, &at("observation"))),
    )
    .map_err(|mut e| diags.append(&mut e))
    .ok();
    let fid = |k: &str| KeyPath::root().key("fidelity").key(k);
    let medium = load_medium(
        Path::new(&manifest.fidelity.medium),
        Some((&doc, &fid("medium"))),
    )
    .map_err(|mut e| diags.append(&mut e))
    .ok();
    let high = load_high(
        Path::new(&manifest.fidelity.high),
        Some((&doc, &fid("high"))),
    )
    .map_err(|mut e| diags.append(&mut e))
    .ok();
    // The PDDL domain's content feeds the run ids; it must serve the agent's planning
    // step on the folder's prior.
    let pddl_path = PathBuf::from(&manifest.pddl);
    let pddl_sha256 = file_sha256(&pddl_path);
    if let (Some(scenario), Some(medium)) = (&scenario, &medium) {
        use crate::domains::military::agent::planning::{prior, BattlePlanning};
        let model = prior(scenario, medium);
        diags.extend(check_planning(&doc, &pddl_path, &BattlePlanning, &model));
    }
    match (scenario, mmo, observation, medium, high) {
        (Some(scenario), Some(mmo), Some(observation), Some(medium), Some(high))
            if diags.is_empty() =>
        {
            Ok(DomainFolder {
                dir: load::normalize(dir),
                manifest,
                scenario,
                mmo,
                observation,
                medium,
                high,
                pddl_sha256,
                pddl_path,
            })
        }
        _ => Err(diags),
    }
}

/// Lower-case hexadecimal of bytes.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The kinds of configuration file `validate` understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// `experiments/*.yaml`
    Experiment,
    /// `novelties/*.yaml`
    Novelty,
    /// `domains/<name>/domain.yaml`
    Domain,
    /// `domains/<name>/scenario.yaml`
    Scenario,
    /// `domains/<name>/mmo.yaml`
    Mmo,
    /// `domains/<name>/observation.yaml`
    Observation,
    /// `domains/<name>/fidelity/medium.yaml`
    MediumPreset,
    /// `domains/<name>/fidelity/high.yaml`
    HighPreset,
    /// `domains/<name>/routes/*.yaml`
    Route,
    /// `domains/<name>/fidelity/*.yaml` of a CartPole folder
    CartPolePreset,
    /// `domains/<name>/mmo.yaml` of a CartPole folder
    CartPoleMmo,
}

impl FileKind {
    /// A name for messages.
    pub fn name(self) -> &'static str {
        match self {
            FileKind::Experiment => "experiment",
            FileKind::Novelty => "novelty",
            FileKind::Domain => "domain manifest",
            FileKind::Scenario => "scenario",
            FileKind::Mmo => "MMO set",
            FileKind::Observation => "observation mapping",
            FileKind::MediumPreset => "medium-fidelity preset",
            FileKind::HighPreset => "high-fidelity preset",
            FileKind::Route => "route",
            FileKind::CartPolePreset => "CartPole preset",
            FileKind::CartPoleMmo => "CartPole MMO set",
        }
    }
}

/// The plug-in of the domain folder a file sits in (its folder, or the folder above for
/// `fidelity/` and `routes/`): the `plugin:` of the nearest domain.yaml, `military` when
/// there is none or it does not say. A domain.yaml that cannot be read counts as
/// military here; validating the folder itself reports why.
fn folder_plugin(path: &Path) -> Plugin {
    path.ancestors()
        .skip(1)
        .take(2)
        .map(|d| d.join("domain.yaml"))
        .find(|m| m.is_file())
        .and_then(|m| plugin_of(&m, None).ok())
        .unwrap_or_default()
}

/// Decides what kind of file `path` is: by its name and folder first (domain.yaml,
/// scenario.yaml, mmo.yaml, observation.yaml, fidelity/, novelties/, experiments/, routes/), then
/// by a distinctive top-level key; the presets and MMO set of a CartPole folder are
/// CartPole's. A directory is a domain folder.
fn detect_kind(path: &Path) -> FileKind {
    let kind = detect_military_kind(path);
    match kind {
        FileKind::MediumPreset | FileKind::HighPreset | FileKind::Mmo
            if folder_plugin(path) == Plugin::Cartpole =>
        {
            if kind == FileKind::Mmo {
                FileKind::CartPoleMmo
            } else {
                FileKind::CartPolePreset
            }
        }
        k => k,
    }
}

/// [`detect_kind`] before looking at the folder's plug-in.
fn detect_military_kind(path: &Path) -> FileKind {
    if path.is_dir() {
        return FileKind::Domain;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let parent = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match name.as_str() {
        "domain.yaml" => return FileKind::Domain,
        "scenario.yaml" => return FileKind::Scenario,
        "mmo.yaml" => return FileKind::Mmo,
        "observation.yaml" => return FileKind::Observation,
        _ => {}
    }
    let by_content = || -> Option<FileKind> {
        let src = load::read_source(path).ok()?;
        let v: Value = yaml_serde::from_str(&src.text).ok()?;
        let m = v.as_mapping()?;
        let has = |k: &str| m.contains_key(k);
        Some(if has("fidelity") && !has("novelties") {
            match m.get("fidelity").and_then(Value::as_str) {
                Some("high") => FileKind::HighPreset,
                _ => FileKind::MediumPreset,
            }
        } else if has("variant") || (has("class") && has("strength")) {
            FileKind::Novelty
        } else if has("grid") {
            FileKind::Scenario
        } else if has("mmos") {
            FileKind::Mmo
        } else if has("terminal") {
            FileKind::Observation
        } else if has("pddl") {
            FileKind::Domain
        } else if has("moves") && has("target") {
            FileKind::Route
        } else {
            FileKind::Experiment
        })
    };
    match parent.as_str() {
        "fidelity" => match by_content() {
            Some(k @ (FileKind::HighPreset | FileKind::MediumPreset)) => k,
            _ if name.starts_with("high") => FileKind::HighPreset,
            _ => FileKind::MediumPreset,
        },
        "novelties" => FileKind::Novelty,
        "routes" => FileKind::Route,
        "experiments" => FileKind::Experiment,
        _ => by_content().unwrap_or(FileKind::Experiment),
    }
}

/// Validates one file of any kind; `overrides` and `sweeps` apply to experiments only (every
/// point of the sweep is checked).
pub fn validate_path(
    path: &Path,
    overrides: &[String],
    sweeps: &[String],
) -> Result<FileKind, Vec<ConfigError>> {
    let kind = detect_kind(path);
    match kind {
        FileKind::Experiment => load_any_experiment(path, overrides, sweeps).map(|_| kind),
        FileKind::Novelty => {
            let doc = load_with_extends(path, None, &no_rewrite)?;
            let mut diags = Vec::new();
            let n = if doc_plugin(&doc) == Some("cartpole") {
                type_cartpole_novelty(&doc, None, &mut diags).map(|_| ())
            } else {
                type_novelty(&doc, None, None, None, &mut diags).map(|_| ())
            };
            if n.is_some() && diags.is_empty() {
                Ok(kind)
            } else {
                Err(diags)
            }
        }
        FileKind::Domain => {
            let dir = if path.is_dir() {
                path.to_path_buf()
            } else {
                path.parent().map(Path::to_path_buf).unwrap_or_default()
            };
            load_any_domain(&dir, None).map(|_| kind)
        }
        FileKind::CartPolePreset => load_cartpole_preset(path, None, None).map(|_| kind),
        FileKind::CartPoleMmo => load_mmo_file(path, None, Plugin::Cartpole).map(|_| kind),
        FileKind::Scenario => load_scenario(path, None).map(|_| kind),
        FileKind::Mmo => load_mmo_file(path, None, Plugin::Military).map(|_| kind),
        FileKind::Observation => load_observation(path, None).map(|_| kind),
        FileKind::MediumPreset => load_medium(path, None).map(|_| kind),
        FileKind::HighPreset => load_high(path, None).map(|_| kind),
        FileKind::Route => {
            // domains/<name>/routes/x.yaml flies on domains/<name>/scenario.yaml.
            let scenario_path = path
                .parent()
                .and_then(Path::parent)
                .map(|d| d.join("scenario.yaml"))
                .filter(|p| p.is_file());
            let scenario = match scenario_path {
                Some(p) => Some(load_scenario(&p, None)?),
                None => None,
            };
            load_route(path, scenario.as_ref()).map(|_| kind)
        }
    }
}
