//! Reading configuration files: bounded, UTF-8-checked reads; YAML through `yaml_serde`;
//! `extends:` merging; `--set` overrides; typed deserialisation that reports every
//! structural error of a document, each located at its file, line and column.
//!
//! Invariants: nothing here panics on input (sizes are bounded before reading, YAML
//! nesting and alias expansion are bounded by the parser, every error is a value);
//! relative references are resolved against the file that holds them, before merging,
//! so a base file's paths keep pointing where its author meant.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use serde::de::{
    self, DeserializeOwned, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor,
};
use yaml_serde::{Mapping, Value};

use super::diag::{backticked, ConfigError, KeyPath, Location, Seg};
use crate::diagnostic::did_you_mean;

/// Configuration files larger than this are refused before they are read.
pub const MAX_FILE_BYTES: u64 = 4 * 1024 * 1024;
/// `extends:` chains longer than this are refused (cycles are caught before that).
const MAX_EXTENDS_DEPTH: usize = 16;
/// At most this many structural errors are collected from one document.
const MAX_ERRORS_PER_DOCUMENT: usize = 50;

/// The text of one configuration file.
#[derive(Debug)]
pub struct Source {
    /// The path as shown to the user (lexically normalised, relative when given relative).
    pub display: String,
    /// The path used to open the file.
    pub path: PathBuf,
    /// The whole text.
    pub text: String,
}

impl Source {
    /// The text of 1-based line `n`.
    pub fn line(&self, n: usize) -> Option<String> {
        if n == 0 {
            return None;
        }
        self.text.lines().nth(n - 1).map(str::to_string)
    }

    /// The directory that relative references in this file are resolved against.
    pub fn dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }
}

/// One `--set key=value` override from the command line.
#[derive(Debug, Clone)]
pub struct Override {
    /// The key path it sets.
    pub path: KeyPath,
    /// The value, parsed as YAML.
    pub value: Value,
    /// The argument as typed, for diagnostics.
    pub arg: String,
    /// Where the value was written, when not on the command line (a `sweep:` value in a
    /// file); errors in it point there.
    pub site: Option<Location>,
    /// Where its key was written (errors about the key itself point there).
    pub key_site: Option<Location>,
}

impl Override {
    /// Where the value was written: its site, or the `--set` argument.
    fn location(&self) -> Location {
        self.site.clone().unwrap_or_else(|| Location {
            file: format!("--set {}", self.arg),
            line: 0,
            column: 0,
            excerpt: None,
        })
    }
}

/// Where the values of a merged document came from, highest priority first.
#[derive(Debug, Clone)]
pub enum Origin {
    /// Command-line overrides.
    Overrides(Vec<Override>),
    /// A file; the document's root sits at `prefix` inside it (inline sub-documents).
    File {
        /// The file.
        source: Arc<Source>,
        /// Where the document's root is inside the file.
        prefix: KeyPath,
    },
}

/// A document after `extends:` merging and overrides, with its origins for locating errors.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The merged value.
    pub value: Value,
    /// Origins, highest priority first.
    pub origins: Vec<Origin>,
}

impl Loaded {
    /// The primary file of the document (the one the user named).
    fn primary(&self) -> Option<&Arc<Source>> {
        self.origins.iter().find_map(|o| match o {
            Origin::File { source, .. } => Some(source),
            Origin::Overrides(_) => None,
        })
    }

    /// The display name of the primary file.
    pub fn display(&self) -> String {
        self.primary()
            .map(|s| s.display.clone())
            .unwrap_or_else(|| "<command line>".to_string())
    }

    /// The directory relative references are resolved against.
    pub fn dir(&self) -> PathBuf {
        self.primary().map(|s| s.dir()).unwrap_or_default()
    }

