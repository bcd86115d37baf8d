//! The layering of src/ (ARCHITECTURE.md): no import cycle among the top-level modules,
//! `campaign` and `report` apart (both read the results schema of `results`), `pddl` and
//! `planner` on `diagnostic` alone, and the planner's two searches joined only by its
//! driver. A source scan: `crate::<module>` paths outside `#[cfg(test)]` code count as
//! imports.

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

#[test]
fn no_import_cycle_among_the_top_level_modules() {
    let g = graph();
    assert!(
        g.contains_key("campaign") && g.contains_key("results"),
        "{g:?}"
    );
    for (a, edges) in &g {
        for b in edges {
            // a imports b: then b must not reach a.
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
                "import cycle through `{a}` and `{b}`: {g:?}"
            );
        }
    }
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
fn world_is_at_the_bottom_and_sim_knows_no_configuration() {
    let g = graph();
    assert!(g["world"].is_empty(), "`world` imports {:?}", g["world"]);
    assert!(!g["sim"].contains("config"), "`sim` imports `config`");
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
