//! The detect–plan–execute–repair stack of one agent across a campaign (PAPER.tex,
//! "Agent Architecture"): before a battle it builds its model from the survey and plans a
//! mission; after the battle it compares what it observed with what its model expected,
//! declares novelty when C > T and (HYDRA only) repairs its model.
//!
//! Invariants: the agent's memory across battles is its model (accepted repairs, R_r) and
//! its learned location threshold; limits are node and candidate counts, never seconds;
//! it sees the survey and observations only — the caller runs the simulator.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::time::Instant;

use crate::domains::military::sim::observation::{
    AircraftStatus, EntityStatus, Event, Observation, Survey, TerminalObservation,
};
use crate::pddl::{self, ground::Grounded, GroundOptions};
use crate::planner::{HeuristicKind, Limit, Outcome, PlanOptions, Planner, SearchKind};
use crate::world::mmo::Mmo;
use crate::world::settings::{
    AgentKind, HeuristicSetting, InconsistencySettings, MovementThreshold, PlannerSettings,
    RepairSettings, Search,
};
use crate::world::{AbortReason, Cell};

use super::expect;
use super::heuristic::{plan_with_domain_heuristic, NOT_BOUND};
use super::inconsistency::{
    observed_hp, terminal_score, Breakdown, LocationThreshold, TerminalSummary,
};
use super::memo::{self, Memo, Planned, Use};
use super::mission::Mission;
use super::model::Model;
use super::planning::BattlePlanning;
use super::repair::{self, Repair, RepairLimits};
use crate::domains::planning::{self, PlanningError, PlanningModel};
use crate::world::mmo::ZoneKind;

/// A problem that does not parse is the stack's problem error, with the diagnostics as
/// they were before the planning step had its trait.
fn problem_error(e: PlanningError) -> StackError {
    match e {
        PlanningError::Problem(d) => StackError::Problem(d),
        other => StackError::Problem(other.to_string()),
    }
}

/// Why the stack cannot run.
#[derive(Debug, thiserror::Error)]
pub enum StackError {
    /// The PDDL+ domain does not read or check.
    #[error("domain: {0}")]
    Domain(String),
    /// A generated problem does not read, check or ground (a bug, reported as a failure).
    #[error("generated problem: {0}")]
    Problem(String),
    /// The planner's wall-clock safety net was hit: the outcome would depend on the
    /// machine, so the battle is a failure, not a `no_plan` abort.
    #[error(
        "planner wall-clock limit ({0} s) hit: raise planner.timeout_s or lower planner.max_nodes"
    )]
    WallClock(f64),
}

/// The mission chosen for a battle and how it was found.
#[derive(Debug, Clone)]
pub struct BattlePlan {
    /// The model it was planned on.
    pub model: Model,
    /// The mission.
    pub mission: Mission,
    /// `None`, or why the strike was abandoned (no plan, or a plan without a strike).
    pub abort_reason: Option<AbortReason>,
    /// Actions of the planner's plan.
    pub plan_length: u32,
    /// Planner expansions.
    pub nodes_expanded: u64,
}

/// The agent's verdict after a battle.
#[derive(Debug, Clone)]
pub struct Verdict {
    /// C of the model the battle was planned on.
    pub inconsistency: Breakdown,
    /// Novelty declared (C > T); always false for the baseline.
    pub detected: bool,
    /// The repair searched for, if any.
    pub repair: Option<Repair>,
    /// Repair wall time, seconds (timings only).
    pub repair_s: f64,
}

/// What the agent gathered while a battle ran.
#[derive(Debug, Clone, Default)]
pub struct Watch {
    releases: BTreeMap<u32, f64>,
    /// Per aircraft, the fresh grid telemetry (tick, cell) of grid (MF) battles.
    tracks: BTreeMap<u32, Vec<(u32, Cell)>>,
    /// Aircraft whose weather abort was announced and whose position is still to come.
    abort_pending: BTreeSet<u32>,
    /// The cells of weather aborts, in the order they were seen: the first fresh
    /// telemetry of the aircraft at or after the announcing step (HF: a 1 Hz frame).
    weather_aborts: Vec<Cell>,
}

