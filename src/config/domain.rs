//! Domain folder schemas (`domains/<name>/`): the manifest (domain.yaml), the scenario
//! (scenario.yaml), the MMO set (mmo.yaml) and the observation mapping (observation.yaml).
//!
//! Invariant: these are plain data; every number of the battlefield lives in these files
//! (../shared/SIMULATION.md §2), none in code. Positions are grid cells `[x, y]`, x east,
//! y north; HF converts with `cell_km`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A grid cell `[x, y]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(from = "[i64; 2]", into = "[i64; 2]")]
pub struct Cell {
    /// Column, east positive.
    pub x: i64,
    /// Row, north positive.
    pub y: i64,
}

impl From<[i64; 2]> for Cell {
    fn from(a: [i64; 2]) -> Self {
        Cell { x: a[0], y: a[1] }
    }
}

impl From<Cell> for [i64; 2] {
    fn from(c: Cell) -> Self {
        [c.x, c.y]
    }
}

impl Cell {
    /// Euclidean distance between cell centres, in cells.
    pub fn dist(self, o: Cell) -> f64 {
        let dx = (self.x - o.x) as f64;
        let dy = (self.y - o.y) as f64;
        libm::sqrt(dx * dx + dy * dy)
    }

    /// Chebyshev (8-neighbourhood) distance, in cells.
    pub fn chebyshev(self, o: Cell) -> i64 {
        (self.x - o.x).abs().max((self.y - o.y).abs())
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// `domains/<name>/domain.yaml`: what the folder holds. Paths are relative to the folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainManifest {
    /// The domain's name.
    pub name: String,
    /// The hand-written PDDL+ domain file (may not exist yet; only declared).
    pub pddl: String,
    /// The scenario.
    pub scenario: String,
    /// The default MMO set.
    pub mmo: String,
    /// The observation mapping.
    pub observation: String,
    /// The fidelity preset files.
    pub fidelity: FidelityFiles,
}

/// Preset files per fidelity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FidelityFiles {
    /// Medium-fidelity preset.
    pub medium: String,
    /// High-fidelity preset.
    pub high: String,
}

/// The battlefield grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Cells along x.
    pub width: i64,
    /// Cells along y.
    pub height: i64,
}

impl Grid {
    /// Whether `c` lies on the grid.
    pub fn contains(&self, c: Cell) -> bool {
        (0..self.width).contains(&c.x) && (0..self.height).contains(&c.y)
    }
}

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
    /// Entity id.
    pub id: String,
    /// Its cell.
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
    /// Entity id.
    pub id: String,
    /// Kind.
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
    /// Entity id.
    pub id: String,
    /// Kind.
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
    /// Entity id.
    pub id: String,
    /// Kind.
    pub kind: EnemyKind,
    /// Its cell.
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
    /// Entity id.
    pub id: String,
    /// Kind.
    pub kind: NeutralKind,
    /// Its cell.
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
    /// Entity id.
    pub id: String,
    /// Kind.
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

/// mmo.yaml: the model manipulation operators available to repair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MmoFile {
    /// The operators.
    pub mmos: Vec<Mmo>,
}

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

/// Zone kinds for zone MMOs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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

/// The observed variables of the terminal-state inconsistency check (SIMULATION.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObservedVariable {
    /// Each aircraft's status (destroyed or not).
    AircraftStatus,
    /// Each aircraft's final location (the movement fault).
    AircraftLocation,
    /// Each enemy entity's status (remaining HP).
    EnemyStatus,
    /// The no-fire news report (protected entities destroyed).
    NewsReport,
    /// Each known neutral's status.
    NeutralStatus,
}

impl ObservedVariable {
    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            ObservedVariable::AircraftStatus => "aircraft_status",
            ObservedVariable::AircraftLocation => "aircraft_location",
            ObservedVariable::EnemyStatus => "enemy_status",
            ObservedVariable::NewsReport => "news_report",
            ObservedVariable::NeutralStatus => "neutral_status",
        }
    }
}

/// observation.yaml: how observed terminal variables map to model (PDDL) symbols.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationMapping {
    /// One entry per observed variable.
    pub terminal: Vec<ObservationEntry>,
}

/// One observed variable and the model symbols it is compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationEntry {
    /// The observed variable.
    pub variable: ObservedVariable,
    /// The entities it ranges over (none for a global variable).
    #[serde(default)]
    pub over: Option<EntityClass>,
    /// The PDDL functions or predicates that predict it.
    pub model: Vec<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
}