    /// Locates `path` (relative to this document's root): the override that set it, or the
    /// first file that holds it, or failing that its nearest ancestor in the primary file.
    pub fn locate(&self, path: &KeyPath, on_key: bool) -> Location {
        for origin in &self.origins {
            if let Origin::Overrides(list) = origin {
                if let Some(o) = list.iter().rev().find(|o| path.starts_with(&o.path)) {
                    return match (on_key && *path == o.path, &o.key_site) {
                        (true, Some(k)) => k.clone(),
                        _ => o.location(),
                    };
                }
            }
        }
        let mut probe = path.clone();
        loop {
            for origin in &self.origins {
                if let Origin::File { source, prefix } = origin {
                    let full = prefix.join(&probe);
                    if let Some((line, column)) =
                        locate_in_text(&source.text, &full.0, on_key && probe == *path)
                    {
                        return Location {
                            file: source.display.clone(),
                            line,
                            column,
                            excerpt: source.line(line),
                        };
                    }
                }
            }
            // A key no file writes but an override sets below it (`--set planner.delta_t=1`
            // made `planner`) is the override's, not the enclosing mapping's.
            if probe == *path {
                for origin in &self.origins {
                    if let Origin::Overrides(list) = origin {
                        if let Some(o) = list.iter().rev().find(|o| o.path.starts_with(path)) {
                            return o.location();
                        }
                    }
                }
            }
            if probe.0.pop().is_none() {
                break;
            }
        }
        Location {
            file: self.display(),
            line: 0,
            column: 0,
            excerpt: None,
        }
    }

    /// The directory of the first file that holds `path`: relative paths written there
    /// resolve against it.
    pub fn holder_dir(&self, path: &KeyPath) -> Option<PathBuf> {
        self.origins.iter().find_map(|o| match o {
            Origin::File { source, prefix } => {
                locate_in_text(&source.text, &prefix.join(path).0, true).map(|_| source.dir())
            }
            Origin::Overrides(_) => None,
        })
    }

    /// A diagnostic at `path`.
    pub fn diag(&self, path: &KeyPath, message: impl Into<String>) -> ConfigError {
        ConfigError {
            location: self.locate(path, false),
            key_path: Some(path.clone()),
            message: message.into(),
            expected: None,
            help: None,
        }
    }

    /// The sub-document at `path`, keeping origins (for inline documents).
    pub fn sub(&self, path: &KeyPath) -> Option<Loaded> {
        let value = get(&self.value, &path.0)?.clone();
        let origins = self
            .origins
            .iter()
            .filter_map(|o| match o {
                Origin::File { source, prefix } => Some(Origin::File {
                    source: source.clone(),
                    prefix: prefix.join(path),
                }),
                Origin::Overrides(list) => {
                    let inner: Vec<Override> = list
                        .iter()
                        .filter(|o| o.path.starts_with(path))
                        .map(|o| Override {
                            path: KeyPath(o.path.0[path.0.len()..].to_vec()),
                            value: o.value.clone(),
                            arg: o.arg.clone(),
                            site: o.site.clone(),
                            key_site: o.key_site.clone(),
                        })
                        .collect();
                    (!inner.is_empty()).then_some(Origin::Overrides(inner))
                }
            })
            .collect();
        Some(Loaded { value, origins })
    }
}

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// No such file.
    NotFound,
    /// The path is a directory.
    IsDirectory,
    /// Larger than [`MAX_FILE_BYTES`].
    TooLarge(u64),
    /// Some other I/O error.
    Io(std::io::Error),
    /// Not UTF-8; 1-based line and column of the first bad byte.
    NotUtf8 {
        /// Line of the first invalid byte.
        line: usize,
        /// Column of the first invalid byte.
        column: usize,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::NotFound => f.write_str("file not found"),
            ReadError::IsDirectory => f.write_str("is a directory, not a file"),
            ReadError::TooLarge(n) => write!(
                f,
                "file is {n} bytes; configuration files are limited to {MAX_FILE_BYTES} bytes"
            ),
            ReadError::Io(e) => write!(f, "cannot read: {e}"),
            ReadError::NotUtf8 { .. } => f.write_str("file is not valid UTF-8"),
        }
    }
}

