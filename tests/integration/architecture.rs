//! The layering of src/ (ARCHITECTURE.md): no import cycle among the top-level modules nor
//! among the files, `campaign` and `report` apart (both read the results schema of
//! `results`), `pddl` and `planner` on `diagnostic` alone, `world` at the bottom and
//! `domains` (simulators and agents) free of `config`, and the planner's two searches
//! joined only by its driver. A source scan: paths outside `#[cfg(test)]` code count as
//! imports (`crate::` paths for modules; for files also `super::`, `self::` and a child
//! module by name, comments left out).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The text of a source file before its first `#[cfg(test)]`.
fn code(p: &Path) -> String {
    let s = std::fs::read_to_string(p).expect("source");
    match s.find("#[cfg(test)]") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// The names following `crate::` in `text`.
fn crate_paths(text: &str) -> BTreeSet<String> {
    text.match_indices("crate::")
        .map(|(i, m)| {
            text[i + m.len()..]
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect()
        })
        .collect()
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let top = |p: &Path| {
        let rel = p.strip_prefix(&src).expect("under src");
        let first = rel.components().next().expect("a component");
        first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string()
    };
    let modules: BTreeSet<String> = files
        .iter()
        .map(|p| top(p))
        .filter(|m| m != "lib" && m != "main")
        .collect();
    let mut g: BTreeMap<String, BTreeSet<String>> = modules
        .iter()
        .map(|m| (m.clone(), BTreeSet::new()))
        .collect();
    for p in &files {
        let from = top(p);
        let Some(edges) = g.get_mut(&from) else {
            continue;
        };
        for to in crate_paths(&code(p)) {
            if to != from && modules.contains(&to) {
                edges.insert(to);
            }
        }
    }
    g
}

/// Panics on the first edge `a → b` of `g` from which `a` is reachable again: an import
/// cycle through `a` and `b` (names shown by `name`).
fn assert_acyclic<T: Ord + Clone>(g: &BTreeMap<T, BTreeSet<T>>, name: impl Fn(&T) -> String) {
    for (a, edges) in g {
        for b in edges {
            let mut seen = BTreeSet::new();
            let mut stack = vec![b.clone()];
            while let Some(x) = stack.pop() {
                for y in g.get(&x).into_iter().flatten() {
                    if seen.insert(y.clone()) {
                        stack.push(y.clone());
                    }
                }
            }
            assert!(
                !seen.contains(a),
                "import cycle through `{}` and `{}`",
                name(a),
                name(b)
            );
        }
    }
}

#[test]
fn no_import_cycle_among_the_top_level_modules() {
    let g = graph();
    assert!(
        g.contains_key("campaign") && g.contains_key("results"),
        "{g:?}"
    );
    assert_acyclic(&g, |m| m.clone());
    for (a, b) in [("campaign", "report"), ("report", "campaign")] {
        assert!(!g[a].contains(b), "`{a}` imports `{b}`");
    }
}

/// `pddl` and `planner` know nothing of YAML, simulators or experiments: `pddl` uses only
/// `diagnostic` (the caret renderer, which uses no module of ours), `planner` only `pddl`.
#[test]
fn pddl_and_planner_know_only_the_renderer_below_them() {
    let g = graph();
    assert!(g["diagnostic"].is_empty(), "{:?}", g["diagnostic"]);
    for (m, allowed) in [("pddl", &["diagnostic"][..]), ("planner", &["pddl"])] {
        let extra: Vec<_> = g[m]
            .iter()
            .filter(|t| !allowed.contains(&t.as_str()))
            .collect();
        assert!(extra.is_empty(), "`{m}` imports {extra:?}");
    }
}

#[test]
fn world_is_at_the_bottom() {
    let g = graph();
    assert!(g["world"].is_empty(), "`world` imports {:?}", g["world"]);
}

/// The domain plug-ins (the battlefield's simulators, agent and novelties among them) know
/// their physics, PDDL+, planner and the seeded streams, never YAML schemas, campaigns or
/// results (ARCHITECTURE.md, `domains`): `config` hands them typed values of `world`.
#[test]
fn domains_know_no_configuration_campaign_or_results() {
    let g = graph();
    let allowed = ["world", "pddl", "planner", "diagnostic", "rng"];
    let extra: Vec<_> = g["domains"]
        .iter()
        .filter(|t| !allowed.contains(&t.as_str()))
        .collect();
    assert!(extra.is_empty(), "`domains` imports {extra:?}");
}

/// The module path of a source file (`sim/high/battle.rs` → `sim::high::battle`,
/// `sim/mod.rs` → `sim`); `None` for the crate roots.
fn module_of(src: &Path, p: &Path) -> Option<Vec<String>> {
    let rel = p.strip_prefix(src).ok()?.with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    (parts != ["lib"] && parts != ["main"] && !parts.is_empty()).then_some(parts)
}

/// `text` without `//` comments.
fn uncommented(text: &str) -> String {
    text.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Tokens of Rust paths: identifiers, `::`, braces and commas.
fn path_tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let cs: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        if c.is_alphanumeric() || c == '_' {
            let j = (i..cs.len())
                .find(|&j| !(cs[j].is_alphanumeric() || cs[j] == '_'))
                .unwrap_or(cs.len());
            out.push(cs[i..j].iter().collect());
            i = j;
        } else if c == ':' && cs.get(i + 1) == Some(&':') {
            out.push("::".into());
            i += 2;
        } else {
            if matches!(c, '{' | '}' | ',' | ';') {
                out.push(c.to_string());
            } else if !c.is_whitespace() {
                out.push(" ".into());
            }
            i += 1;
        }
    }
    out
}

