//! Novelty file schema (`novelties/<variant>.yaml`; ../shared/SIMULATION.md §5): class,
//! variant, onset range, what it changes (`params`, typed per variant) and the strength
//! distribution (truncated normal).
//!
//! Invariant: this is the description of a novelty for the *runner and simulator*; the
//! agent never receives it.

use serde::{Deserialize, Serialize};

use super::experiment::Onset;
use crate::world::{Cell, NoveltyClass, NoveltyVariant};

/// Strength distribution: x ~ TN(mean, sd, min, max); `round` for integer parameters
/// (half away from zero, clamped ≥ 1); `fixed` pins x (tests, ablations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strength {
    /// The parameter it sets (must match the variant).
    pub param: String,
    /// Unit, for reports.
    pub unit: String,
    /// Mean of the underlying normal.
    pub mean: f64,
    /// Standard deviation (> 0).
    pub sd: f64,
    /// Lower truncation bound.
    pub min: f64,
    /// Upper truncation bound.
    pub max: f64,
    /// Round to an integer parameter.
    #[serde(default)]
    pub round: bool,
    /// A fixed strength instead of a draw (must lie in [min, max]).
    #[serde(default)]
    pub fixed: Option<f64>,
}

impl Strength {
    /// Whether `x` may be a fixed strength: finite and within `[min, max]`.
    pub fn admits(&self, x: f64) -> bool {
        x.is_finite() && self.min <= x && x <= self.max
    }

    /// The applied parameter for raw strength `x`.
    pub fn applied(&self, x: f64) -> f64 {
        if self.round {
            crate::rng::round_half_away(x).max(1.0)
        } else {
            x
        }
    }
}

/// A novelty file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoveltyFile {
    /// Label in run lists and reports; default: the file's stem, or the variant.
    #[serde(default)]
    pub name: Option<String>,
    /// Class.
    pub class: NoveltyClass,
    /// Variant.
    pub variant: NoveltyVariant,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Onset distribution t_N ~ U{min..=max}.
    #[serde(default)]
    pub onset: Onset,
    /// Strength distribution.
    pub strength: Strength,
    /// What it changes; typed per variant, see [`NoveltyParams`].
    #[serde(default)]
    pub params: yaml_serde::Value,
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