impl Watch {
    /// Records one observation (weapon releases per entity; fresh grid positions).
    pub fn see(&mut self, o: &Observation) {
        if let Observation::Step(s) = o {
            for e in &s.events {
                match e {
                    Event::WeaponReleased { target, .. } => {
                        *self.releases.entry(target.0).or_default() += 1.0;
                    }
                    Event::WeatherAbort { aircraft } => {
                        self.abort_pending.insert(aircraft.0);
                    }
                    _ => {}
                }
            }
            for a in &s.aircraft {
                if !a.stale && self.abort_pending.remove(&a.aircraft.0) {
                    self.weather_aborts.push(a.cell);
                }
                // Only aircraft in the air: a wreck repeats its loss cell. The scan below
                // stops where an aircraft turns back.
                let flying = matches!(
                    a.status,
                    AircraftStatus::Airborne | AircraftStatus::Returning
                );
                if !a.stale && a.position_m.is_none() && flying {
                    self.tracks
                        .entry(a.aircraft.0)
                        .or_default()
                        .push((s.tick, a.cell));
                }
            }
        }
    }

    /// The cells where aircraft reported a weather abort, first seen first, each once.
    fn weather_abort_cells(&self) -> Vec<Cell> {
        let mut out: Vec<Cell> = Vec::new();
        for c in &self.weather_aborts {
            if !out.contains(c) {
                out.push(*c);
            }
        }
        out
    }

    /// Where the flown route met something the model does not know of: the route cell
    /// that aircraft, flying out along `route` from `home`, most often failed to enter as
    /// commanded (held, jumped off the route, or went silent on the way to it), counting
    /// failures at it and its two route neighbours, if at least `min_count` (ties: the
    /// earliest on the route).
    /// Holds from actuation slips are rare and scattered; a weather zone holds and displaces
    /// every aircraft that moves into or out of it.
    fn route_obstruction(&self, home: Cell, route: &[Cell], min_count: u32) -> Option<Cell> {
        let mut cells = vec![home];
        cells.extend_from_slice(route);
        let index = |c: Cell| cells.iter().position(|x| *x == c);
        let mut counts = vec![0u32; cells.len()];
        for track in self.tracks.values() {
            let mut furthest = 0usize;
            for pair in track.windows(2) {
                let ((t0, c0), (t1, c1)) = (pair[0], pair[1]);
                let Some(i) = index(c0) else { continue };
                if i < furthest {
                    break; // turned back: the outbound leg is over
                }
                furthest = i;
                if i + 1 >= cells.len() {
                    break; // at the fire cell
                }
                let on_time = t1 == t0 + 1;
                let entered = c1 == cells[i + 1];
                if !(on_time && entered) && index(c1).is_none_or(|j| j <= i + 1) {
                    counts[i + 1] += 1;
                }
            }
        }
        // Failures within three consecutive route cells (a zone spans several), centred.
        let window = |i: usize| {
            counts[i.saturating_sub(1)..(i + 2).min(counts.len())]
                .iter()
                .sum::<u32>()
        };
        let best = (1..cells.len()).max_by(|&a, &b| window(a).cmp(&window(b)).then(b.cmp(&a)))?;
        (window(best) >= min_count).then_some(cells[best])
    }
}

/// One agent of a campaign.
pub struct Agent {
    kind: AgentKind,
    domain: pddl::Domain,
    model: Model,
    mmos: Vec<Mmo>,
    inconsistency: InconsistencySettings,
    planner: PlannerSettings,
    repair: RepairSettings,
    tau: LocationThreshold,
    /// Route cells where telemetry showed an obstruction and a placed zone was accepted:
    /// every later zone repair must keep covering them (a later battle never undoes an
    /// earlier repair).
    obstructions: Vec<Cell>,
    /// The standing model and repair memory before each accepted repair, oldest first: a
    /// repair under which no plan exists is revisited ([`Agent::plan_battle`]).
    history: Vec<(Model, Vec<Cell>)>,
    /// Planning and expected outcomes already computed in this run ([`memo`]).
    memo: Arc<Memo>,
    /// The digest of the domain text and the planner settings, the part of every memo key
    /// that is the agent's and not the model's.
    memo_key: memo::Key,
}

