//! Why a mission was cut short: an aircraft abandoning its plan, or the agent sending none.
//!
//! Invariant: one name per reason, used alike in the simulators' truth, the agent's
//! reports, Parquet (`abort_reason`) and the trajectory files.

use serde::{Deserialize, Serialize};

/// Why a mission or an aircraft aborted (for an aircraft, the first reason wins).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbortReason {
    /// The agent found no plan, so the mission stayed at HOME (a mission-level reason; no
    /// simulator reports it).
    NoPlan,
    /// An `Abort` command, or a plan with no strike while an objective stands.
    Commanded,
    /// Too many consecutive ticks without communications.
    LostLink,
    /// Fuel down to the way home plus the margin.
    Bingo,
    /// A release failed on its try and every retry.
    FireFailed,
    /// Fuel ran out away from HOME.
    FuelOut,
    /// Severe weather in a storm cell's core turned the aircraft back (HF only).
    Weather,
}

impl AbortReason {
    /// Every reason, in a fixed order.
    pub const ALL: [AbortReason; 7] = [
        AbortReason::NoPlan,
        AbortReason::Commanded,
        AbortReason::LostLink,
        AbortReason::Bingo,
        AbortReason::FireFailed,
        AbortReason::FuelOut,
        AbortReason::Weather,
    ];

    /// The name used in Parquet, trajectories and reports.
    pub fn name(self) -> &'static str {
        match self {
            AbortReason::NoPlan => "no_plan",
            AbortReason::Commanded => "commanded",
            AbortReason::LostLink => "lost_link",
            AbortReason::Bingo => "bingo",
            AbortReason::FireFailed => "fire_failed",
            AbortReason::FuelOut => "fuel_out",
            AbortReason::Weather => "weather",
        }
    }

    /// The reason of a name, if it is one.
    pub fn parse(name: &str) -> Option<Self> {
        AbortReason::ALL.into_iter().find(|r| r.name() == name)
    }
}
