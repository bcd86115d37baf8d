//! Planner tests: every benchmark problem Nyx solves (per `NYX_TIMES.md`) is solved with
//! the same Δt and the plan passes the library's validator; hand-made domains under
//! `tests/data/planner/` pin down the semantics (event cascades, process integration, an
//! action that needs time to pass, unreachable goals, bad Δt, limits, determinism,
//! re-planning). The comparison with Nyx is the ignored test `bench_against_nyx`:
//! `cargo test --release --test integration planner::bench -- --ignored --nocapture`.

use hydra_exp::pddl::ground::{Grounded, State};
use hydra_exp::pddl::parse::load_file;
use hydra_exp::pddl::plan::parse_plan;
use hydra_exp::pddl::validate::validate_plan;
use hydra_exp::pddl::{Domain, PddlFile, Problem};
use hydra_exp::planner::engine::cross_check;
use hydra_exp::planner::{
    Happening, Heuristic, HeuristicKind, Limit, Outcome, PlanError, PlanOptions, Planner,
    SearchKind, SearchResult,
};
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::common::repo_root;

/// The shared PDDL+ benchmark folder, or `None` with SKIPPED printed for `test`
/// (`crate::common::corpus`).
fn benchmarks_dir(test: &str) -> Option<PathBuf> {
    crate::common::corpus("pddlplus", test)
}

fn load(domain: &Path, problem: &Path) -> (Domain, Problem) {
    let Ok(PddlFile::Domain(d)) = load_file(domain) else {
        panic!("{}: not a readable domain", domain.display());
    };
    let Ok(PddlFile::Problem(p)) = load_file(problem) else {
        panic!("{}: not a readable problem", problem.display());
    };
    (d, p)
}

fn tiny(domain: &str, problem: &str) -> (Domain, Problem, Planner) {
    let dir = repo_root().join("tests/data/planner");
    let (d, p) = load(
        &dir.join(format!("{domain}.pddl")),
        &dir.join(format!("{problem}.pddl")),
    );
    let planner = match Planner::from_model(&d, &p, &Default::default()) {
        Ok(pl) => pl,
        Err(e) => panic!("{domain}: {e}"),
    };
    (d, p, planner)
}

/// The planner over the military domain and its reference problem (the grid-like case).
fn military_reference() -> Planner {
    let root = repo_root();
    let (d, p) = load(
        &root.join("domains/military/domain.pddl"),
        &root.join("tests/data/military/reference.pddl"),
    );
    Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn opts(delta: f64, search: SearchKind, heuristic: HeuristicKind) -> PlanOptions {
    PlanOptions {
        delta,
        search,
        heuristic,
        time_limit: Some(Duration::from_secs(60)),
        ..PlanOptions::default()
    }
}

/// Print the found plan, parse it back and validate it; returns the plan text.
fn assert_valid(d: &Domain, p: &Problem, r: &SearchResult, delta: f64, what: &str) -> String {
    let Outcome::Solved(found) = &r.outcome else {
        panic!("{what}: no plan: {:?} ({:?})", r.outcome, r.stats);
    };
    let text = found.text();
    let plan = match parse_plan(&text, "found-plan") {
        Ok(pl) => pl,
        Err(e) => panic!("{what}: printed plan does not parse: {e}\n{text}"),
    };
    let v = validate_plan(d, p, &plan, delta);
    assert!(
        v.is_valid(),
        "{what}: plan does not validate: {:?} {:?} goal {}\n{text}",
        v.error,
        v.failure,
        v.goal_satisfied
    );
    assert!(
        (v.end_time - found.makespan).abs() <= 1e-9 * found.makespan.max(1.0),
        "{what}: validator ends at {}, planner at {}",
        v.end_time,
        found.makespan
    );
    text
}

/// One row of `NYX_TIMES.md`.
#[derive(Debug, Clone)]
pub struct NyxRow {
    /// `domain/pNN`.
    pub problem: String,
    /// The benchmark folder the row's domain folder is in.
    pub root: PathBuf,
    /// Δt.
    pub delta: f64,
    /// Nyx's search (`bfs`, `dfs`, `gbfs`).
    pub search: String,
    /// Whether Nyx solved it.
    pub solved: bool,
    /// Nyx's reported time in seconds.
    pub nyx_seconds: f64,
    /// States Nyx counted.
    pub nyx_states: u64,
}

/// Parse the table of `NYX_TIMES.md`, or `None` with SKIPPED printed for `test` when the
/// benchmark folder is absent.
pub fn nyx_rows(test: &str) -> Option<Vec<NyxRow>> {
    let root = benchmarks_dir(test)?;
    let text = std::fs::read_to_string(root.join("NYX_TIMES.md")).unwrap_or_default();
    let mut rows = Vec::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | problem | Δt | search | flags | solved | time | states | plan | notes |
        if cells.len() < 9 || !cells[1].contains('/') {
            continue;
        }
        let num = |s: &str| {
            s.split_whitespace()
                .next()
                .and_then(|x| x.parse::<f64>().ok())
        };
        let (Some(delta), Some(nyx_seconds)) = (num(cells[2]), num(cells[6])) else {
            continue;
        };
        rows.push(NyxRow {
            problem: cells[1].to_string(),
            root: root.clone(),
            delta,
            search: cells[3].split_whitespace().next().unwrap_or("").to_string(),
            solved: cells[5].starts_with("yes"),
            nyx_seconds,
            nyx_states: num(cells[7]).map_or(0, |v| v as u64),
        });
    }
    Some(rows)
}

