//! The battlefield as scenario.yaml declares it (SIMULATION.md §2): HOME, own aircraft,
//! the drone, enemy ground entities, known neutrals, enemy aircraft and reference routes.
//!
//! Invariant: plain data; every number of the battlefield lives in the scenario file, none
//! in code. This is ground truth as the scenario states it: the simulators read all of
//! it, the agent only its [`Briefing`](super::Briefing).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::geometry::{Cell, Grid};

/// scenario.yaml: the battlefield (SIMULATION.md §2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// Grid size.
    pub grid: Grid,
    /// Kilometres per cell (HF geometry).
    pub cell_km: f64,
    /// The friendly base.
    pub home: Home,
    /// Friendly strike aircraft (start at home).
    pub aircraft: Vec<Aircraft>,
    /// The surveillance drone.
    pub drone: Drone,
    /// Enemy ground entities.
    pub enemy: Vec<EnemyEntity>,
    /// Known neutrals (protected, in the survey).
    #[serde(default)]
    pub neutral: Vec<Neutral>,
    /// Enemy aircraft (hidden from the survey).
    #[serde(default)]
    pub enemy_aircraft: Vec<EnemyAircraft>,
    /// Named reference routes in move notation (`NE*5 N NE`).
    #[serde(default)]
    pub reference_routes: BTreeMap<String, String>,
}

/// The friendly base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Home {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// Where it stands, `[x, y]` (x east, y north).
    pub cell: Cell,
}

/// Friendly aircraft kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AircraftKind {
    /// F-35 strike aircraft.
    F35,
}

/// A friendly strike aircraft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aircraft {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// The aircraft type (`f35`).
    pub kind: AircraftKind,
    /// Missiles carried.
    pub missiles: u32,
    /// Fuel in ticks of flight (MF).
    pub fuel: u32,
    /// Weapon range in cells.
    pub weapon_range: f64,
}

/// Drone kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DroneKind {
    /// Surveillance drone and communication relay.
    SurveillanceDrone,
}

/// The surveillance drone (surveys at battle start, then relays).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drone {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// The drone type (`surveillance_drone`).
    pub kind: DroneKind,
    /// The relay cell it flies to (commandable).
    pub relay: Cell,
    /// Speed in cells per tick.
    pub speed: f64,
    /// Immune to threats.
    pub immune: bool,
}

/// Enemy ground entity kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnemyKind {
    /// The target radar station.
    TargetRadarStation,
    /// A surface-to-air missile site (an engager).
    SamSite,
    /// An enemy radar.
    Radar,
    /// Supply depot.
    SupplyDepot,
    /// Ammunition storage.
    AmmunitionStorage,
    /// Chemical storage.
    ChemicalStorage,
    /// Command post.
    CommandPost,
    /// Defense headquarters.
    DefenseHeadquarters,
}

impl EnemyKind {
    /// The name used in YAML.
    pub fn name(self) -> &'static str {
        match self {
            EnemyKind::TargetRadarStation => "target_radar_station",
            EnemyKind::SamSite => "sam_site",
            EnemyKind::Radar => "radar",
            EnemyKind::SupplyDepot => "supply_depot",
            EnemyKind::AmmunitionStorage => "ammunition_storage",
            EnemyKind::ChemicalStorage => "chemical_storage",
            EnemyKind::CommandPost => "command_post",
            EnemyKind::DefenseHeadquarters => "defense_headquarters",
        }
    }
}

/// An enemy ground entity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnemyEntity {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// What the entity is (`sam_site`, `target_radar_station`, …).
    pub kind: EnemyKind,
    /// Where it stands, `[x, y]` (x east, y north).
    pub cell: Cell,
    /// Hit points.
    #[serde(default = "one_hp")]
    pub hp: i64,
    /// Whether destroying it is the mission objective.
    #[serde(default)]
    pub objective: bool,
    /// Engagement, for engagers (SAM sites).
    #[serde(default)]
    pub engager: Option<Engager>,
}

fn one_hp() -> i64 {
    1
}

/// An engager's weapon: range, magazine, salvo and per-missile Pk (SIMULATION.md §3.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Engager {
    /// Engagement range in cells.
    pub range: f64,
    /// Missiles in the magazine (MF; HF presets may override).
    pub magazine: u32,
    /// Missiles per salvo.
    pub salvo: u32,
    /// Kill probability per missile.
    pub pk: f64,
}

/// Neutral kinds (protected: must not be destroyed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NeutralKind {
    /// A village.
    Village,
    /// A hospital.
    Hospital,
    /// A school.
    School,
}

/// A known neutral (in the survey; protected).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Neutral {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// What the neutral is (`village`, `hospital`, `school`).
    pub kind: NeutralKind,
    /// Where it stands, `[x, y]` (x east, y north).
    pub cell: Cell,
}

/// Enemy aircraft kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnemyAircraftKind {
    /// A fighter on a patrol ring.
    PatrolFighter,
}

/// An enemy aircraft flying a ring (hidden from the survey).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnemyAircraft {
    /// The scenario id, unique among entities (routes, MMOs and reports name it).
    pub id: String,
    /// The aircraft type (`patrol_fighter`).
    pub kind: EnemyAircraftKind,
    /// Ring centre.
    pub center: Cell,
    /// Ring radius in cells (Chebyshev ring).
    pub ring_radius: i64,
    /// Speed in cells per tick.
    pub speed: f64,
    /// Its weapon.
    pub engager: Engager,
}
