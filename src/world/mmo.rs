//! The battlefield's model manipulation operators (paper, "Meta Model Repair"): the kinds
//! of change an MMO makes to the agent's model (a numeric variable, a boolean fact, a zone),
//! the entity classes it applies to and its bounds, as domains/<name>/mmo.yaml declares them.
//!
//! Invariant: plain data with serde derives; `config` deserialises and checks MMO files into
//! these types, the agent's repair applies them.

use serde::{Deserialize, Serialize};

/// What an MMO changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MmoKind {
    /// A numeric model variable per entity: `variable entity ±delta`.
    Numeric,
    /// A boolean model fact per entity, cast to 0/1 and back.
    Boolean,
    /// A circular zone: position in cells and radius.
    Zone,
}

/// The kind of a zone: of a zone MMO, and of the agent's modelled zone slots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ZoneKind {
    /// An environment (weather) zone: moves are unreliable, no fire, no link.
    Environment,
    /// A no-fly zone: entering it is forbidden (or deadly).
    NoFly,
}

/// Closed bounds of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

/// Entity classes an MMO may apply to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EntityClass {
    /// Friendly aircraft.
    Aircraft,
    /// The friendly base.
    Home,
    /// Any enemy ground entity.
    Enemy,
    /// Enemy ground entities with an engager.
    EnemyEngager,
    /// The objective(s).
    Objective,
    /// Known neutrals.
    Neutral,
}

/// One model manipulation operator (paper, "Meta Model Repair").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mmo {
    /// Unique id, used in repair records ("red_weapon_range SAM +1").
    pub id: String,
    /// Kind of change.
    pub kind: MmoKind,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The model variable (a PDDL function or predicate); numeric and boolean MMOs.
    #[serde(default)]
    pub variable: Option<String>,
    /// Entities it is instantiated for; numeric and boolean MMOs.
    #[serde(default)]
    pub applies_to: Option<EntityClass>,
    /// Step per application; numeric MMOs (sign gives direction).
    #[serde(default)]
    pub delta: Option<f64>,
    /// Whether the variable takes integers; numeric MMOs.
    #[serde(default)]
    pub integer: bool,
    /// Bounds of the variable (numeric) or of the zone radius (zone).
    #[serde(default)]
    pub bounds: Option<Bounds>,
    /// Zone kind; zone MMOs.
    #[serde(default)]
    pub zone: Option<ZoneKind>,
    /// Cells per position step (row/column ±step); zone MMOs.
    #[serde(default)]
    pub position_step: Option<i64>,
    /// Radius step in cells; zone MMOs.
    #[serde(default)]
    pub radius_step: Option<f64>,
}
