//! The default planner configuration: a fixed sequence of searches (a *portfolio*) run one
//! after the other in one process, each until it solves the problem, proves it unsolvable,
//! or spends its budget (expansions, and the heuristic's counted work).
//!
//! Why a sequence: no single search/heuristic pair is best on the PDDL+ benchmarks. GBFS
//! on h_add is fastest almost everywhere, but it can wander on a plateau (DiNo's
//! linear-generator, where h_add counts the end of each running refuel as a goal cost);
//! weighted A* on h_add is steadier where greedy choices lead astray (car/p06, convoys
//! p05/p06); GBFS on h_max is not misled by the refuels (docs/planner.md, "Portfolio").
//!
//! Invariant: deterministic. The budgets count expansions and heuristic work, never
//! seconds, so the same model and options give the same plan and the same statistics on
//! any machine and under any load; the caller's wall-clock limit is one deadline over the
//! whole sequence (it only ends the search, as everywhere in the planner).

use super::driver;
use super::heuristic;
use super::request::HeuristicKind;
use super::request::SearchKind;
use super::request::{Limit, PlanError, PlanOptions};
use super::result::{Outcome, SearchResult, Stats};
use crate::pddl::ground::Grounded;
use std::time::Instant;

/// One search of a portfolio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// Search algorithm.
    pub search: SearchKind,
    /// Heuristic.
    pub heuristic: HeuristicKind,
    /// Most expansions before the next stage takes over; `None`: unbounded.
    pub expansions: Option<u64>,
    /// Most heuristic work ([`super::Heuristic::work`]: relaxed operator visits, counted,
    /// not timed) before the next stage takes over; `None`: unbounded. The last stage has
    /// neither budget and runs until the caller's limits.
    pub work: Option<u64>,
}

/// The default portfolio (`hydra-exp plan` without `--search`): GBFS/h_add, then weighted
/// A* (w = 2)/h_add, then GBFS/h_max until the caller's limits. The budgets (on the
/// development VM about 25 ms of expansions or 0.25 s of heuristic work for the first
/// stage, four times the expansions and twice the work for the second) were chosen on the
/// benchmark folders (docs/planner.md, "Portfolio").
pub const DEFAULT: [Stage; 3] = [
    Stage {
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hadd,
        expansions: Some(5_000),
        work: Some(20_000_000),
    },
    Stage {
        search: SearchKind::WeightedAstar(2.0),
        heuristic: HeuristicKind::Hadd,
        expansions: Some(20_000),
        work: Some(40_000_000),
    },
    Stage {
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hmax,
        expansions: None,
        work: None,
    },
];

/// The result of a portfolio: how it ended, with the statistics summed over every stage
/// that ran (`stored` and `memory_bytes` are those of the last one), and which stage ended
/// it (an index into the stages).
#[derive(Debug, Clone, PartialEq)]
pub struct PortfolioResult {
    /// Outcome and summed statistics.
    pub result: SearchResult,
    /// The stage that solved the problem, proved it unsolvable or met a limit.
    pub stage: usize,
}

/// Runs `stages` in order on `g`. From `opts` every stage takes everything but the search,
/// the heuristic and the node limit: `opts.node_limit` bounds the expansions of all stages
/// together, `opts.time_limit` is one deadline for all of them.
pub(super) fn run(
    g: &Grounded,
    opts: &PlanOptions,
    stages: &[Stage],
) -> Result<PortfolioResult, PlanError> {
    let start = Instant::now();
    let mut total = Stats::default();
    let mut last = None;
    for (i, stage) in stages.iter().enumerate() {
        let left = opts.node_limit.map(|n| n.saturating_sub(total.expanded));
        if left == Some(0) {
            break;
        }
        let time_limit = match opts.time_limit {
            Some(t) => match t.checked_sub(start.elapsed()) {
                Some(rest) if !rest.is_zero() => Some(rest),
                _ => {
                    last = Some((Outcome::LimitReached(Limit::Time), i));
                    break;
                }
            },
            None => None,
        };
        let stage_opts = PlanOptions {
            search: stage.search,
            heuristic: stage.heuristic,
            node_limit: match (stage.expansions, left) {
                (Some(b), Some(l)) => Some(b.min(l)),
                (b, l) => b.or(l),
            },
            time_limit,
            ..opts.clone()
        };
        let mut h = heuristic::build(stage.heuristic, g, &stage_opts);
        let r = driver::run_within(g, &stage_opts, h.as_mut(), stage.work)?;
        add(&mut total, &r.stats, i == 0);
        // A stage that met its own budget (not the caller's node limit) or ran out of
        // memory hands over to the next; anything else ends the portfolio.
        let own_budget = matches!(r.outcome, Outcome::LimitReached(Limit::Nodes))
            && (stage.expansions.is_some() || stage.work.is_some())
            && opts.node_limit.is_none_or(|n| total.expanded < n);
        let hand_over = own_budget || r.outcome == Outcome::LimitReached(Limit::Memory);
        last = Some((r.outcome, i));
        if !hand_over {
            break;
        }
    }
    total.search_time = start.elapsed();
    let (outcome, stage) = last.unwrap_or((Outcome::LimitReached(Limit::Nodes), 0));
    // When the caller's node limit ended the sequence between stages, say so.
    let outcome = match outcome {
        Outcome::LimitReached(Limit::Nodes) | Outcome::LimitReached(Limit::Memory)
            if opts.node_limit.is_some_and(|n| total.expanded >= n) =>
        {
            Outcome::LimitReached(Limit::Nodes)
        }
        o => o,
    };
    Ok(PortfolioResult {
        result: SearchResult {
            outcome,
            stats: total,
        },
        stage,
    })
}

fn add(total: &mut Stats, s: &Stats, first: bool) {
    total.expanded += s.expanded;
    total.generated += s.generated;
    total.evaluated += s.evaluated;
    total.duplicates += s.duplicates;
    total.failed_successors += s.failed_successors;
    total.pruned += s.pruned;
    total.heuristic_work += s.heuristic_work;
    total.stored = s.stored;
    total.memory_bytes = s.memory_bytes;
    if first {
        total.initial_h = s.initial_h;
    }
}
