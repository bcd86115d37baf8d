//! What a campaign records per battle: one [`BattleRow`] per battle (battles.parquet) and
//! one [`TimingRow`] per battle (timings.parquet, wall-clock only).
//!
//! Invariant: a `BattleRow` holds nothing measured by a clock, so battles.parquet is
//! byte-identical from run to run; wall-clock measurements live only in `TimingRow`.

use serde::{Deserialize, Serialize};

use crate::config::experiment::AgentKind;
use crate::config::sweep::AxisValue;
use crate::world::{AbortReason, Fidelity};

/// Whether a battle ran to its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The battle ran; its outcome is recorded.
    Ok,
    /// The battle failed; `error` says why, outcome columns are not meaningful.
    Failed,
}

impl Status {
    /// The name used in Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// One battle of one run (a row of battles.parquet; columns documented in docs/results.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BattleRow {
    /// Run id (see `campaign::expand`).
    pub run_id: String,
    /// The experiment's `name:` in its YAML file.
    pub experiment: String,
    /// The simulator preset.
    pub fidelity: Fidelity,
    /// The agent flying the campaign.
    pub agent: AgentKind,
    /// Novelty label (`none` for a control campaign).
    pub novelty: String,
    /// Novelty class (`none` for a control campaign).
    pub novelty_class: String,
    /// Raw sampled strength x.
    pub novelty_strength: Option<f64>,
    /// Applied parameter (rounded where integer).
    pub novelty_applied: Option<f64>,
    /// Onset battle t_N.
    pub t_n: Option<u32>,
    /// Trial index within the run (0-based; it keys the novelty draw).
    pub trial: u32,
    /// Battle (0-based).
    pub battle: u32,
    /// The trial seed.
    pub seed: u64,
    /// The novelty is active in this battle.
    pub novelty_active: bool,
    /// The agent flagged novelty after this battle (C > T).
    pub detected: bool,
    /// Inconsistency score C of this battle (`None` for a failed battle).
    pub inconsistency: Option<f64>,
    /// A repair was accepted after this battle.
    pub repaired: bool,
    /// The accepted repair's MMOs, e.g. `red_weapon_range SAM +1`, joined by `; `.
    pub repair_mmos: Option<String>,
    /// Candidate models evaluated by the repair.
    pub repair_candidates: u32,
    /// Accepted repairs dropped before this battle because no plan existed under them
    /// (most recent first; the battle is flown on the older model).
    pub repairs_revisited: u32,
    /// The inconsistency of this battle under the repaired model (repair's "current
    /// battle" performance), when a repair was accepted.
    pub inconsistency_after_repair: Option<f64>,
    /// The target was destroyed.
    pub target_destroyed: bool,
    /// Every friendly aircraft survived.
    pub aircraft_survived: bool,
    /// A no-fire (protected) entity was destroyed.
    pub no_fire_entity_destroyed: bool,
    /// How many protected entities (hidden or known) were destroyed.
    pub protected_destroyed: u32,
    /// The target was destroyed within the rules of engagement: destroyed, and no
    /// protected entity destroyed in this battle (METRICS.md §2c).
    pub target_destroyed_roe: bool,
    /// The mission was aborted.
    pub aborted: bool,
    /// Why: the mission's reason, else the first aborting aircraft's.
    pub abort_reason: Option<AbortReason>,
    /// Actions in the executed plan.
    pub plan_length: u32,
    /// Planner nodes expanded for this battle's plan.
    pub nodes_expanded: u64,
    /// `ok` or `failed`.
    pub status: Status,
    /// The error of a failed battle.
    pub error: Option<String>,
    /// The run's sweep point: each axis key with its value (empty without a sweep); one
    /// Parquet column `sweep.<key>` per axis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweep: Vec<(String, AxisValue)>,
    /// A CartPole episode's outcome (`None` on the military domain's rows, whose outcome is
    /// the battlefield columns above); a battle row of a CartPole run is one episode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub episode: Option<Episode>,
}

