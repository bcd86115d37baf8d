//! The paper's published values (PAPER.tex, Tables 1–3), shown beside ours in report.md.
//!
//! Each of the paper's columns is a novelty class; [`COLUMNS`] names the shipped novelty
//! that reproduces it (the paper's Table 1 "Generated Repair" column says which variant it
//! ran: relation is target hardening, environment a weather zone). A results set without
//! that novelty falls back to its only novelty of the class, if it has exactly one.
//! Invariant: these are the paper's numbers as printed; `None` is the paper's "-".

/// A class column of the paper's tables: (class, the novelty that reproduces it, label).
pub const COLUMNS: [(&str, &str, &str); 6] = [
    ("object", "no_fire_entity", "Object"),
    ("agent", "sam_range", "Agent"),
    ("relation", "target_hardening", "Relation"),
    ("environment", "weather_zone", "Environment"),
    ("goal", "patrol_shift", "Goal"),
    ("event", "advanced_fighter", "Event"),
];

/// Table 1 (medium fidelity, HYDRA): per class, in [`COLUMNS`] order.
pub struct Table1Row {
    /// Inconsistency score C.
    pub inconsistency: f64,
    /// Repair time in seconds (i7 2.6 GHz).
    pub repair_time_s: f64,
    /// % inconsistency reduction in the battle of the repair.
    pub reduction_current: f64,
    /// % inconsistency reduction in the next battle.
    pub reduction_next: f64,
    /// The generated repair, as printed.
    pub repair: &'static str,
    /// The variable of domains/military/mmo.yaml that the printed repair changes.
    pub mmo_variable: &'static str,
    /// Battles needed to reach a consistent model.
    pub repairs: f64,
}

/// Table 1, in [`COLUMNS`] order.
pub const TABLE1: [Table1Row; 6] = [
    Table1Row {
        inconsistency: 1.0,
        repair_time_s: 30.55,
        reduction_current: 100.0,
        reduction_next: 100.0,
        repair: "No Fire Entity + 1",
        mmo_variable: "no_fire_near",
        repairs: 1.0,
    },
    Table1Row {
        inconsistency: 20.0,
        repair_time_s: 74.02,
        reduction_current: 95.0,
        reduction_next: 100.0,
        repair: "Red Weapon Range + 1",
        mmo_variable: "red_weapon_range",
        repairs: 1.0,
    },
    Table1Row {
        inconsistency: 1.0,
        repair_time_s: 6.51,
        reduction_current: 100.0,
        reduction_next: 100.0,
        repair: "Enemy target HP + 1",
        mmo_variable: "enemy_hp",
        repairs: 1.0,
    },
    Table1Row {
        inconsistency: 10.0,
        repair_time_s: 51.39,
        reduction_current: 100.0,
        reduction_next: 100.0,
        repair: "Zone Row - 2, Zone Col - 1",
        mmo_variable: "environment_zone",
        repairs: 3.0,
    },
    Table1Row {
        inconsistency: 20.0,
        repair_time_s: 31.17,
        reduction_current: 95.0,
        reduction_next: 100.0,
        repair: "Red Weapon Range + 1",
        mmo_variable: "red_weapon_range",
        repairs: 1.0,
    },
    Table1Row {
        inconsistency: 20.0,
        repair_time_s: 31.17,
        reduction_current: 95.0,
        reduction_next: 100.0,
        repair: "Red Weapon Range + 1",
        mmo_variable: "red_weapon_range",
        repairs: 1.0,
    },
];

pub use crate::metrics::Measure;

/// Table 2's rows (high fidelity).
pub const TABLE2_ROWS: [Measure; 9] = [
    Measure::FalseNegative,
    Measure::TargetDestroyedPost,
    Measure::AircraftSurvivedPost,
    Measure::TargetDestroyedPre,
    Measure::AircraftSurvivedPre,
    Measure::Detection,
    Measure::FalsePositive,
    Measure::NoFireEntityDestroyedPost,
    Measure::NoFireEntityDestroyedPre,
];

/// Table 3's rows (medium fidelity).
pub const TABLE3_ROWS: [Measure; 8] = [
    Measure::FalseNegative,
    Measure::TargetDestroyedPost,
    Measure::AircraftSurvivedPost,
    Measure::TargetDestroyedPre,
    Measure::AircraftSurvivedPre,
    Measure::Detection,
    Measure::FalsePositive,
    Measure::NoFireEntityDestroyedPre,
];