/// Lexically normalises a path (`a/../b` → `b`), without touching the file system.
pub fn normalize(path: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            other => out.push(other),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

/// Reads a file with a size bound and a UTF-8 check.
pub fn read_source(path: &Path) -> Result<Source, ReadError> {
    let display = normalize(path).display().to_string();
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(ReadError::NotFound),
        Err(e) => return Err(ReadError::Io(e)),
    };
    if meta.is_dir() {
        return Err(ReadError::IsDirectory);
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge(bytes.len() as u64));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source {
            display,
            path: path.to_path_buf(),
            text,
        }),
        Err(e) => {
            let bytes = e.as_bytes();
            let at = e.utf8_error().valid_up_to();
            let before = &bytes[..at];
            let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
            let line_start = before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |p| p + 1);
            let column = String::from_utf8_lossy(&before[line_start..])
                .chars()
                .count()
                + 1;
            Err(ReadError::NotUtf8 { line, column })
        }
    }
}

/// A diagnostic for a read failure of `path`, at `site` if a reference named it.
pub fn read_error_diag(
    path: &Path,
    err: &ReadError,
    site: Option<(&Loaded, &KeyPath)>,
) -> ConfigError {
    let shown = normalize(path).display().to_string();
    match (err, site) {
        (ReadError::NotUtf8 { line, column }, _) => ConfigError {
            location: Location {
                file: shown,
                line: *line,
                column: *column,
                excerpt: None,
            },
            key_path: None,
            message: err.to_string(),
            expected: Some("UTF-8 text".into()),
            help: None,
        },
        (_, Some((doc, at))) => {
            let mut d = doc.diag(at, format!("`{shown}`: {err}"));
            if matches!(err, ReadError::NotFound) {
                d = d.expected("a path relative to the file that holds the reference");
            }
            d
        }
        (_, None) => ConfigError::file_level(&shown, err.to_string()),
    }
}