/// Our configuration for a row, as a portfolio run in order: BFS where Nyx used BFS (same
/// search, so the times compare like for like); where Nyx needed DFS or GBFS, DFS for at
/// most 100 000 expansions, then GBFS with the interval h_add.
pub fn our_config(row: &NyxRow) -> Vec<(SearchKind, HeuristicKind, Option<u64>)> {
    if row.search == "bfs" {
        vec![(SearchKind::Bfs, HeuristicKind::Blind, None)]
    } else {
        vec![
            (SearchKind::Dfs, HeuristicKind::Blind, Some(100_000)),
            (SearchKind::Gbfs, HeuristicKind::Hadd, None),
        ]
    }
}

/// Short name of a portfolio, e.g. `dfs(1e5)+gbfs/hadd`.
fn config_name(cfg: &[(SearchKind, HeuristicKind, Option<u64>)]) -> String {
    cfg.iter()
        .map(|(s, h, n)| {
            let s = format!("{s:?}").to_lowercase();
            let h = format!("{h:?}").to_lowercase();
            let n = n.map_or(String::new(), |n| format!("≤{n}"));
            if h == "blind" {
                format!("{s}{n}")
            } else {
                format!("{s}/{h}{n}")
            }
        })
        .collect::<Vec<_>>()
        .join(" then ")
}

/// The single most robust configuration: weighted A* (w = 2) on the interval h_add.
const ROBUST: (SearchKind, HeuristicKind, Option<u64>) =
    (SearchKind::WeightedAstar(2.0), HeuristicKind::Hadd, None);

/// Solve a row with its portfolio; statistics are summed over the portfolio's runs.
fn solve_row(row: &NyxRow) -> (Domain, Problem, SearchResult) {
    solve_with(row, &our_config(row))
}

/// Solve a row with a portfolio run in order; statistics are summed over its runs.
fn solve_with(
    row: &NyxRow,
    portfolio: &[(SearchKind, HeuristicKind, Option<u64>)],
) -> (Domain, Problem, SearchResult) {
    let (dom, prob) = row.problem.split_once('/').unwrap_or((&row.problem, ""));
    let dir = row.root.join(dom);
    let (d, p) = load(&dir.join("domain.pddl"), &dir.join(format!("{prob}.pddl")));
    let planner = match Planner::from_model(&d, &p, &Default::default()) {
        Ok(pl) => pl,
        Err(e) => panic!("{}: {e}", row.problem),
    };
    let mut total: Option<SearchResult> = None;
    for &(search, heuristic, node_limit) in portfolio {
        let mut o = opts(row.delta, search, heuristic);
        o.node_limit = node_limit;
        let r = match planner.plan(&o) {
            Ok(r) => r,
            Err(e) => panic!("{}: {e}", row.problem),
        };
        let mut r2 = r.clone();
        if let Some(t) = &total {
            r2.stats.expanded += t.stats.expanded;
            r2.stats.generated += t.stats.generated;
            r2.stats.evaluated += t.stats.evaluated;
            r2.stats.search_time += t.stats.search_time;
        }
        let done = matches!(r.outcome, Outcome::Solved(_));
        total = Some(r2);
        if done {
            break;
        }
    }
    match total {
        Some(r) => (d, p, r),
        None => panic!("{}: empty portfolio", row.problem),
    }
}

#[test]
fn nyx_table_is_read() {
    let Some(rows) = nyx_rows("planner::nyx_table_is_read") else {
        return;
    };
    assert!(rows.len() >= 50, "only {} rows", rows.len());
    assert!(rows.iter().filter(|r| r.solved).count() >= 40);
    assert!(rows
        .iter()
        .any(|r| r.problem == "cartpole/p01" && r.delta == 0.02 && r.search == "dfs"));
}

#[test]
fn solves_every_benchmark_nyx_solves() {
    let mut solved = 0;
    let Some(rows) = nyx_rows("planner::solves_every_benchmark_nyx_solves") else {
        return;
    };
    for row in rows.iter().filter(|r| r.solved) {
        let (d, p, r) = solve_row(row);
        let what = format!("{} Δt={} ({})", row.problem, row.delta, row.search);
        assert_valid(&d, &p, &r, row.delta, &what);
        assert!(
            r.stats.search_time < Duration::from_secs(60),
            "{what}: {:?}",
            r.stats.search_time
        );
        solved += 1;
    }
    assert!(solved >= 40, "only {solved} problems");
}

