//! Ground truth: the novelty as applied in a battle ([`NoveltyInstance`]) and what really
//! happened ([`BattleOutcome`], via [`GroundTruth`]). Only the campaign runner, the metrics
//! and the calibration tests read this module (SIMULATION.md §1, information boundary).
//!
//! How the boundary is kept. Rust privacy cannot hide an item from one sibling module
//! (`agent`) while showing it to another (`campaign`) and to the integration tests, which
//! are a separate crate; so the boundary is a *capability* one: the agent is only ever
//! handed an [`AgentView`](super::AgentView), which exposes `step`, `observe`, `now` and
//! `done` and nothing that yields a `NoveltyInstance`, a `BattleOutcome` or the simulator
//! itself. Observations ([`super::observation`]) carry no field of this module. A unit test
//! in `sim` fails if any file under `src/agent/` names this module or its types, and the
//! doc test on `AgentView` checks that the view has no `outcome`.
//!
//! Must not know: the agent, PDDL, planning.

use crate::world::{AbortReason, Cell, Engager, NoveltyVariant};

/// The novelty as it acts in the battles of one trial: variant, raw and applied strength,
/// onset and the placement drawn from the trial stream (SIMULATION.md §5).
#[derive(Debug, Clone, PartialEq)]
pub struct NoveltyInstance {
    /// The variant.
    pub variant: NoveltyVariant,
    /// Raw strength x (the truncated-normal draw, or the fixed value).
    pub strength: f64,
    /// The applied parameter (rounded and clamped ≥ 1 for integer parameters).
    pub applied: f64,
    /// Onset battle t_N: battles `t_N..` run with the novelty, earlier ones without.
    pub t_n: u32,
    /// What changes, fully resolved (placements drawn, ids checked).
    pub effect: NoveltyEffect,
}

impl NoveltyInstance {
    /// Whether the novelty acts in `battle` (from t_N on).
    pub fn active_in(&self, battle: u32) -> bool {
        battle >= self.t_n
    }
}

/// A resolved novelty effect; entity references are ids checked against the scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum NoveltyEffect {
    /// Object: hidden protected entities on these cells.
    HiddenProtected {
        /// Their cells (distinct, empty, near the target).
        cells: Vec<Cell>,
    },
    /// Agent: the SAM's range grows.
    SamRange {
        /// The SAM site's id.
        sam: String,
        /// Added range, cells.
        delta: f64,
    },
    /// Action: the SAM moves toward approaching aircraft.
    SamMobile {
        /// The SAM site's id.
        sam: String,
        /// At most this many moves per battle (k).
        max_cells: u32,
        /// Cue radius, cells.
        cue_radius: f64,
        /// Lead, ticks.
        lead_ticks: u32,
        /// HF speed, m/s.
        hf_speed_mps: f64,
        /// HF cue range (EW), m.
        hf_cue_m: f64,
        /// HF set-up time after a move, s.
        hf_setup_s: f64,
    },
    /// Relation: the target's HP grows.
    TargetHardening {
        /// The target's id.
        target: String,
        /// Added HP.
        delta_hp: i64,
    },
    /// Relation: no release within `radius` of `center`.
    NoFireZone {
        /// The zone centre (the target's cell).
        center: Cell,
        /// Radius, cells.
        radius: f64,
    },
    /// Interaction: communication radii shrink.
    CommShrink {
        /// Subtracted from R_h, cells.
        home_delta: f64,
        /// Subtracted from R_r, cells.
        relay_delta: f64,
    },
    /// Environment: weather zone (cells within `radius` of `center`).
    WeatherZone {
        /// Zone centre (a corridor cell).
        center: Cell,
        /// Radius, cells.
        radius: f64,
        /// The corridor index it was placed at.
        route_index: u32,
    },
    /// Environment: drone swarm (plus-shaped cells around `center`).
    DroneSwarm {
        /// Swarm centre (a corridor cell).
        center: Cell,
        /// Per-tick intercept probability.
        p_intercept: f64,
        /// The corridor index it was placed at.
        route_index: u32,
    },
    /// Goal: a patrol fighter's ring centre moves.
    PatrolShift {
        /// The fighter's id.
        fighter: String,
        /// The new ring centre.
        center: Cell,
    },
    /// Event: a new advanced fighter.
    AdvancedFighter {
        /// Its id in outcomes.
        id: String,
        /// Appearance cell and ring centre.
        cell: Cell,
        /// Ring radius, cells (Chebyshev ring).
        ring_radius: i64,
        /// Pursuit trigger radius, cells.
        detect_radius: f64,
        /// Its weapon (MF cells; HF takes range and Pk from the HF preset).
        engager: Engager,
        /// HF speed, m/s.
        hf_speed_mps: f64,
        /// HF detection probability at the detect radius.
        hf_detect_probability: f64,
    },
}

