//! The kinds of novelty the battlefield can undergo (SIMULATION.md §5): the SAIL-ON
//! classes and the ten variants, with the names used in YAML, Parquet and reports.
//!
//! Invariant: names only. What a novelty changes and how strongly is the runner's
//! (`config::novelty`, `novelty`); the agent never learns which novelty is active.

use serde::{Deserialize, Serialize};

use super::geometry::Cell;
use super::settings::{Onset, Strength};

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

/// An integer range `min..=max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndexRange {
    /// Lowest.
    pub min: u32,
    /// Highest (inclusive).
    pub max: u32,
}

/// Object: hidden protected entities near the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoFireEntityParams {
    /// The target they sit next to.
    pub target: String,
    /// Placed on distinct empty cells within this Chebyshev distance of the target.
    pub within_chebyshev: i64,
    /// Kept out of the survey.
    pub hidden: bool,
    /// HF distance from the aimpoint, m.
    pub hf_distance_m: RangeF,
}

/// A real range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeF {
    /// Lowest.
    pub min: f64,
    /// Highest.
    pub max: f64,
}

/// Agent: the SAM's range grows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamRangeParams {
    /// The SAM site.
    pub sam: String,
}

/// Action: the SAM site moves toward approaching aircraft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamMobileParams {
    /// The SAM site.
    pub sam: String,
    /// Cued by the nearest airborne aircraft within this radius, cells.
    pub cue_radius: f64,
    /// Steps toward that aircraft's position this many ticks ahead.
    pub lead_ticks: u32,
    /// HF speed, m/s.
    pub hf_speed_mps: f64,
    /// HF EW cue range, m.
    pub hf_cue_m: f64,
    /// HF set-up time after a move, s.
    pub hf_setup_s: f64,
}

/// Relation: an entity's HP grows, or a no-fire zone surrounds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetParams {
    /// The target.
    pub target: String,
}

/// Interaction: which communication radii shrink.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommShrinkParams {
    /// Shrink the home radius R_h.
    pub home: bool,
    /// Shrink the relay radius R_r.
    pub relay: bool,
}

/// Environment: a zone placed on the corridor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorridorZoneParams {
    /// The corridor cell index the zone is centred on, drawn uniformly.
    pub route_index: IndexRange,
    /// Offset from the corridor cell along the corridor normal, cells.
    pub lateral_offset: i64,
}

/// Goal: the patrol fighter's ring moves toward the corridor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatrolShiftParams {
    /// The patrol fighter.
    pub fighter: String,
}

/// Event: a new advanced fighter appears and engages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdvancedFighterParams {
    /// Appears this far from the corridor cell closest to the SAM along the normal, cells.
    pub normal_offset: f64,
    /// Orbit ring radius, cells.
    pub ring_radius: i64,
    /// Speed, cells per tick.
    pub speed: f64,
    /// Engagement range, cells.
    pub range: f64,
    /// Magazine.
    pub magazine: u32,
    /// Salvo.
    pub salvo: u32,
    /// Per-missile Pk.
    pub pk: f64,
    /// HF speed, m/s.
    pub hf_speed_mps: f64,
    /// HF detection probability at the detect radius.
    pub hf_detect_probability: f64,
    /// An explicit appearance cell instead of the corridor construction.
    #[serde(default)]
    pub cell: Option<Cell>,
}

/// Variant-specific parameters, after typing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoveltyParams {
    /// no_fire_entity.
    NoFireEntity(NoFireEntityParams),
    /// sam_range.
    SamRange(SamRangeParams),
    /// sam_mobile.
    SamMobile(SamMobileParams),
    /// target_hardening.
    TargetHardening(TargetParams),
    /// no_fire_zone.
    NoFireZone(TargetParams),
    /// comm_shrink.
    CommShrink(CommShrinkParams),
    /// weather_zone.
    WeatherZone(CorridorZoneParams),
    /// drone_swarm.
    DroneSwarm(CorridorZoneParams),
    /// patrol_shift.
    PatrolShift(PatrolShiftParams),
    /// advanced_fighter.
    AdvancedFighter(AdvancedFighterParams),
}

/// A fully typed novelty: the file with its params typed and the effective onset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Novelty {
    /// Label in run lists and reports (unique within an experiment).
    pub name: String,
    /// Class.
    pub class: NoveltyClass,
    /// Variant.
    pub variant: NoveltyVariant,
    /// Onset distribution in effect (the experiment's `injection` wins over the file's).
    pub onset: Onset,
    /// Strength distribution.
    pub strength: Strength,
    /// Typed parameters.
    pub params: NoveltyParams,
}