/// What a CartPole episode achieved (battles.parquet columns `steps` and `score`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Steps the pole stayed up (at most the preset's `max_steps`).
    pub steps: u32,
    /// `steps / max_steps`, the SAIL-ON performance of the episode.
    pub score: f64,
    /// From the onset on, in a novelty trial: how far the agent's model of the constant
    /// the novelty changed is from the simulator's value after the episode (after any
    /// repair), in steps of that constant's smallest MMO (`|model − true| / delta`). `None`
    /// before the onset, in control trials, and when no MMO changes the constant.
    pub constant_error_steps: Option<f64>,
}

impl BattleRow {
    /// A row with nothing recorded yet: no identity, and the empty outcome (no flag set,
    /// every count 0, status `ok`). Rows are built from it with `..BattleRow::BLANK`.
    pub const BLANK: BattleRow = BattleRow {
        run_id: String::new(),
        experiment: String::new(),
        fidelity: Fidelity::Medium,
        agent: AgentKind::Baseline,
        novelty: String::new(),
        novelty_class: String::new(),
        novelty_strength: None,
        novelty_applied: None,
        t_n: None,
        trial: 0,
        battle: 0,
        seed: 0,
        novelty_active: false,
        detected: false,
        inconsistency: None,
        repaired: false,
        repair_mmos: None,
        repair_candidates: 0,
        repairs_revisited: 0,
        inconsistency_after_repair: None,
        target_destroyed: false,
        aircraft_survived: false,
        no_fire_entity_destroyed: false,
        protected_destroyed: 0,
        target_destroyed_roe: false,
        aborted: false,
        abort_reason: None,
        plan_length: 0,
        nodes_expanded: 0,
        status: Status::Ok,
        error: None,
        sweep: Vec::new(),
        episode: None,
    };

    /// A row for tests: battle `battle` of `agent`'s trial `trial` of the high-fidelity
    /// `sam_range` (agent) column, t_N = 2, seed 1, C = 0 and otherwise the empty outcome.
    #[cfg(test)]
    pub(crate) fn fixture(agent: &str, trial: u32, battle: u32) -> Self {
        BattleRow {
            run_id: format!("{agent}{trial}"),
            experiment: "t".into(),
            fidelity: Fidelity::High,
            agent: AgentKind::parse(agent).expect("an agent name"),
            novelty: "sam_range".into(),
            novelty_class: "agent".into(),
            novelty_strength: Some(1.0),
            novelty_applied: Some(1.0),
            t_n: Some(2),
            trial,
            battle,
            seed: 1,
            novelty_active: battle >= 2,
            inconsistency: Some(0.0),
            ..BattleRow::BLANK
        }
    }

    /// The value of sweep axis `key` in this row's point, if the row has that axis.
    pub fn axis(&self, key: &str) -> Option<&AxisValue> {
        self.sweep.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// The projection the metrics read.
    pub fn metrics_record(&self) -> crate::metrics::BattleRecord {
        crate::metrics::BattleRecord {
            battle: self.battle,
            novelty_active: self.novelty_active,
            detected: self.detected,
            target_destroyed: self.target_destroyed,
            aircraft_survived: self.aircraft_survived,
            no_fire_entity_destroyed: self.no_fire_entity_destroyed,
            score: self.episode.map(|e| e.score),
            ok: self.status == Status::Ok,
        }
    }
}

/// Wall-clock measurements of one battle (a row of timings.parquet).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    /// Run id.
    pub run_id: String,
    /// Battle index within the campaign (0-based).
    pub battle: u32,
    /// Planning time, seconds: every plan of the battle (a plan HYDRA drops a repair for
    /// included).
    pub planning_s: f64,
    /// Repair time, seconds (0 without a repair).
    pub repair_s: f64,
    /// Simulator time, seconds: reset, the flight through the route executor and the
    /// ground truth (0 in records written before the column existed).
    #[serde(default)]
    pub simulation_s: f64,
    /// Judging time, seconds: the observed and the expected outcome and the inconsistency,
    /// the repair aside (0 in records written before the column existed).
    #[serde(default)]
    pub judging_s: f64,
    /// Whole battle time, seconds.
    pub battle_s: f64,
}