impl Agent {
    /// An agent of `kind` with the domain text, its prior model and the MMO set.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: AgentKind,
        domain_text: &str,
        prior: Model,
        mmos: Vec<Mmo>,
        inconsistency: InconsistencySettings,
        movement: MovementThreshold,
        planner: PlannerSettings,
        repair: RepairSettings,
    ) -> Result<Self, StackError> {
        let domain = pddl::parse_domain(domain_text, "domain.pddl")
            .map_err(|d| StackError::Domain(d.to_string()))?;
        let diags = pddl::check::check_domain(&domain, Default::default());
        if pddl::check::has_errors(&diags) {
            return Err(StackError::Domain(
                diags
                    .iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join("; "),
            ));
        }
        Ok(Agent {
            kind,
            domain,
            model: prior,
            mmos,
            inconsistency,
            repair,
            tau: LocationThreshold::new(movement),
            obstructions: Vec::new(),
            history: Vec::new(),
            memo: Memo::shared(),
            memo_key: memo::key(&[domain_text.as_bytes(), format!("{planner:?}").as_bytes()]),
            planner,
        })
    }

    /// The agent with the memo `memo` in place of its own: agents of one run share one, so
    /// a problem planned or a mission expected in one campaign is not computed again in
    /// another (results are the same either way: [`memo`]'s invariants).
    pub fn with_memo(mut self, memo: Arc<Memo>) -> Self {
        self.memo = memo;
        self
    }

    /// The agent's current model (prior plus accepted repairs).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Replaces the model (the oracle is handed its model by the runner).
    pub fn set_model(&mut self, m: Model) {
        self.model = m;
    }

    /// The battle's model: the current model with the survey's positions.
    fn model_for(&self, survey: &Survey) -> Model {
        let mut m = self.model.clone();
        for e in &mut m.enemies {
            if let Some(s) = survey.entities.iter().find(|s| s.id == e.id) {
                e.cell = s.cell;
                e.destroyed = s.status == EntityStatus::Destroyed;
            }
        }
        m.home = survey.home;
        m.relay = survey.relay;
        for (a, s) in m.aircraft.iter_mut().zip(&survey.aircraft) {
            a.cell = s.cell;
            a.fuel = f64::from(s.fuel);
            a.missiles = f64::from(s.missiles);
            a.weapon_range = s.weapon_range;
        }
        m.relay = m.relay_for_strike();
        m
    }

    /// Plans the battle of `survey` on the standing model. A model under which no plan
    /// exists is a hypothesis to revisit, not the end of the campaign: HYDRA drops its most
    /// recent accepted repair (model and repair memory as they were before it) and plans
    /// again, until a plan exists or no repair is left; the next battle's observation then
    /// judges the older model. Returns the plan (its model is the one flown) and how many
    /// repairs were dropped. The baseline and the oracle never drop anything.
    pub fn plan_battle(&mut self, survey: &Survey) -> Result<(BattlePlan, u32), StackError> {
        let mut dropped = 0;
        loop {
            let plan = self.plan(&self.model_for(survey))?;
            let none = plan.abort_reason == Some(AbortReason::NoPlan);
            if !none || self.kind != AgentKind::Hydra {
                return Ok((plan, dropped));
            }
            let Some((model, memory)) = self.history.pop() else {
                return Ok((plan, dropped));
            };
            self.model = model;
            self.obstructions = memory;
            dropped += 1;
        }
    }

    fn ground(&self, m: &Model) -> Result<Grounded, StackError> {
        let p = planning::problem(&BattlePlanning, m).map_err(problem_error)?;
        pddl::ground(&self.domain, &p, &GroundOptions::default())
            .map_err(|d| StackError::Problem(d.to_string()))
    }

    /// Plans a battle on `m`; a failure or limit of the planner becomes a stay-home mission
    /// with abort reason `no_plan`, never an error. A model planned before in this run (by
    /// any agent sharing the memo) is not planned again.
    pub fn plan(&self, m: &Model) -> Result<BattlePlan, StackError> {
        let k = memo::key(&[&self.memo_key, format!("{m:?}").as_bytes()]);
        let p = self.memo.planned(k, || self.plan_afresh(m))?;
        Ok(BattlePlan {
            model: m.clone(),
            mission: p.mission.clone(),
            abort_reason: p.abort_reason,
            plan_length: p.plan_length,
            nodes_expanded: p.nodes_expanded,
        })
    }

    /// [`plan`](Self::plan) without the memo.
    fn plan_afresh(&self, m: &Model) -> Result<Planned, StackError> {
        let p = planning::problem(&BattlePlanning, m).map_err(problem_error)?;
        let planner = Planner::from_model(&self.domain, &p, &GroundOptions::default())
            .map_err(|e| StackError::Problem(e.to_string()))?;
        let opts = PlanOptions {
            delta: self.planner.delta_t,
            search: match self.planner.search {
                Search::Bfs => SearchKind::Bfs,
                Search::Gbfs => SearchKind::Gbfs,
                Search::Astar => SearchKind::Astar,
                Search::Wastar => SearchKind::WeightedAstar(self.planner.weight),
            },
            heuristic: match self.planner.heuristic {
                HeuristicSetting::Blind => HeuristicKind::Blind,
                HeuristicSetting::GoalCount => HeuristicKind::GoalCount,
                HeuristicSetting::Hadd | HeuristicSetting::Domain => HeuristicKind::Hadd,
                HeuristicSetting::Hmax => HeuristicKind::Hmax,
            },
            horizon: self.planner.horizon,
            node_limit: Some(self.planner.max_nodes),
            time_limit: Some(crate::planner::time_limit(self.planner.timeout_s)),
            memory_limit: Some(self.planner.max_memory_mb.saturating_mul(1 << 20) as usize),
            ..PlanOptions::default()
        };
        // `planner.heuristic` as configured: `domain` is the military domain's own
        // heuristic, which every problem the model writes binds (a problem it cannot bind
        // is an error, not a silent fall-back to another heuristic).
        let result = if self.planner.heuristic == HeuristicSetting::Domain {
            plan_with_domain_heuristic(&planner, &opts).ok_or_else(|| {
                StackError::Problem(format!("planner.heuristic `domain`: {NOT_BOUND}"))
            })?
        } else {
            planner.plan(&opts)
        }
        .map_err(|e| StackError::Problem(e.to_string()))?;
        if matches!(result.outcome, Outcome::LimitReached(Limit::Time)) {
            return Err(StackError::WallClock(self.planner.timeout_s));
        }
        let (mission, abort_reason, plan_length) = match &result.outcome {
            Outcome::Solved(found) => (
                BattlePlanning.commands(m, planner.grounded(), found),
                None,
                found.actions() as u32,
            ),
            _ => (Mission::stay_home(), Some(AbortReason::NoPlan), 0),
        };
        let abort_reason = abort_reason.or_else(|| {
            (!mission.strikes() && m.enemies.iter().any(|e| e.objective && !e.destroyed))
                .then_some(AbortReason::Commanded)
        });
        Ok(Planned {
            mission,
            abort_reason,
            plan_length,
            nodes_expanded: result.stats.expanded,
        })
    }

    /// What the model `m` expects after flying `mission` (memoised: [`memo`]).
    pub fn expected(&self, m: &Model, mission: &Mission) -> Result<TerminalSummary, StackError> {
        let k = self.expected_key(m, format!("{mission:?}").as_bytes());
        let e = self.memo.expected(Use::Judging, k, || {
            let g = self.ground(m)?;
            self.expected_on(&g, m, mission)
        })?;
        Ok(TerminalSummary::clone(&e))
    }

    /// The memo key of `m`'s expected outcome of a mission (its `Debug` text, which a
    /// repair formats once for all its candidates): the agent's part (domain, planner
    /// settings, so Δt), the model and the mission.
    fn expected_key(&self, m: &Model, mission: &[u8]) -> memo::Key {
        memo::key(&[&self.memo_key, format!("{m:?}").as_bytes(), mission])
    }

    /// As [`expected`](Self::expected), reusing `cache` when `m` differs from the model it
    /// was grounded for only in the values repair changes ([`REPAIRABLE_FLUENTS`]): the
    /// grounding keeps those as fluents and only their initial values are rewritten.
    /// Identical results to a fresh grounding (tested), several times cheaper.
    fn expected_cached(
        &self,
        cache: &mut Option<(Model, Grounded)>,
        m: &Model,
        mission: &Mission,
    ) -> Result<TerminalSummary, StackError> {
        let reusable = cache
            .as_ref()
            .is_some_and(|(base, _)| same_structure(base, m));
        if !reusable {
            let p = pddl::parse_problem(&m.problem("battle"), "battle")
                .map_err(|d| StackError::Problem(d.to_string()))?;
            let opts = GroundOptions {
                keep_fluents: REPAIRABLE_FLUENTS.iter().map(|s| s.to_string()).collect(),
                ..GroundOptions::default()
            };
            let g = pddl::ground(&self.domain, &p, &opts)
                .map_err(|d| StackError::Problem(d.to_string()))?;
            *cache = Some((m.clone(), g));
        }
        let Some((_, g)) = cache.as_mut() else {
            return self.expected(m, mission);
        };
        if !retarget(g, m) {
            return self.expected(m, mission);
        }
        self.expected_on(g, m, mission)
    }

    fn expected_on(
        &self,
        g: &Grounded,
        m: &Model,
        mission: &Mission,
    ) -> Result<TerminalSummary, StackError> {
        let sim = |plan: &crate::pddl::Plan| {
            expect::simulate(g, plan, self.planner.delta_t)
                .map_err(|e| StackError::Problem(e.to_string()))
        };
        let mut e = sim(&mission.timed_plan(m))?;
        // An aircraft the model holds short of the fire cell flies home from where it
        // stopped, as its autopilot would, not along the whole route reversed.
        if let Some(flown) = mission.flown_outbound(m, &e.skipped) {
            e = sim(&mission.timed_plan_returning(m, &flown))?;
        }
        Ok(expect::terminal_summary(g, &e.terminal, m))
    }

    /// The observed terminal summary, in the model's entity order.
    pub fn observed(
        &self,
        m: &Model,
        survey: &Survey,
        t: &TerminalObservation,
        watch: &Watch,
    ) -> TerminalSummary {
        let aircraft = m
            .aircraft
            .iter()
            .map(|a| {
                let rec = survey
                    .aircraft
                    .iter()
                    .find(|s| s.id == a.id)
                    .and_then(|s| t.aircraft.iter().find(|x| x.aircraft == s.aircraft));
                match rec {
                    Some(r) => (r.status == AircraftStatus::Destroyed, r.cell),
                    None => (false, a.cell),
                }
            })
            .collect();
        let (enemy_hp, releases) = m
            .enemies
            .iter()
            .map(|e| {
                let sid = survey
                    .entities
                    .iter()
                    .find(|s| s.id == e.id)
                    .map(|s| s.entity);
                let destroyed = sid.is_some_and(|id| {
                    t.bda
                        .iter()
                        .any(|b| b.entity == id && b.status == EntityStatus::Destroyed)
                });
                let releases = sid
                    .and_then(|id| watch.releases.get(&id.0).copied())
                    .unwrap_or(0.0);
                (observed_hp(destroyed, e.hp, releases), releases)
            })
            .unzip();
        TerminalSummary {
            aircraft,
            enemy_hp,
            protected_destroyed: f64::from(t.news.protected_destroyed()),
            neutrals_destroyed: Vec::new(),
            releases,
        }
    }

    /// Judges a finished battle: C, the verdict, and for HYDRA a repair of the model.
    pub fn judge(
        &mut self,
        plan: &BattlePlan,
        observed: &TerminalSummary,
        watch: &Watch,
    ) -> Result<Verdict, StackError> {
        let w = self.inconsistency.weights.clone();
        let tau = self.tau.tau();
        let exp = self.expected(&plan.model, &plan.mission)?;
        let breakdown = terminal_score(observed, &exp, &w, tau);
        let flagged = breakdown.score > self.inconsistency.threshold;
        let detected = flagged && self.kind != AgentKind::Baseline;
        if !flagged {
            self.tau.learn(breakdown.max_dxy);
        }
        if !(detected && self.kind == AgentKind::Hydra) {
            return Ok(Verdict {
                inconsistency: breakdown,
                detected,
                repair: None,
                repair_s: 0.0,
            });
        }
        let start = Instant::now();
        let base = &plan.model;
        // Evidence of a zone the model lacks, read from the observation only; each cell
        // becomes a candidate placement inside the search (Algorithm 1), scored by the same
        // inconsistency as every other candidate. Nothing is placed outside the search.
        let evidence = self.zone_evidence(
            plan,
            observed,
            &exp,
            watch,
            breakdown.aircraft_location > 0.0,
        );
        let mut aspects = repair::placements(&self.mmos, base, ZoneKind::Environment, &evidence);
        aspects.extend(repair::aspects(&self.mmos, base));
        let limits = RepairLimits {
            threshold: self.inconsistency.threshold,
            budget: self.repair.budget,
            max_depth: self.repair.max_depth,
        };
        let mission = plan.mission.clone();
        // Repair memory R_r: cells an accepted zone repair covered stay covered (a later
        // battle never undoes an earlier repair).
        let confirmed = self.obstructions.clone();
        let mut grounding: Option<(Model, Grounded)> = None;
        let mission_text = format!("{mission:?}");
        let mut evaluate = |c: &Model| {
            let keeps = confirmed.iter().all(|cell| environment_covers(c, *cell));
            if !keeps {
                return None;
            }
            let k = self.expected_key(c, mission_text.as_bytes());
            let exp = self
                .memo
                .expected(Use::Scoring, k, || {
                    self.expected_cached(&mut grounding, c, &mission)
                })
                .ok()?;
            Some(terminal_score(&observed.read_with(c), &exp, &w, tau).score)
        };
        let r = repair::search(base, &aspects, breakdown.score, limits, &mut evaluate);
        if r.accepted {
            self.history
                .push((self.model.clone(), self.obstructions.clone()));
            // The evidence cells the accepted model's zones cover join the memory.
            for (c, _) in &evidence {
                if environment_covers(&r.model, *c) && !self.obstructions.contains(c) {
                    self.obstructions.push(*c);
                }
            }
            self.model = keep_repairs(&self.model, &r.model);
        }
        Ok(Verdict {
            inconsistency: breakdown,
            detected,
            repair: Some(r),
            repair_s: start.elapsed().as_secs_f64(),
        })
    }

    /// Cells where the observation shows a zone the battle's model does not hold, strongest
    /// evidence first, each with the radius it asks for, none already covered by one of its
    /// environment zones and never HOME: weather aborts where they were reported (HF
    /// telemetry; two or more first as one zone centred among them covering them all, then
    /// each cell); the route cell the aircraft
    /// failed to enter again and again (held, thrown off, or silent: MF grid telemetry; three
    /// failures, two once weather has been confirmed); and, for a movement fault in a model
    /// without an environment zone, where the most displaced aircraft ended.
    fn zone_evidence(
        &self,
        plan: &BattlePlan,
        observed: &TerminalSummary,
        expected: &TerminalSummary,
        watch: &Watch,
        movement_fault: bool,
    ) -> Vec<(Cell, f64)> {
        let m = &plan.model;
        let covered = |c: Cell| environment_covers(m, c);
        let aborts: Vec<Cell> = watch
            .weather_abort_cells()
            .into_iter()
            .filter(|c| !covered(*c))
            .collect();
        let mut out: Vec<(Cell, f64)> = Vec::new();
        if aborts.len() >= 2 {
            // One storm over several abort cells: a zone centred among them that covers
            // them all (radius in half cells), tried before each cell on its own.
            let n = aborts.len() as f64;
            let cx = aborts.iter().map(|c| c.x as f64).sum::<f64>() / n;
            let cy = aborts.iter().map(|c| c.y as f64).sum::<f64>() / n;
            let centre = Cell {
                x: crate::rng::round_half_away(cx) as i64,
                y: crate::rng::round_half_away(cy) as i64,
            };
            let reach = aborts.iter().map(|c| c.dist(centre)).fold(0.0, f64::max);
            out.push((centre, (reach * 2.0).ceil() / 2.0));
        }
        let mut cells = aborts;
        let bar = if self.obstructions.is_empty() { 3 } else { 2 };
        cells.extend(
            plan.mission
                .route_cells(m)
                .and_then(|route| watch.route_obstruction(m.home, &route, bar)),
        );
        let has_zone = m
            .zones
            .iter()
            .any(|z| z.active() && z.kind == ZoneKind::Environment);
        if movement_fault && !has_zone {
            cells.extend(most_displaced(observed, expected));
        }
        for c in cells {
            if c != m.home && !covered(c) && !out.iter().any(|(x, _)| *x == c) {
                out.push((c, 1.0));
            }
        }
        out
    }
}