/// The compiled engine must reproduce the library's (the validator's) successor functions
/// bit for bit; compare them over the first states of every benchmark row and tiny domain.
#[test]
fn compiled_engine_matches_the_library() {
    let mut seen = std::collections::BTreeSet::new();
    let rows = nyx_rows("planner::compiled_engine_matches_the_library (benchmark rows)");
    for row in rows.unwrap_or_default() {
        if !seen.insert((row.problem.clone(), row.delta.to_bits())) {
            continue;
        }
        let (dom, prob) = row.problem.split_once('/').unwrap_or_default();
        let dir = row.root.join(dom);
        let (d, p) = load(&dir.join("domain.pddl"), &dir.join(format!("{prob}.pddl")));
        let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        match cross_check(pl.grounded(), row.delta, 400) {
            Ok(n) => assert!(n > 0, "{}: nothing compared", row.problem),
            Err(e) => panic!("{} Δt={}: {e}", row.problem, row.delta),
        }
    }
    for (d, p) in [
        ("cascade-domain", "cascade-problem"),
        ("tank-domain", "tank-problem"),
        ("orchard-domain", "orchard-problem"),
        ("unreachable-domain", "unreachable-infinite"),
        ("commute-domain", "commute-problem"),
    ] {
        let (_, _, pl) = tiny(d, p);
        if let Err(e) = cross_check(pl.grounded(), 0.5, 400) {
            panic!("{d}: {e}");
        }
    }
    let pl = military_reference();
    if let Err(e) = cross_check(pl.grounded(), 1.0, 400) {
        panic!("military reference: {e}");
    }
}

/// One configuration for everything: weighted A* on h_add solves every row Nyx solves,
/// and every row Nyx does not solve except car/p01 at Δt = 0.1.
#[test]
fn robust_config_solves_the_benchmarks() {
    let mut solved = 0;
    let Some(rows) = nyx_rows("planner::robust_config_solves_the_benchmarks") else {
        return;
    };
    for row in rows {
        if row.problem == "car/p01" && row.delta < 1.0 {
            continue;
        }
        let (d, p, r) = solve_with(&row, &[ROBUST]);
        let what = format!("{} Δt={} (wastar/hadd)", row.problem, row.delta);
        assert_valid(&d, &p, &r, row.delta, &what);
        solved += 1;
    }
    assert!(solved >= 55, "only {solved} rows");
}

#[test]
fn event_cascade_fires_at_the_action_time() {
    let (d, p, pl) = tiny("cascade-domain", "cascade-problem");
    for (s, h) in [
        (SearchKind::Bfs, HeuristicKind::Blind),
        (SearchKind::Gbfs, HeuristicKind::Hadd),
        (SearchKind::Astar, HeuristicKind::Hmax),
    ] {
        let r = pl.plan(&opts(1.0, s, h)).unwrap_or_else(|e| panic!("{e}"));
        let text = assert_valid(&d, &p, &r, 1.0, "cascade");
        assert_eq!(text, "0: (push) [0]\n", "{s:?}");
    }
}

#[test]
fn processes_integrate_over_delta() {
    let (d, p, pl) = tiny("tank-domain", "tank-problem");
    // Level rises 2 per unit: ≥ 10 first at t = 5 with Δt = 1, at t = 5 with Δt = 0.5 too.
    for delta in [1.0, 0.5, 2.5] {
        let r = pl
            .plan(&opts(delta, SearchKind::Bfs, HeuristicKind::Blind))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_valid(&d, &p, &r, delta, "tank");
        let Outcome::Solved(f) = &r.outcome else {
            unreachable!()
        };
        assert_eq!(f.actions(), 2);
        assert!(
            (f.makespan - 5.0).abs() < 1e-9,
            "Δt {delta}: {}",
            f.makespan
        );
        let waits = f
            .happenings
            .iter()
            .filter(|h| matches!(h, Happening::Wait { .. }))
            .count();
        assert_eq!(waits as f64, 5.0 / delta);
    }
    // With Δt = 8 the level jumps from 0 to 16 and the overflow event breaks the tank; the
    // level then rises forever (an infinite space), but `broken` is never undone, which the
    // relaxation detects.
    let r = pl
        .plan(&opts(8.0, SearchKind::Gbfs, HeuristicKind::Hadd))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::Unsolvable);
}

#[test]
fn action_applicable_only_after_time_passes() {
    let (d, p, pl) = tiny("orchard-domain", "orchard-problem");
    for (s, h) in [
        (SearchKind::Bfs, HeuristicKind::Blind),
        (SearchKind::Dfs, HeuristicKind::Blind),
        (SearchKind::Gbfs, HeuristicKind::GoalCount),
        (SearchKind::Gbfs, HeuristicKind::Hadd),
        (SearchKind::Astar, HeuristicKind::Hmax),
        (SearchKind::WeightedAstar(3.0), HeuristicKind::Hadd),
    ] {
        let r = pl.plan(&opts(0.5, s, h)).unwrap_or_else(|e| panic!("{e}"));
        let text = assert_valid(&d, &p, &r, 0.5, "orchard");
        assert_eq!(text, "3: (harvest) [0]\n", "{s:?} {h:?}");
    }
    // h_max is admissible here: 6 waits and the harvest.
    let r = pl
        .plan(&opts(0.5, SearchKind::Astar, HeuristicKind::Hmax))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.initial_h, Some(7.0));
}

