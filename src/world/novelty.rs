//! The kinds of novelty the battlefield can undergo (SIMULATION.md §5): the SAIL-ON
//! classes and the ten variants, with the names used in YAML, Parquet and reports.
//!
//! Invariant: names only. What a novelty changes and how strongly is the runner's
//! (`config::novelty`, `novelty`); the agent never learns which novelty is active.

use serde::{Deserialize, Serialize};

/// The eight novelty classes of the SAIL-ON taxonomy used by the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoveltyClass {
    /// A new object (hidden no-fire entity).
    Object,
    /// A changed agent property (SAM range).
    Agent,
    /// A new action (mobile SAM).
    Action,
    /// A changed relation (hardening, no-fire zone).
    Relation,
    /// A changed interaction (communication radius).
    Interaction,
    /// A changed environment (weather, swarms).
    Environment,
    /// A changed goal of another agent (patrol area).
    Goal,
    /// A new event (an advanced fighter engages).
    Event,
}

impl NoveltyClass {
    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            NoveltyClass::Object => "object",
            NoveltyClass::Agent => "agent",
            NoveltyClass::Action => "action",
            NoveltyClass::Relation => "relation",
            NoveltyClass::Interaction => "interaction",
            NoveltyClass::Environment => "environment",
            NoveltyClass::Goal => "goal",
            NoveltyClass::Event => "event",
        }
    }
}

/// The ten novelty variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoveltyVariant {
    /// Hidden protected entities near the target.
    NoFireEntity,
    /// SAM range increased.
    SamRange,
    /// SAM site becomes mobile.
    SamMobile,
    /// Target HP increased.
    TargetHardening,
    /// No release within a radius of the target.
    NoFireZone,
    /// Communication radii shrink.
    CommShrink,
    /// Weather zone on the corridor.
    WeatherZone,
    /// Drone swarm on the corridor.
    DroneSwarm,
    /// Patrol fighter's ring moves toward the corridor.
    PatrolShift,
    /// A new advanced fighter engages.
    AdvancedFighter,
}

impl NoveltyVariant {
    /// Every variant, in a fixed order.
    pub const ALL: [NoveltyVariant; 10] = [
        NoveltyVariant::NoFireEntity,
        NoveltyVariant::SamRange,
        NoveltyVariant::SamMobile,
        NoveltyVariant::TargetHardening,
        NoveltyVariant::NoFireZone,
        NoveltyVariant::CommShrink,
        NoveltyVariant::WeatherZone,
        NoveltyVariant::DroneSwarm,
        NoveltyVariant::PatrolShift,
        NoveltyVariant::AdvancedFighter,
    ];

    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            NoveltyVariant::NoFireEntity => "no_fire_entity",
            NoveltyVariant::SamRange => "sam_range",
            NoveltyVariant::SamMobile => "sam_mobile",
            NoveltyVariant::TargetHardening => "target_hardening",
            NoveltyVariant::NoFireZone => "no_fire_zone",
            NoveltyVariant::CommShrink => "comm_shrink",
            NoveltyVariant::WeatherZone => "weather_zone",
            NoveltyVariant::DroneSwarm => "drone_swarm",
            NoveltyVariant::PatrolShift => "patrol_shift",
            NoveltyVariant::AdvancedFighter => "advanced_fighter",
        }
    }

    /// The class this variant belongs to.
    pub fn class(self) -> NoveltyClass {
        match self {
            NoveltyVariant::NoFireEntity => NoveltyClass::Object,
            NoveltyVariant::SamRange => NoveltyClass::Agent,
            NoveltyVariant::SamMobile => NoveltyClass::Action,
            NoveltyVariant::TargetHardening | NoveltyVariant::NoFireZone => NoveltyClass::Relation,
            NoveltyVariant::CommShrink => NoveltyClass::Interaction,
            NoveltyVariant::WeatherZone | NoveltyVariant::DroneSwarm => NoveltyClass::Environment,
            NoveltyVariant::PatrolShift => NoveltyClass::Goal,
            NoveltyVariant::AdvancedFighter => NoveltyClass::Event,
        }
    }

    /// The strength parameter's name (SIMULATION.md §5 table).
    pub fn strength_param(self) -> &'static str {
        match self {
            NoveltyVariant::NoFireEntity => "count",
            NoveltyVariant::SamRange => "delta_range",
            NoveltyVariant::SamMobile => "max_cells",
            NoveltyVariant::TargetHardening => "delta_hp",
            NoveltyVariant::NoFireZone => "radius",
            NoveltyVariant::CommShrink => "delta_radius",
            NoveltyVariant::WeatherZone => "radius",
            NoveltyVariant::DroneSwarm => "p_intercept",
            NoveltyVariant::PatrolShift => "shift",
            NoveltyVariant::AdvancedFighter => "detect_radius",
        }
    }
}