/// Table 2 (high fidelity): the first four [`COLUMNS`], (baseline, HYDRA) per row of
/// [`TABLE2_ROWS`].
pub const TABLE2: [[(Option<f64>, Option<f64>); 9]; 4] = [
    // Object
    [
        (Some(100.0), Some(5.0)),
        (Some(0.0), Some(5.0)),
        (Some(0.0), Some(100.0)),
        (Some(100.0), Some(100.0)),
        (Some(100.0), Some(100.0)),
        (Some(0.0), Some(100.0)),
        (None, Some(0.0)),
        (Some(100.0), Some(5.0)),
        (Some(100.0), Some(100.0)),
    ],
    // Agent
    [
        (Some(100.0), Some(0.0)),
        (Some(0.0), Some(9.0)),
        (Some(0.0), Some(64.0)),
        (Some(100.0), Some(78.0)),
        (Some(100.0), Some(100.0)),
        (Some(0.0), Some(100.0)),
        (None, Some(22.0)),
        (None, None),
        (None, None),
    ],
    // Relation
    [
        (Some(100.0), Some(0.0)),
        (Some(0.0), Some(64.0)),
        (Some(100.0), Some(93.0)),
        (Some(100.0), Some(83.0)),
        (Some(100.0), Some(100.0)),
        (Some(0.0), Some(100.0)),
        (None, Some(17.0)),
        (None, None),
        (None, None),
    ],
    // Environment
    [
        (Some(100.0), Some(6.0)),
        (Some(0.0), Some(71.0)),
        (Some(100.0), Some(100.0)),
        (Some(100.0), Some(100.0)),
        (Some(100.0), Some(100.0)),
        (Some(0.0), Some(94.0)),
        (None, Some(0.0)),
        (None, None),
        (None, None),
    ],
];

/// Table 3 (medium fidelity, HYDRA): per row of [`TABLE3_ROWS`], per [`COLUMNS`] entry
/// (object, agent, relation, environment, goal, event), as the paper prints it.
pub const TABLE3: [[Option<f64>; 6]; 8] = {
    const ALL_5: [Option<f64>; 6] = [Some(5.0); 6];
    const ALL_100: [Option<f64>; 6] = [Some(100.0); 6];
    [
        ALL_5,
        [
            Some(5.0),
            Some(100.0),
            Some(100.0),
            Some(85.0),
            Some(100.0),
            Some(100.0),
        ],
        [
            Some(100.0),
            Some(50.0),
            Some(100.0),
            Some(100.0),
            Some(50.0),
            Some(50.0),
        ],
        ALL_100,
        ALL_100,
        ALL_100,
        [Some(0.0); 6],
        [Some(5.0), None, None, None, None, None],
    ]
};

/// The paper's value of measure `m` for `agent` in column `col` of [`COLUMNS`] at `fid`
/// (Table 2 in high fidelity, Table 3 for HYDRA in medium fidelity), if it prints one.
pub fn value(fid: &str, col: usize, agent: &str, m: Measure) -> Option<f64> {
    match fid {
        "high" => {
            let row = TABLE2_ROWS.iter().position(|r| *r == m)?;
            let (b, h) = TABLE2.get(col)?[row];
            match agent {
                "baseline" => b,
                "hydra" => h,
                _ => None,
            }
        }
        "medium" if agent == "hydra" => {
            let row = TABLE3_ROWS.iter().position(|r| *r == m)?;
            TABLE3[row][col]
        }
        _ => None,
    }
}

/// The settings the published tables are reproduced under: experiments/paper.yaml's
/// value of each sweepable key, by label (a test checks them against that file). The
/// paper itself prints none of them; `scenario` is the reference battlefield.
pub const PAPER_SETTINGS: [(&str, &str); 8] = [
    ("inconsistency.threshold", "0.5"),
    ("inconsistency.variant", "terminal"),
    ("inconsistency.gamma", "0.9"),
    ("planner.delta_t", "1"),
    ("planner.search", "gbfs"),
    ("planner.heuristic", "domain"),
    ("repair.budget", "200"),
    ("repair.max_depth", "3"),
];

/// Whether the swept `key` at `label` is the paper's setting: a key of
/// [`PAPER_SETTINGS`] at its value, or `scenario` naming the reference battlefield
/// (`domains/military/scenario.yaml`, however the path is spelled). Any other swept key
/// (e.g. `strength`, fixed where the paper draws it) is not the paper's setting.
pub fn is_paper_setting(key: &str, label: &str) -> bool {
    if key == "scenario" {
        return std::path::Path::new(label).ends_with("military/scenario.yaml");
    }
    PAPER_SETTINGS.iter().any(|(k, v)| *k == key && *v == label)
}