/// Parses a YAML document to a value; errors carry the parser's location.
pub fn parse_yaml(source: &Source) -> Result<Value, Box<ConfigError>> {
    match yaml_serde::from_str::<Value>(&source.text) {
        Ok(v) => Ok(v),
        Err(e) => {
            let raw = e.to_string();
            let msg = strip_location(&raw);
            let (mut line, mut column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
            if let Some(key) = msg.strip_prefix("duplicate entry with key ") {
                // The parser points at the mapping; point at the second occurrence instead.
                if let Some(l) = second_occurrence(&source.text, key.trim_matches('"')) {
                    (line, column) = l;
                }
            }
            let mut d = ConfigError {
                location: Location {
                    file: source.display.clone(),
                    line,
                    column,
                    excerpt: source.line(line),
                },
                key_path: None,
                message: format!("invalid YAML: {msg}"),
                expected: None,
                help: None,
            };
            if msg.contains("recursion limit") {
                d = d.help("nesting is limited to 128 levels");
            } else if msg.contains("repetition limit") {
                d = d.help(
                    "aliases expand to too many nodes (an alias bomb?); write the values out",
                );
            }
            Err(Box::new(d))
        }
    }
}

fn second_occurrence(text: &str, key: &str) -> Option<(usize, usize)> {
    let mut hits = text.lines().enumerate().filter_map(|(i, l)| {
        let trimmed = l.trim_start();
        let rest = trimmed
            .strip_prefix(key)
            .or_else(|| trimmed.strip_prefix(&format!("\"{key}\"")))?;
        rest.trim_start()
            .starts_with(':')
            .then_some((i + 1, l.len() - trimmed.len() + 1))
    });
    hits.next()?;
    hits.next()
}

fn strip_location(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// Reads and parses one file into a document whose only origin is that file, requiring a
/// mapping at the top level.
pub fn load_file(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
) -> Result<Loaded, Vec<ConfigError>> {
    let source = read_source(path).map_err(|e| vec![read_error_diag(path, &e, site)])?;
    let value = parse_yaml(&source).map_err(|d| vec![*d])?;
    let source = Arc::new(source);
    match value {
        Value::Mapping(_) => Ok(Loaded {
            value,
            origins: vec![Origin::File {
                source,
                prefix: KeyPath::root(),
            }],
        }),
        Value::Null => Err(vec![ConfigError::file_level(
            &source.display,
            "the file is empty",
        )
        .expected("a YAML mapping of keys to values")]),
        other => Err(vec![ConfigError {
            location: Location {
                file: source.display.clone(),
                line: 1,
                column: 1,
                excerpt: source.line(1),
            },
            key_path: None,
            message: format!("the top level is {}", kind_name(&other)),
            expected: Some("a YAML mapping of keys to values".into()),
            help: None,
        }]),
    }
}

/// Loads a file and its `extends:` chain, merging base first. `rewrite` resolves the
/// relative path values of a file against its directory before merging.
pub fn load_with_extends(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
    rewrite: &dyn Fn(&mut Value, &Path),
) -> Result<Loaded, Vec<ConfigError>> {
    let mut chain: Vec<PathBuf> = Vec::new();
    load_chain(path, site, rewrite, &mut chain)
}

fn load_chain(
    path: &Path,
    site: Option<(&Loaded, &KeyPath)>,
    rewrite: &dyn Fn(&mut Value, &Path),
    chain: &mut Vec<PathBuf>,
) -> Result<Loaded, Vec<ConfigError>> {
    let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| normalize(path));
    if let Some(i) = chain.iter().position(|p| *p == canonical) {
        let cycle: Vec<String> = chain[i..]
            .iter()
            .chain(std::iter::once(&canonical))
            .map(|p| {
                p.file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
            })
            .collect();
        let msg = format!("`extends` forms a cycle: {}", cycle.join(" -> "));
        return Err(vec![match site {
            Some((doc, at)) => doc.diag(at, msg),
            None => ConfigError::file_level(&normalize(path).display().to_string(), msg),
        }]);
    }
    if chain.len() >= MAX_EXTENDS_DEPTH {
        let msg = format!("`extends` chain deeper than {MAX_EXTENDS_DEPTH} files");
        return Err(vec![match site {
            Some((doc, at)) => doc.diag(at, msg),
            None => ConfigError::file_level(&normalize(path).display().to_string(), msg),
        }]);
    }
    chain.push(canonical);
    let mut doc = load_file(path, site)?;
    let dir = doc.dir();
    rewrite(&mut doc.value, &dir);
    let result = extend_document(doc, rewrite, chain);
    chain.pop();
    result
}

/// Applies the `extends:` key of an already loaded document (file or inline), if any.
pub fn extend_document(
    mut doc: Loaded,
    rewrite: &dyn Fn(&mut Value, &Path),
    chain: &mut Vec<PathBuf>,
) -> Result<Loaded, Vec<ConfigError>> {
    let at = KeyPath::root().key("extends");
    let base_ref = match &mut doc.value {
        Value::Mapping(m) => m.remove("extends"),
        _ => None,
    };
    let Some(base_ref) = base_ref else {
        return Ok(doc);
    };
    let Value::String(base_path) = base_ref else {
        return Err(vec![doc
            .diag(&at, format!("`extends` is {}", kind_name(&base_ref)))
            .expected("the path of a base file (a string)")]);
    };
    // A file's `extends` is relative to that file; an inline document's was already
    // resolved by its file's path rewrite.
    let inline = doc
        .origins
        .iter()
        .any(|o| matches!(o, Origin::File { prefix, .. } if !prefix.is_root()));
    let base_path = if inline {
        PathBuf::from(base_path)
    } else {
        normalize(&doc.dir().join(base_path))
    };
    let base = load_chain(&base_path, Some((&doc, &at)), rewrite, chain)?;
    let mut value = base.value;
    merge(&mut value, doc.value);
    let mut origins = doc.origins;
    origins.extend(base.origins);
    Ok(Loaded { value, origins })
}

/// Deep merge: mappings merge key by key, anything else in `over` replaces `base`.
pub fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// Parses `--set key=value` arguments; the value is YAML (`[medium]`, `5`, `true`).
pub fn parse_overrides(args: &[String]) -> Result<Vec<Override>, Vec<ConfigError>> {
    let mut out = Vec::new();
    let mut diags = Vec::new();
    for arg in args {
        let shown = format!("--set {arg}");
        let Some((key, raw)) = arg.split_once('=') else {
            diags.push(
                ConfigError::file_level(&shown, "an override needs `=`")
                    .expected("KEY=VALUE, e.g. --set trials=5 or --set 'fidelities=[medium]'"),
            );
            continue;
        };
        let Some(path) = KeyPath::parse_dotted(key.trim()) else {
            diags.push(
                ConfigError::file_level(&shown, format!("`{key}` is not a key path"))
                    .expected("dotted keys such as planner.delta_t or novelties[0]"),
            );
            continue;
        };
        match yaml_serde::from_str::<Value>(raw) {
            Ok(value) => out.push(Override {
                path,
                value,
                arg: arg.clone(),
                site: None,
                key_site: None,
            }),
            Err(e) => diags.push(
                ConfigError::file_level(
                    &shown,
                    format!(
                        "the value is not valid YAML: {}",
                        strip_location(&e.to_string())
                    ),
                )
                .expected("a YAML value, e.g. 5, true, medium or [medium, high]"),
            ),
        }
    }
    if diags.is_empty() {
        Ok(out)
    } else {
        Err(diags)
    }
}

/// Applies overrides to a document (last one wins) and records them as its top origin.
pub fn apply_overrides(doc: &mut Loaded, overrides: &[Override]) -> Result<(), Vec<ConfigError>> {
    if overrides.is_empty() {
        return Ok(());
    }
    let mut diags = Vec::new();
    for o in overrides {
        if let Err(msg) = set_path(&mut doc.value, &o.path.0, o.value.clone()) {
            diags.push(ConfigError::at(o.location(), msg));
        }
    }
    doc.origins.insert(0, Origin::Overrides(overrides.to_vec()));
    if diags.is_empty() {
        Ok(())
    } else {
        Err(diags)
    }
}

fn set_path(value: &mut Value, path: &[Seg], new: Value) -> Result<(), String> {
    let Some((first, rest)) = path.split_first() else {
        *value = new;
        return Ok(());
    };
    match first {
        Seg::Key(k) => {
            if value.is_null() {
                *value = Value::Mapping(Mapping::new());
            }
            let Value::Mapping(m) = value else {
                return Err(format!("cannot set `{k}` inside {}", kind_name(value)));
            };
            let key = Value::String(k.clone());
            if !m.contains_key(&key) {
                m.insert(key.clone(), Value::Null);
            }
            match m.get_mut(&key) {
                Some(slot) => set_path(slot, rest, new),
                None => Err(format!("cannot set `{k}`")),
            }
        }
        Seg::Index(i) => {
            let Value::Sequence(s) = value else {
                return Err(format!("cannot index [{i}] into {}", kind_name(value)));
            };
            let len = s.len();
            match s.get_mut(*i) {
                Some(slot) => set_path(slot, rest, new),
                None => Err(format!(
                    "index [{i}] is out of range: the list has {len} entries"
                )),
            }
        }
    }
}

/// The value at `path`, if present.
pub fn get<'a>(value: &'a Value, path: &[Seg]) -> Option<&'a Value> {
    let mut v = value;
    for seg in path {
        v = match (seg, v) {
            (Seg::Key(k), Value::Mapping(m)) => m.get(k.as_str())?,
            (Seg::Index(i), Value::Sequence(s)) => s.get(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

fn remove_at(value: &mut Value, path: &[Seg]) -> bool {
    let Some((last, parent)) = path.split_last() else {
        return false;
    };
    let mut v = value;
    for seg in parent {
        v = match (seg, v) {
            (Seg::Key(k), Value::Mapping(m)) => match m.get_mut(k.as_str()) {
                Some(x) => x,
                None => return false,
            },
            (Seg::Index(i), Value::Sequence(s)) => match s.get_mut(*i) {
                Some(x) => x,
                None => return false,
            },
            _ => return false,
        };
    }
    match (last, v) {
        (Seg::Key(k), Value::Mapping(m)) => m.remove(k.as_str()).is_some(),
        (Seg::Index(i), Value::Sequence(s)) if *i < s.len() => {
            s.remove(*i);
            true
        }
        _ => false,
    }
}

/// A short description of a YAML value's kind, for messages.
pub fn kind_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "empty (null)",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Sequence(_) => "a list",
        Value::Mapping(_) => "a mapping",
        Value::Tagged(_) => "a tagged value",
    }
}

/// Tracks sequence elements removed while recovering from errors, so that later error
/// paths (in the edited value) map back to the indices of the original text.
#[derive(Default)]
struct Removals(BTreeMap<Vec<Seg>, BTreeSet<usize>>);

impl Removals {
    fn to_original(&self, path: &[Seg]) -> Vec<Seg> {
        let mut out: Vec<Seg> = Vec::with_capacity(path.len());
        for seg in path {
            match seg {
                Seg::Index(i) => {
                    let removed = self.0.get(&out);
                    let mut original = 0usize;
                    let mut seen = 0usize;
                    loop {
                        if removed.is_some_and(|r| r.contains(&original)) {
                            original += 1;
                            continue;
                        }
                        if seen == *i {
                            break;
                        }
                        seen += 1;
                        original += 1;
                    }
                    out.push(Seg::Index(original));
                }
                key => out.push(key.clone()),
            }
        }
        out
    }

    fn record(&mut self, original: &[Seg]) {
        if let Some((Seg::Index(i), parent)) = original.split_last() {
            self.0.entry(parent.to_vec()).or_default().insert(*i);
        }
    }
}

/// Deserialises `doc` (or its sub-document at `at`) into `T`, reporting every structural
/// error it can: after each error the offending node is removed and deserialisation is
/// retried, so one typo does not hide the next. Returns `None` if any error was found.
pub fn deserialize_collect<T: DeserializeOwned>(
    doc: &Loaded,
    at: &KeyPath,
    diags: &mut Vec<ConfigError>,
) -> Option<T> {
    collect_with::<T>(doc, at, diags, &[])
}

/// [`deserialize_collect`] of a whole document whose loader takes `document_keys` off
/// before deserialising (an experiment's `extends` and `sweep`): an unknown top-level key
/// lists them among the keys it expected and may be told it meant one of them.
pub fn deserialize_document<T: DeserializeOwned>(
    doc: &Loaded,
    diags: &mut Vec<ConfigError>,
    document_keys: &[&str],
) -> Option<T> {
    collect_with::<T>(doc, &KeyPath::root(), diags, document_keys)
}

fn collect_with<T: DeserializeOwned>(
    doc: &Loaded,
    at: &KeyPath,
    diags: &mut Vec<ConfigError>,
    document_keys: &[&str],
) -> Option<T> {
    let mut value = match get(&doc.value, &at.0) {
        Some(v) => v.clone(),
        None => Value::Null,
    };
    let mut removals = Removals::default();
    let mut removed_keys: BTreeSet<Vec<Seg>> = BTreeSet::new();
    let mut found = 0usize;
    loop {
        let err = match serde_path_to_error::deserialize::<_, T>(value.clone()) {
            Ok(t) => return (found == 0).then_some(t),
            Err(e) => e,
        };
        let mut path: Vec<Seg> = err
            .path()
            .iter()
            .filter_map(|s| match s {
                serde_path_to_error::Segment::Seq { index } => Some(Seg::Index(*index)),
                serde_path_to_error::Segment::Map { key } => Some(Seg::Key(key.clone())),
                _ => None,
            })
            .collect();
        let raw = strip_location(&err.into_inner().to_string());
        let names = backticked(&raw);
        let (message, expected, help, on_key, stop) = if raw.starts_with("unknown field") {
            let bad = names.first().copied().unwrap_or_default();
            if path.last() != Some(&Seg::Key(bad.to_string())) {
                path.push(Seg::Key(bad.to_string()));
            }
            let mut choices: Vec<&str> = names.iter().skip(1).copied().collect();
            let mut expected = expected_of(&raw);
            if at.0.is_empty() && path.len() == 1 && !document_keys.is_empty() {
                choices.extend(document_keys);
                let more: Vec<String> = document_keys.iter().map(|k| format!("`{k}`")).collect();
                expected = expected.map(|e| format!("{e}, {}", more.join(", ")));
            }
            let help =
                did_you_mean(bad, choices.iter().copied()).map(|s| format!("did you mean `{s}`?"));
            let expected = expected.map(|e| format!("a key: {e}"));
            (format!("unknown key `{bad}`"), expected, help, true, false)
        } else if raw.starts_with("unknown variant") {
            let bad = names.first().copied().unwrap_or_default();
            let choices: Vec<&str> = names.iter().skip(1).copied().collect();
            let help =
                did_you_mean(bad, choices.iter().copied()).map(|s| format!("did you mean `{s}`?"));
            (
                format!("unknown value `{bad}`"),
                expected_of(&raw),
                help,
                false,
                false,
            )
        } else if raw.starts_with("missing field") {
            let field = names.first().copied().unwrap_or_default();
            let mut full = path.clone();
            full.push(Seg::Key(field.to_string()));
            if removed_keys.contains(&removals.to_original(&full)) {
                // A consequence of an error already reported; nothing more to learn here.
                break;
            }
            (format!("missing key `{field}`"), None, None, false, true)
        } else {
            let (m, e) = match raw.split_once(", expected ") {
                Some((m, e)) => (m.to_string(), Some(e.to_string())),
                None => (raw.clone(), None),
            };
            (m, e, None, false, false)
        };
        let original = removals.to_original(&path);
        let key_path = at.join(&KeyPath(original.clone()));
        diags.push(ConfigError {
            location: doc.locate(&key_path, on_key),
            key_path: Some(key_path),
            message,
            expected,
            help,
        });
        found += 1;
        if stop
            || found >= MAX_ERRORS_PER_DOCUMENT
            || path.is_empty()
            || !remove_at(&mut value, &path)
        {
            break;
        }
        removed_keys.insert(original.clone());
        removals.record(&original);
    }
    None
}

fn expected_of(raw: &str) -> Option<String> {
    raw.split_once(", expected ").map(|(_, e)| e.to_string())
}

/// Finds the line and column of the node at `path` in a YAML text (of its key when
/// `on_key`), by asking the parser itself: a probe walks to the node and stops there with
/// a marker error, whose location the parser fills in.
fn locate_in_text(text: &str, path: &[Seg], on_key: bool) -> Option<(usize, usize)> {
    let de = yaml_serde::Deserializer::from_str(text);
    match (Probe { path, on_key }).deserialize(de) {
        Ok(()) => None,
        Err(e) if e.to_string().contains(PROBE_MARK) => {
            e.location().map(|l| (l.line(), l.column()))
        }
        Err(_) => None,
    }
}

const PROBE_MARK: &str = "hydra-exp-probe";

struct Probe<'a> {
    path: &'a [Seg],
    on_key: bool,
}