/// Every path a token stream names: `a::b::c` runs, with `use` groups expanded.
fn named_paths(toks: &[String]) -> Vec<Vec<String>> {
    fn group(toks: &[String], i: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
        let mut cur = prefix.to_vec();
        while *i < toks.len() {
            let t = toks[*i].as_str();
            *i += 1;
            match t {
                "::" => {}
                "{" => group(toks, i, &cur, out),
                "," => {
                    out.push(std::mem::replace(&mut cur, prefix.to_vec()));
                }
                "}" | ";" => break,
                " " => {}
                id => cur.push(id.to_string()),
            }
        }
        out.push(cur);
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        if toks[i] == "use" {
            i += 1;
            group(toks, &mut i, &[], &mut out);
            continue;
        }
        if toks.get(i + 1).is_some_and(|t| t == "::")
            && (i == 0 || toks[i - 1] != "::")
            && toks[i].chars().next().is_some_and(|c| !c.is_ascii_digit())
        {
            let mut path = vec![toks[i].clone()];
            let mut j = i + 1;
            while toks.get(j).is_some_and(|t| t == "::")
                && toks.get(j + 1).is_some_and(|t| t != "{" && t != "::")
            {
                path.push(toks[j + 1].clone());
                j += 2;
            }
            out.push(path);
            i = j;
            continue;
        }
        i += 1;
    }
    out
}

#[test]
fn no_import_cycle_among_the_files() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mods: BTreeMap<Vec<String>, &PathBuf> = files
        .iter()
        .filter_map(|p| module_of(&src, p).map(|m| (m, p)))
        .collect();
    let mut g: BTreeMap<&Vec<String>, BTreeSet<&Vec<String>>> = BTreeMap::new();
    for (m, p) in &mods {
        let toks = path_tokens(&uncommented(&code(p)));
        let mut edges = BTreeSet::new();
        for path in named_paths(&toks) {
            let mut cur: Vec<String> = match path.first().map(String::as_str) {
                Some("crate") => Vec::new(),
                Some("super") | Some("self") => m.clone(),
                Some(first) if mods.contains_key(&[m.clone(), vec![first.into()]].concat()) => {
                    m.clone()
                }
                _ => continue,
            };
            let mut rest = &path[..];
            if rest.first().is_some_and(|t| t == "crate") {
                rest = &rest[1..];
            }
            while let Some(t) = rest.first() {
                match t.as_str() {
                    "super" => {
                        cur.pop();
                    }
                    "self" => {}
                    _ => break,
                }
                rest = &rest[1..];
            }
            cur.extend(rest.iter().cloned());
            let hit = (1..=cur.len())
                .rev()
                .find_map(|k| mods.get_key_value(&cur[..k]).map(|(key, _)| key));
            if let Some(to) = hit {
                if to != m {
                    edges.insert(to);
                }
            }
        }
        g.insert(m, edges);
    }
    assert_acyclic(&g, |m| m.join("::"));
}

#[test]
fn the_planner_searches_meet_only_in_the_driver() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/planner");
    let search = code(&dir.join("search.rs"));
    let parallel = code(&dir.join("parallel.rs"));
    assert!(!search.contains("parallel::"), "search.rs imports parallel");
    assert!(code(&dir.join("driver.rs")).contains("parallel::bfs"));
    // parallel uses search's stages; search must not use parallel's (checked above).
    assert!(parallel.contains("super::search::"));
}