/// The functions repair changes (MMO variables and zone fluents): kept as fluents in a
/// repair's grounding so that candidates re-use it ([`Agent::expected_cached`]).
const REPAIRABLE_FLUENTS: [&str; 7] = [
    "red_weapon_range",
    "enemy_hp",
    "zx",
    "zy",
    "zone_radius",
    "comm_radius",
    "relay_radius",
];

/// `m` with `values`' repairable values: the fields [`REPAIRABLE_FLUENTS`] name.
fn with_values_of(m: &Model, values: &Model) -> Model {
    let mut out = m.clone();
    for (e, v) in out.enemies.iter_mut().zip(&values.enemies) {
        e.hp = v.hp;
        e.red_weapon_range = v.red_weapon_range;
    }
    for (z, v) in out.zones.iter_mut().zip(&values.zones) {
        z.x = v.x;
        z.y = v.y;
        z.radius = v.radius;
    }
    out.comm_radius = values.comm_radius;
    out.relay_radius = values.relay_radius;
    out
}

/// Whether `a` and `b` differ at most in their repairable values (and an engager stays an
/// engager: the `engager` fact follows a positive range).
fn same_structure(a: &Model, b: &Model) -> bool {
    a.enemies.len() == b.enemies.len()
        && a.zones.len() == b.zones.len()
        && a.enemies
            .iter()
            .zip(&b.enemies)
            .all(|(x, y)| (x.red_weapon_range > 0.0) == (y.red_weapon_range > 0.0))
        && with_values_of(a, b) == *b
}