#[test]
fn unreachable_goals_are_reported() {
    // Finite space: exhausted, proved unsolvable by every search.
    let (_, _, pl) = tiny("unreachable-domain", "unreachable-finite");
    for s in [SearchKind::Bfs, SearchKind::Dfs, SearchKind::Astar] {
        let r = pl
            .plan(&opts(1.0, s, HeuristicKind::Hmax))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.outcome, Outcome::Unsolvable, "{s:?}");
    }
    // Infinite space (a clock that never stops): blind search hits its node limit; the
    // relaxation proves the initial state a dead end.
    let (_, _, pl) = tiny("unreachable-domain", "unreachable-infinite");
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.node_limit = Some(5000);
    let r = pl.plan(&o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Nodes));
    assert_eq!(r.stats.expanded, 5000);
    let r = pl
        .plan(&opts(1.0, SearchKind::Gbfs, HeuristicKind::Hadd))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::Unsolvable);
    assert_eq!(r.stats.expanded, 0);
    // A horizon makes the space finite: exhausted.
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.horizon = Some(20.0);
    let r = pl.plan(&o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::Unsolvable);
    // A memory limit ends the search cleanly.
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.memory_limit = Some(1 << 20);
    let r = pl.plan(&o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Memory));
    assert!(r.stats.memory_bytes <= 1 << 20, "{}", r.stats.memory_bytes);
    // And a time limit.
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.time_limit = Some(Duration::from_millis(50));
    o.memory_limit = None;
    let r = pl.plan(&o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Time));
}

/// A domain-supplied heuristic through the trait object hook.
#[test]
fn custom_heuristic_is_used() {
    struct AgeToGo {
        calls: u64,
    }
    impl Heuristic for AgeToGo {
        fn estimate(&mut self, g: &Grounded, s: &State) -> Option<f64> {
            self.calls += 1;
            let age = g.value_of(s, "age", &[]).unwrap_or(0.0);
            Some((3.0 - age).max(0.0))
        }
    }
    let (d, p, pl) = tiny("orchard-domain", "orchard-problem");
    let mut h = AgeToGo { calls: 0 };
    let r = pl
        .plan_with(&opts(1.0, SearchKind::Gbfs, HeuristicKind::Blind), &mut h)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_valid(&d, &p, &r, 1.0, "orchard (custom h)");
    assert_eq!(r.stats.initial_h, Some(3.0));
    assert_eq!(h.calls, r.stats.evaluated);
    assert!(h.calls > 0);
}

#[test]
fn bad_delta_is_rejected() {
    let (_, _, pl) = tiny("tank-domain", "tank-problem");
    for delta in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let r = pl.plan(&opts(delta, SearchKind::Bfs, HeuristicKind::Blind));
        assert!(
            matches!(r, Err(PlanError::BadDelta(_))),
            "Δt {delta}: {r:?}"
        );
    }
    let mut o = opts(1.0, SearchKind::WeightedAstar(0.5), HeuristicKind::Hadd);
    assert!(matches!(pl.plan(&o), Err(PlanError::BadOption(_))));
    o.search = SearchKind::Bfs;
    o.epsilon = -1.0;
    assert!(matches!(pl.plan(&o), Err(PlanError::BadOption(_))));
}

#[test]
fn replanning_after_changing_an_initial_value() {
    let (d, mut p, mut pl) = tiny("tank-domain", "tank-problem");
    pl.set_initial_value("level", &[], 6.0)
        .unwrap_or_else(|e| panic!("{e}"));
    let r = pl
        .plan(&opts(1.0, SearchKind::Bfs, HeuristicKind::Blind))
        .unwrap_or_else(|e| panic!("{e}"));
    // Validate against the problem with the same initial value.
    for it in &mut p.init {
        if let hydra_exp::pddl::ast::InitItem::Value(_, v, _) = it {
            *v = 6.0;
        }
    }
    assert_valid(&d, &p, &r, 1.0, "tank from 6");
    let Outcome::Solved(f) = &r.outcome else {
        unreachable!()
    };
    assert!((f.makespan - 2.0).abs() < 1e-9, "{}", f.makespan);
    assert!(pl.set_initial_value("nonexistent", &[], 1.0).is_err());
}