impl<'de> DeserializeSeed<'de> for Probe<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Probe<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML node")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let Some((first, rest)) = self.path.split_first() else {
            return Err(de::Error::custom(PROBE_MARK));
        };
        let Seg::Key(want) = first else {
            return Ok(());
        };
        let fire_on_key = self.on_key && rest.is_empty();
        while let Some(hit) = map.next_key_seed(KeyProbe {
            want,
            fire: fire_on_key,
        })? {
            if hit {
                return map.next_value_seed(Probe {
                    path: rest,
                    on_key: self.on_key,
                });
            }
            map.next_value::<IgnoredAny>()?;
        }
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let Some((first, rest)) = self.path.split_first() else {
            return Err(de::Error::custom(PROBE_MARK));
        };
        let Seg::Index(want) = first else {
            return Ok(());
        };
        for _ in 0..*want {
            if seq.next_element::<IgnoredAny>()?.is_none() {
                return Ok(());
            }
        }
        seq.next_element_seed(Probe {
            path: rest,
            on_key: self.on_key,
        })?;
        Ok(())
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        self.scalar()
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        self.scalar()
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        self.scalar()
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        self.scalar()
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        self.scalar()
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        self.scalar()
    }
    fn visit_none<E: de::Error>(self) -> Result<(), E> {
        self.scalar()
    }
    fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<(), A::Error> {
        if self.path.is_empty() {
            return Err(de::Error::custom(PROBE_MARK));
        }
        let (IgnoredAny, variant) = data.variant::<IgnoredAny>()?;
        de::VariantAccess::newtype_variant_seed(variant, self)
    }
}