/// Writes `m`'s repairable values into `g`'s initial state; false if one is not a fluent.
fn retarget(g: &mut Grounded, m: &Model) -> bool {
    let mut set = |symbol: &str, args: &[&str], v: f64| {
        g.fluent_id(symbol, args)
            .is_some_and(|id| g.set_initial_fluent(id, v))
    };
    let mut ok = true;
    for e in &m.enemies {
        let n = super::model::object(&e.id);
        ok &= set("enemy_hp", &[&n], e.hp);
        ok &= set("red_weapon_range", &[&n], e.red_weapon_range);
    }
    for (z, name) in m.zones.iter().zip(m.zone_names()) {
        ok &= set("zx", &[&name], z.x);
        ok &= set("zy", &[&name], z.y);
        ok &= set("zone_radius", &[&name], z.radius);
    }
    ok &= set("comm_radius", &[], m.comm_radius);
    ok &= set("relay_radius", &[], m.relay_radius);
    ok
}

/// The repaired battle model's repairable facts carried into the agent's standing model
/// (positions stay those of the next survey).
fn keep_repairs(standing: &Model, repaired: &Model) -> Model {
    // The repairable values, plus the facts repair changes that are not values.
    let mut m = with_values_of(standing, repaired);
    for (e, r) in m.enemies.iter_mut().zip(&repaired.enemies) {
        e.no_fire_near = r.no_fire_near;
    }
    m.zones = repaired.zones.clone();
    m
}

