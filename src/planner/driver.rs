//! The planner's driver: one search from start to result, with the algorithm `opts` selects
//! (best-first with a heuristic, blind BFS or DFS, or BFS with helper threads).
//!
//! Invariant: the only file that knows both `search` and `parallel`, so neither imports the
//! other; the result is the one the selected algorithm alone gives.

use super::heuristic::Heuristic;
use super::parallel;
use super::request::SearchKind;
use super::request::{PlanError, PlanOptions};
use super::result::SearchResult;
use super::search;
use crate::pddl::ground::Grounded;

/// Runs the search selected by `opts` with heuristic `h` (unused by BFS and DFS).
pub(super) fn run(
    g: &Grounded,
    opts: &PlanOptions,
    h: &mut dyn Heuristic,
) -> Result<SearchResult, PlanError> {
    run_within(g, opts, h, None)
}

/// [`run`], a best-first search ending with [`super::Limit::Nodes`] once the heuristic
/// did `work_limit` work ([`Heuristic::work`]).
pub(super) fn run_within(
    g: &Grounded,
    opts: &PlanOptions,
    h: &mut dyn Heuristic,
    work_limit: Option<u64>,
) -> Result<SearchResult, PlanError> {
    let mut s = search::start(g, opts);
    s.work_limit = work_limit;
    let found = s.space.initial().map(|init| {
        let id = search::root(&mut s, &init);
        if opts.search.uses_heuristic() {
            search::best_first(&mut s, g, h, id, &init)
        } else if g.goal_holds(&init) {
            Ok(id)
        } else if opts.search == SearchKind::Bfs && opts.threads > 1 {
            parallel::bfs(&mut s, g, id, opts.threads)
        } else {
            search::blind(&mut s, g, id, opts.search != SearchKind::Bfs)
        }
    });
    Ok(search::finish(s, g, found))
}