/// How an aircraft ended the battle (SIMULATION.md §3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// Back at HOME.
    Landed,
    /// Shot down (or lost to a swarm) at `cell` on `tick`.
    Destroyed {
        /// Loss cell (the wreck stays there).
        cell: Cell,
        /// Tick of the loss.
        tick: u32,
    },
    /// Out of fuel away from HOME (survives, frozen), or still airborne at the tick limit.
    Diverted {
        /// Where it came down.
        cell: Cell,
    },
}

/// One aircraft's truth at the end of a battle.
#[derive(Debug, Clone, PartialEq)]
pub struct AircraftOutcome {
    /// The entity's scenario id.
    pub id: String,
    /// Landed, destroyed or diverted.
    pub fate: Fate,
    /// Final cell (the loss cell for a wreck).
    pub final_cell: Cell,
    /// Abort reason, if any.
    pub abort: Option<AbortReason>,
    /// Missiles left.
    pub missiles: u32,
    /// Fuel left, ticks.
    pub fuel: u32,
}

/// Counters of the random primitives, for the calibration tests (SIMULATION.md §7 test 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PrimitiveCounts {
    /// Actions drawn for a slip.
    pub actions: u32,
    /// Of those, slipped.
    pub slips: u32,
    /// Executed moves from or into a weather-zone cell.
    pub zone_moves: u32,
    /// Of those, stayed put.
    pub zone_stays: u32,
    /// Of those, displaced to a random neighbour.
    pub zone_displacements: u32,
    /// Engager missiles fired.
    pub missiles: u32,
    /// Of those, hits.
    pub missile_hits: u32,
}

/// What really happened in a battle (SIMULATION.md §3.2): runner and metrics only. The
/// default is the outcome of a simulator that has not been reset (nothing happened).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BattleOutcome {
    /// The objective was destroyed.
    pub target_destroyed: bool,
    /// Its HP left.
    pub target_hp_left: i64,
    /// Per aircraft, in scenario order.
    pub aircraft: Vec<AircraftOutcome>,
    /// Ids of protected entities destroyed (hidden ones included), in entity order.
    pub protected_destroyed: Vec<String>,
    /// Ticks used (the last tick simulated).
    pub ticks: u32,
    /// Salvos fired by SAM sites.
    pub sam_salvos: u32,
    /// Salvos fired by enemy aircraft.
    pub fighter_salvos: u32,
    /// Whether the novelty acted in this battle.
    pub novelty_active: bool,
    /// Random-primitive counters.
    pub counts: PrimitiveCounts,
}

impl BattleOutcome {
    /// Number of aircraft destroyed.
    pub fn losses(&self) -> usize {
        self.aircraft
            .iter()
            .filter(|a| matches!(a.fate, Fate::Destroyed { .. }))
            .count()
    }
}

/// Ground truth of a finished (or running) battle.
pub trait GroundTruth {
    /// The battle's outcome so far.
    fn outcome(&self) -> BattleOutcome;
}