/// Whether an active environment zone of `m` covers `c`.
fn environment_covers(m: &Model, c: Cell) -> bool {
    m.zones
        .iter()
        .any(|z| z.active() && z.kind == ZoneKind::Environment && repair::covers(z, c))
}

fn most_displaced(obs: &TerminalSummary, exp: &TerminalSummary) -> Option<Cell> {
    obs.aircraft
        .iter()
        .zip(&exp.aircraft)
        .filter(|(o, _)| !o.0)
        .max_by(|a, b| a.0 .1.dist(a.1 .1).total_cmp(&b.0 .1.dist(b.1 .1)))
        .map(|(o, _)| o.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::settings::{MovementThresholds, PlannerSettings, RepairSettings};

    fn agent_and_model() -> (Agent, Model) {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = crate::config::load_scenario(&root.join("domains/military/scenario.yaml"), None)
            .expect("scenario");
        let m = Model::from_briefing(&crate::world::Briefing::of(&s), 1, 2).with_comms(14.0, 10.0);
        let text =
            std::fs::read_to_string(root.join("domains/military/domain.pddl")).expect("domain");
        let a = Agent::new(
            AgentKind::Hydra,
            &text,
            m.clone(),
            Vec::new(),
            InconsistencySettings::default(),
            MovementThresholds::default().medium,
            PlannerSettings::default(),
            RepairSettings::default(),
        )
        .expect("agent");
        (a, m)
    }

    /// A battle whose aircraft turned back in weather at one cell: the repair search, and
    /// nothing before it, places the zone. With a budget of no candidate the model stays as
    /// it was although the evidence is there; with the experiment's budget the accepted
    /// repair names every zone it made active, as a placement at the evidence cell.
    #[test]
    fn zones_come_only_from_the_repair_search() {
        use crate::domains::military::sim::observation::{
            AircraftId, AircraftRecord, StepObservation,
        };
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let domain =
            crate::config::load_domain(&root.join("domains/military"), None).expect("domain");
        let text = std::fs::read_to_string(root.join("domains/military/domain.pddl"))
            .expect("domain.pddl");
        let m = Model::from_briefing(&crate::world::Briefing::of(&domain.scenario), 1, 3)
            .with_comms(14.0, 10.0);
        let evidence = Cell { x: 5, y: 5 };
        for (budget, repaired) in [(0, false), (200, true)] {
            let mut agent = Agent::new(
                AgentKind::Hydra,
                &text,
                m.clone(),
                domain.mmo.mmos.clone(),
                InconsistencySettings::default(),
                MovementThresholds::default().high,
                PlannerSettings::default(),
                RepairSettings {
                    budget,
                    ..RepairSettings::default()
                },
            )
            .expect("agent");
            let plan = agent.plan(&m).expect("plan");
            assert!(plan.mission.strikes());
            // Both aircraft turned back at (5, 5) and landed; the target is intact.
            let mut watch = Watch::default();
            let record = |i: u32| AircraftRecord {
                aircraft: AircraftId(i),
                cell: evidence,
                position_m: Some([55_000.0, 55_000.0]),
                fuel: 1000,
                missiles: 2,
                status: AircraftStatus::Returning,
                linked: true,
                stale: false,
                fire: None,
            };
            watch.see(&Observation::Step(StepObservation {
                tick: 1000,
                aircraft: vec![record(0), record(1)],
                events: vec![
                    Event::WeatherAbort {
                        aircraft: AircraftId(0),
                    },
                    Event::WeatherAbort {
                        aircraft: AircraftId(1),
                    },
                ],
                uav: m.relay,
            }));
            let mut observed = agent.expected(&m, &plan.mission).expect("expected");
            for (hp, e) in observed.enemy_hp.iter_mut().zip(&m.enemies) {
                if e.objective {
                    *hp = e.hp;
                }
            }
            let v = agent.judge(&plan, &observed, &watch).expect("judge");
            assert!(v.detected);
            let r = v.repair.expect("a repair was searched");
            assert_eq!(r.accepted, repaired, "{:?}", r.mmos);
            let placed: Vec<&String> = r.mmos.iter().filter(|x| x.ends_with(" placed")).collect();
            let newly_active = r
                .model
                .zones
                .iter()
                .zip(&m.zones)
                .filter(|(a, b)| a.active() && !b.active())
                .count();
            assert_eq!(placed.len(), newly_active, "{:?}", r.mmos);
            if repaired {
                assert_eq!(
                    r.mmos.first().map(String::as_str),
                    Some("environment_zone env1 at (5, 5) placed")
                );
            } else {
                assert_eq!(&r.model, &m);
                assert_eq!(agent.model(), &m);
            }
        }
    }

    /// Candidates re-simulated on one grounding with rewritten initial values expect exactly
    /// what a fresh grounding of each candidate expects, and a candidate of another
    /// structure (a no-fire entity) is re-grounded.
    #[test]
    fn cached_expectations_equal_fresh_ones() {
        let (agent, m) = agent_and_model();
        let plan = agent.plan(&m).expect("plan");
        let mut variants = vec![m.clone()];
        for (i, e) in m.enemies.iter().enumerate() {
            let mut v = m.clone();
            if e.red_weapon_range > 0.0 {
                v.enemies[i].red_weapon_range += 1.0;
                variants.push(v.clone());
            }
            v.enemies[i].hp += 1.0;
            variants.push(v);
        }
        let mut z = m.clone();
        let slot = z
            .zones
            .iter_mut()
            .find(|z| z.kind == ZoneKind::Environment)
            .expect("a zone slot");
        (slot.x, slot.y, slot.radius) = (5.0, 5.0, 1.0);
        variants.push(z.clone());
        z.zones[0].x += 1.0;
        z.zones[0].radius = 2.0;
        variants.push(z);
        let mut c = m.clone();
        c.comm_radius -= 3.0;
        variants.push(c);
        let mut nf = m.clone();
        nf.enemies[0].no_fire_near = !nf.enemies[0].no_fire_near;
        variants.push(nf.clone());
        variants.push(m.clone());
        let mut cache = None;
        for (k, v) in variants.iter().enumerate() {
            let fresh = agent.expected(v, &plan.mission).expect("fresh");
            let cached = agent
                .expected_cached(&mut cache, v, &plan.mission)
                .expect("cached");
            assert_eq!(fresh, cached, "variant {k}");
        }
        assert!(same_structure(&m, &variants[1]));
        assert!(!same_structure(&m, &nf));
    }
}