impl Probe<'_> {
    fn scalar<E: de::Error>(&self) -> Result<(), E> {
        if self.path.is_empty() {
            Err(E::custom(PROBE_MARK))
        } else {
            Ok(())
        }
    }
}

struct KeyProbe<'a> {
    want: &'a str,
    fire: bool,
}

impl<'de> DeserializeSeed<'de> for KeyProbe<'_> {
    type Value = bool;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<bool, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for KeyProbe<'_> {
    type Value = bool;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a mapping key")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<bool, E> {
        let hit = v == self.want;
        if hit && self.fire {
            return Err(E::custom(PROBE_MARK));
        }
        Ok(hit)
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<bool, E> {
        self.visit_str(&v.to_string())
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<bool, E> {
        self.visit_str(&v.to_string())
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_unit<E: de::Error>(self) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<bool, A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(false)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<bool, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name: x\ninconsistency:\n  gamma: 1.5\n  weights: {a: 1, b: 2}\nlist:\n  - one\n  - {k: v}\n";

    #[test]
    fn probe_finds_values_and_keys() {
        let k = |s: &str| Seg::Key(s.to_string());
        assert_eq!(locate_in_text(TEXT, &[k("name")], false), Some((1, 7)));
        assert_eq!(
            locate_in_text(TEXT, &[k("inconsistency"), k("gamma")], false),
            Some((3, 10))
        );
        assert_eq!(
            locate_in_text(TEXT, &[k("inconsistency"), k("gamma")], true),
            Some((3, 3))
        );
        assert_eq!(
            locate_in_text(TEXT, &[k("inconsistency"), k("weights"), k("b")], false),
            Some((4, 22))
        );
        assert_eq!(
            locate_in_text(TEXT, &[k("list"), Seg::Index(1), k("k")], false),
            Some((7, 9))
        );
        assert_eq!(locate_in_text(TEXT, &[k("missing")], false), None);
    }

    #[test]
    fn removals_map_back_to_original_indices() {
        let mut r = Removals::default();
        r.record(&[Seg::Key("l".into()), Seg::Index(1)]);
        let p = r.to_original(&[Seg::Key("l".into()), Seg::Index(1)]);
        assert_eq!(p, vec![Seg::Key("l".into()), Seg::Index(2)]);
        let p = r.to_original(&[Seg::Key("l".into()), Seg::Index(0)]);
        assert_eq!(p, vec![Seg::Key("l".into()), Seg::Index(0)]);
    }

    #[test]
    fn normalize_is_lexical() {
        assert_eq!(
            normalize(Path::new("experiments/../domains/military")),
            PathBuf::from("domains/military")
        );
        assert_eq!(
            normalize(Path::new("../shared/x")),
            PathBuf::from("../shared/x")
        );
        assert_eq!(normalize(Path::new("./a/./b")), PathBuf::from("a/b"));
    }

    #[test]
    fn merge_is_deep() {
        let mut base: Value = yaml_serde::from_str("a: {b: 1, c: 2}\nl: [1, 2]").expect("yaml");
        let over: Value = yaml_serde::from_str("a: {c: 3}\nl: [9]").expect("yaml");
        merge(&mut base, over);
        let want: Value = yaml_serde::from_str("a: {b: 1, c: 3}\nl: [9]").expect("yaml");
        assert_eq!(base, want);
    }
}