#[test]
fn same_input_same_plan() {
    let twice = |pl: &Planner, delta: f64, what: &str| {
        for cfg in [
            (SearchKind::Bfs, HeuristicKind::Blind),
            (SearchKind::Gbfs, HeuristicKind::Hadd),
            (SearchKind::Astar, HeuristicKind::Hmax),
        ] {
            let a = pl
                .plan(&opts(delta, cfg.0, cfg.1))
                .unwrap_or_else(|e| panic!("{e}"));
            let b = pl
                .plan(&opts(delta, cfg.0, cfg.1))
                .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(a.outcome, b.outcome, "{what} {cfg:?}");
            assert!(matches!(a.outcome, Outcome::Solved(_)), "{what} {cfg:?}");
            assert_eq!(a.stats.expanded, b.stats.expanded);
        }
    };
    for (d, p) in [
        ("tank-domain", "tank-problem"),
        ("orchard-domain", "orchard-problem"),
        ("cascade-domain", "cascade-problem"),
    ] {
        let (_, _, pl) = tiny(d, p);
        twice(&pl, 1.0, d);
    }
    let Some(rows) = nyx_rows("planner::same_input_same_plan (benchmark rows)") else {
        return;
    };
    let pick = ["car/p03", "convoys/p02", "vending-machine/p02"];
    for row in rows
        .iter()
        .filter(|r| r.solved && pick.contains(&r.problem.as_str()))
    {
        let (dom, prob) = row.problem.split_once('/').unwrap_or_default();
        let dir = row.root.join(dom);
        let (d, p) = load(&dir.join("domain.pddl"), &dir.join(format!("{prob}.pddl")));
        let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        twice(&pl, row.delta, &row.problem);
    }
}

/// BFS with helper threads ([`PlanOptions::threads`]) returns what BFS with one thread
/// does: the same outcome and plan, and the same counts (expanded, generated, duplicates,
/// failed successors, stored), on solved rows, on searches ended by the node and the
/// memory limit, on exhausted spaces, and on the military reference (whose store is large
/// enough for every prefetching path).
#[test]
fn parallel_bfs_is_sequential_bfs() {
    let same = |pl: &Planner, o: &PlanOptions, what: &str| {
        let one = pl.plan(o).unwrap_or_else(|e| panic!("{what}: {e}"));
        for threads in [2, 3] {
            let mut ot = o.clone();
            ot.threads = threads;
            let r = pl.plan(&ot).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!(r.outcome, one.outcome, "{what}, {threads} threads");
            let counts = |r: &SearchResult| {
                let s = &r.stats;
                (
                    s.expanded,
                    s.generated,
                    s.duplicates,
                    s.failed_successors,
                    s.pruned,
                    s.stored,
                    s.memory_bytes,
                )
            };
            assert_eq!(counts(&r), counts(&one), "{what}, {threads} threads");
        }
        one
    };
    let rows = nyx_rows("planner::parallel_bfs_is_sequential_bfs (benchmark rows)");
    let pick = [
        "car/p03",
        "convoys/p02",
        "descent/p02",
        "cartpole/p01",
        "linear-generator-processes/p01",
    ];
    for row in rows
        .iter()
        .flatten()
        .filter(|r| r.search == "bfs" && pick.contains(&r.problem.as_str()))
    {
        let (dom, prob) = row.problem.split_once('/').unwrap_or_default();
        let dir = row.root.join(dom);
        let (d, p) = load(&dir.join("domain.pddl"), &dir.join(format!("{prob}.pddl")));
        let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        let o = opts(row.delta, SearchKind::Bfs, HeuristicKind::Blind);
        let r = same(&pl, &o, &row.problem);
        assert!(
            matches!(r.outcome, Outcome::Solved(_)),
            "{}: {:?}",
            row.problem,
            r.outcome
        );
        let mut o = o.clone();
        o.node_limit = Some(777);
        same(&pl, &o, &format!("{} node limit", row.problem));
        o.node_limit = None;
        o.memory_limit = Some(3 << 20);
        same(&pl, &o, &format!("{} memory limit", row.problem));
    }
    let (_, _, pl) = tiny("unreachable-domain", "unreachable-finite");
    let r = same(
        &pl,
        &opts(1.0, SearchKind::Bfs, HeuristicKind::Blind),
        "unreachable-finite",
    );
    assert_eq!(r.outcome, Outcome::Unsolvable);
    let pl = military_reference();
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.node_limit = Some(300_000);
    let r = same(&pl, &o, "military reference");
    assert_eq!(r.outcome, Outcome::LimitReached(Limit::Nodes));
    assert_eq!(r.stats.expanded, 300_000);
}

/// Commuting actions (docs/planner.md, "Commuting actions"): BFS that prunes them stores
/// the same states in the same order and finds the same plan as BFS that generates them;
/// every pruned successor is one duplicate fewer. Checked where pruning bites (the tiny
/// `commute` domain, whose token event makes some orders matter, and the military grid)
/// and on benchmark rows with events and processes (under a node limit: under a memory
/// limit the quiet sets pruning keeps count too, so it may be reached sooner).
#[test]
fn commuting_actions_are_pruned_without_changing_bfs() {
    let same = |pl: &Planner, o: &PlanOptions, what: &str| {
        let mut keep = o.clone();
        keep.prune_commuting = false;
        let all = pl.plan(&keep).unwrap_or_else(|e| panic!("{what}: {e}"));
        let mut prune = o.clone();
        prune.prune_commuting = true;
        let r = pl.plan(&prune).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(r.outcome, all.outcome, "{what}");
        let (a, b) = (&all.stats, &r.stats);
        assert_eq!(a.pruned, 0, "{what}");
        assert_eq!(
            (a.expanded, a.stored, a.failed_successors),
            (b.expanded, b.stored, b.failed_successors),
            "{what}"
        );
        assert_eq!(a.generated, b.generated + b.pruned, "{what}");
        assert_eq!(a.duplicates, b.duplicates + b.pruned, "{what}");
        r
    };
    let (d, p, pl) = tiny("commute-domain", "commute-problem");
    let o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    let r = same(&pl, &o, "commute");
    assert!(r.stats.pruned > 0, "{:?}", r.stats);
    let text = assert_valid(&d, &p, &r, 1.0, "commute");
    // c must be prepared before b (the token goes to whoever is first).
    let (c, b) = (text.find("(prepare c)"), text.find("(prepare b)"));
    assert!(c.is_some() && c < b, "{text}");
    // Other searches never prune.
    let mut g = opts(1.0, SearchKind::Gbfs, HeuristicKind::Hadd);
    g.prune_commuting = true;
    let r = pl.plan(&g).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.pruned, 0);
    let rows = nyx_rows("planner::commuting_actions_are_pruned_without_changing_bfs (benchmarks)");
    for problem in [
        "car/p03",
        "convoys/p02",
        "descent/p02",
        "baxter/p01",
        "linear-generator-processes/p01",
        "solar-rover/p01",
    ] {
        let Some(rows) = &rows else {
            break;
        };
        let row = rows
            .iter()
            .find(|r| r.problem == problem)
            .unwrap_or_else(|| panic!("{problem} is not in NYX_TIMES.md"));
        let (dom, prob) = problem.split_once('/').unwrap_or_default();
        let dir = row.root.join(dom);
        let (d, p) = load(&dir.join("domain.pddl"), &dir.join(format!("{prob}.pddl")));
        let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        let mut o = opts(row.delta, SearchKind::Bfs, HeuristicKind::Blind);
        o.node_limit = Some(200_000);
        same(&pl, &o, problem);
    }
    let pl = military_reference();
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    o.node_limit = Some(300_000);
    let r = same(&pl, &o, "military reference");
    assert!(r.stats.pruned > 100_000, "{:?}", r.stats);
}

/// `hydra-exp plan --threads`: 0 is refused (exit 2, nothing printed on stdout); 2 prints
/// the same plan and statistics as 1, times aside.
#[test]
fn plan_cli_threads() {
    let dir = repo_root().join("tests/data/planner");
    let (d, p) = (
        dir.join("orchard-domain.pddl"),
        dir.join("orchard-problem.pddl"),
    );
    let (d, p) = (d.to_string_lossy(), p.to_string_lossy());
    let args = |t: &'static str| -> Vec<String> {
        [
            "plan",
            &d,
            &p,
            "--search",
            "bfs",
            "--delta",
            "1",
            "--json",
            "--threads",
            t,
        ]
        .iter()
        .map(|x| x.to_string())
        .collect()
    };
    let run = |t: &'static str| {
        let a = args(t);
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        crate::pipeline::hydra(&refs)
    };
    let (code, out, err) = run("0");
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("--threads"), "{err}");
    let untimed = |json: &str| -> String {
        // The two timing fields are the only ones that may differ.
        json.split(',')
            .filter(|f| !f.contains("search_time_s") && !f.contains("expansions_per_s"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (c1, o1, e1) = run("1");
    let (c2, o2, e2) = run("2");
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    assert!(o1.contains("\"happenings\""), "{o1}");
    assert_eq!(untimed(&o1), untimed(&o2));
}

/// Search time, expansions/s and plan length per benchmark row, beside Nyx's time: first
/// with the per-row portfolio ([`our_config`]), then with the single robust configuration.
#[test]
#[ignore]
fn bench_against_nyx() {
    bench_table(our_config);
    println!();
    bench_table(|_| vec![ROBUST]);
}

fn bench_table(config: impl Fn(&NyxRow) -> Vec<(SearchKind, HeuristicKind, Option<u64>)>) {
    println!(
        "| problem | Δt | Nyx search | our search | solved | our time (ms) | expanded | expansions/s | plan actions (steps) | Nyx time (s) | Nyx states | speed-up |"
    );
    println!("|---|---|---|---|---|---:|---:|---:|---|---:|---:|---:|");
    let mut ratios = Vec::new();
    let Some(rows) = nyx_rows("planner::bench_against_nyx") else {
        return;
    };
    for row in rows {
        let portfolio = config(&row);
        // Sub-second runs are repeated (best of 3): on a shared machine a single
        // millisecond-scale timing is mostly scheduler noise.
        let (_, _, mut r) = solve_with(&row, &portfolio);
        for _ in 0..2 {
            if r.stats.search_time.as_secs_f64() >= 1.0 {
                break;
            }
            let (_, _, again) = solve_with(&row, &portfolio);
            if again.stats.search_time < r.stats.search_time {
                r = again;
            }
        }
        let cfg = config_name(&portfolio);
        let secs = r.stats.search_time.as_secs_f64();
        let (solved, len) = match &r.outcome {
            Outcome::Solved(f) => (
                "yes".to_string(),
                format!("{} ({})", f.actions(), f.length()),
            ),
            Outcome::Unsolvable => ("unsolvable".to_string(), "–".to_string()),
            Outcome::LimitReached(l) => (format!("no ({l})"), "–".to_string()),
        };
        let speedup = if row.solved && matches!(r.outcome, Outcome::Solved(_)) {
            let x = row.nyx_seconds / secs.max(1e-9);
            ratios.push(x);
            format!("{x:.0}×")
        } else {
            "–".to_string()
        };
        println!(
            "| {} | {} | {} | {} | {} | {:.3} | {} | {:.0} | {} | {:.3} | {} | {} |",
            row.problem,
            row.delta,
            row.search,
            cfg,
            solved,
            secs * 1e3,
            r.stats.expanded,
            r.stats.expansions_per_second(),
            len,
            row.nyx_seconds,
            row.nyx_states,
            speedup
        );
    }
    ratios.sort_by(f64::total_cmp);
    if let (Some(min), Some(med)) = (ratios.first(), ratios.get(ratios.len() / 2)) {
        println!(
            "\nspeed-up over Nyx on the {} rows both solve: median {med:.0}×, minimum {min:.1}×",
            ratios.len()
        );
    }
}

/// Limits a user writes are bounded or saturate, never panic: `--timeout 1e20` is a
/// limit too far to matter (it overflowed `Duration` and panicked), and `--threads` above
/// the documented maximum is refused with exit 2 (it tried to spawn them).
#[test]
fn plan_cli_limits_from_user_input_do_not_panic() {
    let dir = repo_root().join("tests/data/planner");
    let (d, p) = (dir.join("tank-domain.pddl"), dir.join("tank-problem.pddl"));
    let (d, p) = (d.to_string_lossy(), p.to_string_lossy());
    let (code, out, err) = crate::pipeline::hydra(&["plan", &d, &p, "--timeout", "1e20"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let (code, out, err) = crate::pipeline::hydra(&["plan", &d, &p, "--threads", "100000000"]);
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("--threads"), "{err}");
}

/// The default portfolio (issue #20): car/p06 defeats GBFS/h_add (a plateau of hundreds of
/// thousands of states) and weighted A* solves it, so the first stage spends its budget
/// and the second finds the plan; twice the same plan and counts (the budgets count, they
/// do not time); a node limit bounds all stages together; and `hydra-exp plan` without
/// `--search` runs the portfolio and says which stage solved.
#[test]
fn portfolio_hands_over_deterministically() {
    use hydra_exp::planner::portfolio::DEFAULT;
    let Some(root) = benchmarks_dir("planner::portfolio_hands_over_deterministically") else {
        return;
    };
    let dir = root.join("car");
    let (d, p) = load(&dir.join("domain.pddl"), &dir.join("p06.pddl"));
    let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    // (The search and heuristic of the options are the stages'.)
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    let run = |o: &PlanOptions| {
        let mut r = pl
            .plan_portfolio(o, &DEFAULT)
            .unwrap_or_else(|e| panic!("{e}"));
        r.result.stats.search_time = Duration::ZERO;
        r
    };
    let a = run(&o);
    assert_eq!(a.stage, 1, "{:?}", a.result.stats);
    assert!(a.result.stats.expanded > 5_000, "{:?}", a.result.stats);
    assert_valid(&d, &p, &a.result, 1.0, "car/p06 portfolio");
    assert_eq!(a, run(&o));
    o.node_limit = Some(5_000);
    let limited = run(&o);
    assert_eq!(limited.result.outcome, Outcome::LimitReached(Limit::Nodes));
    assert_eq!(limited.result.stats.expanded, 5_000);
    let (d, p) = (dir.join("domain.pddl"), dir.join("p06.pddl"));
    let (d, p) = (d.to_string_lossy(), p.to_string_lossy());
    let (code, out, err) = crate::pipeline::hydra(&["plan", &d, &p]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("; search wastar:2/hadd (portfolio stage 2 of 3)"),
        "{out}"
    );
    // An explicit --search is that search alone (which does not solve p06 in a second).
    let (code, out, err) =
        crate::pipeline::hydra(&["plan", &d, &p, "--search", "gbfs", "--timeout", "1"]);
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(err.contains("; search gbfs/hadd\n"), "{err}");
}

/// The portfolio's hand-over on the project's own files: a first stage whose expansion
/// budget cannot reach the goal hands over to the next, which solves; the statistics sum
/// both stages; twice the same plan and counts; a node limit bounds all stages together.
#[test]
fn portfolio_hands_over_on_own_files() {
    use hydra_exp::planner::portfolio::Stage;
    let (d, p, pl) = tiny("tank-domain", "tank-problem");
    let stages = [
        Stage {
            search: SearchKind::Gbfs,
            heuristic: HeuristicKind::Hadd,
            expansions: Some(2),
            work: None,
        },
        Stage {
            search: SearchKind::WeightedAstar(2.0),
            heuristic: HeuristicKind::Hadd,
            expansions: None,
            work: None,
        },
    ];
    let mut o = opts(1.0, SearchKind::Bfs, HeuristicKind::Blind);
    let run = |o: &PlanOptions| {
        let mut r = pl
            .plan_portfolio(o, &stages)
            .unwrap_or_else(|e| panic!("{e}"));
        r.result.stats.search_time = Duration::ZERO;
        r
    };
    let a = run(&o);
    assert_eq!(a.stage, 1, "{:?}", a.result.stats);
    assert!(a.result.stats.expanded > 2, "{:?}", a.result.stats);
    assert_valid(&d, &p, &a.result, 1.0, "tank portfolio");
    assert_eq!(a, run(&o));
    o.node_limit = Some(3);
    let limited = run(&o);
    assert_eq!(limited.result.outcome, Outcome::LimitReached(Limit::Nodes));
    assert_eq!(limited.result.stats.expanded, 3);
}

/// The relaxation's jump over steady layers (docs/planner.md, "Heuristics") gives the
/// values of building every layer, on every state a short GBFS evaluates in domains with
/// long waits (DiNo linear-generator, whose `generate` runs 1000 steps, and solar-rover)
/// and with several processes (descent, linear-car).
#[test]
fn steady_layer_jumps_change_no_heuristic_value() {
    let own = repo_root().join("tests/data");
    let mut cases = vec![
        (
            own.join("planner/tank-domain.pddl"),
            own.join("planner/tank-problem.pddl"),
            100,
            3,
        ),
        (
            own.join("pddl/own/rover/domain.pddl"),
            own.join("pddl/own/rover/p01.pddl"),
            300,
            10,
        ),
        (
            own.join("pddl/own/heater/domain.pddl"),
            own.join("pddl/own/heater/p01.pddl"),
            100,
            3,
        ),
    ];
    let test = "planner::steady_layer_jumps_change_no_heuristic_value (benchmarks)";
    let (Some(dino), Some(nyx)) = (
        crate::common::corpus("pddlplus-dino", test),
        benchmarks_dir(test),
    ) else {
        return check_steady_layers(&cases);
    };
    cases.extend([
        (
            dino.join("linear-generator/generator.pddl"),
            dino.join("linear-generator/prob03.pddl"),
            30,
            10,
        ),
        (
            dino.join("linear-generator/generator.pddl"),
            dino.join("linear-generator/prob01.pddl"),
            30,
            10,
        ),
        (
            dino.join("solar-rover/solarrover.pddl"),
            dino.join("solar-rover/prob02.pddl"),
            200,
            10,
        ),
        (
            nyx.join("descent/domain.pddl"),
            nyx.join("descent/p02.pddl"),
            300,
            10,
        ),
        (
            nyx.join("linear-car/domain.pddl"),
            nyx.join("linear-car/p02.pddl"),
            300,
            10,
        ),
    ]);
    check_steady_layers(&cases);
}

/// For each (domain, problem, nodes, least): a GBFS of at most `nodes` expansions whose
/// every heuristic value is computed both with and without the steady-layer jump and must
/// agree, on at least `least` states.
fn check_steady_layers(cases: &[(PathBuf, PathBuf, u64, u64)]) {
    use hydra_exp::planner::heuristic::Relaxation;
    struct Both {
        fast: Relaxation,
        slow: Relaxation,
        compared: u64,
        what: String,
    }
    impl Heuristic for Both {
        fn estimate(&mut self, g: &Grounded, s: &State) -> Option<f64> {
            let (a, b) = (self.fast.estimate(g, s), self.slow.estimate(g, s));
            assert_eq!(a, b, "{}: state {:?}", self.what, s.fluents);
            self.compared += 1;
            a
        }
    }
    for (dom, prob, nodes, least) in cases {
        let (d, p) = load(dom, prob);
        let pl = Planner::from_model(&d, &p, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        for additive in [true, false] {
            let mut o = opts(1.0, SearchKind::Gbfs, HeuristicKind::Hadd);
            o.node_limit = Some(*nodes);
            let g = pl.grounded();
            let mut h = Both {
                fast: Relaxation::new(g, &o, additive),
                slow: Relaxation::new(g, &o, additive).layer_by_layer(),
                compared: 0,
                what: prob.display().to_string(),
            };
            pl.plan_with(&o, &mut h).unwrap_or_else(|e| panic!("{e}"));
            assert!(h.compared >= *least, "{}: {}", h.what, h.compared);
            assert!(
                h.fast.work() < h.slow.work() || !h.what.contains("linear-generator"),
                "{}: no layer jumped ({} vs {})",
                h.what,
                h.fast.work(),
                h.slow.work()
            );
        }
    }
}
