//! Route files (`domains/<name>/routes/*.yaml`): a scripted strike for `hydra-exp sim` —
//! the moves from HOME flown in formation, the shots at the route's end, an optional relay
//! cell. Schema and checks; docs/simulation.md, "Route files".
//!
//! Invariant: plain data and read-only checks, like the other schemas; the moves are checked
//! with the scenario's own move grammar ([`parse_route`]), so every accepted route can be
//! flown. Must not know: the simulators.

use serde::{Deserialize, Serialize};

use super::diag::KeyPath;
use super::validate::{parse_route, Checker};
use crate::diagnostic::did_you_mean;
use crate::world::{Cell, Scenario};

/// A route file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RouteFile {
    /// Label; default: the file's stem.
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Moves from HOME to the fire cell in move notation (`NE*5 N NE E`).
    pub moves: String,
    /// The entity the shots aim at.
    pub target: String,
    /// The designated shooter; default: the first aircraft.
    #[serde(default)]
    pub shooter: Option<String>,
    /// Releases at the fire cell.
    #[serde(default = "one_shot")]
    pub shots: u32,
    /// MF: a relay cell for the UAV, commanded on the first tick.
    #[serde(default)]
    pub relay: Option<Cell>,
}

fn one_shot() -> u32 {
    1
}

fn root() -> KeyPath {
    KeyPath::root()
}

fn unknown(c: &mut Checker, key: &str, what: &str, id: &str, ids: &[&str]) {
    let expected = format!(
        "one of {}",
        ids.iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let message = format!("the scenario has no {what} `{id}`");
    match did_you_mean(id, ids.iter().copied()) {
        Some(s) => c.err_help(
            &root().key(key),
            message,
            expected,
            format!("did you mean `{s}`?"),
        ),
        None => c.err(&root().key(key), message, expected),
    }
}

/// Checks a route file; with a scenario also its geometry and references.
pub fn check_route_file(c: &mut Checker, r: &RouteFile, scenario: Option<&Scenario>) {
    let steps = match parse_route(&r.moves) {
        Ok(s) if s.is_empty() => {
            c.err(
                &root().key("moves"),
                "no moves",
                "at least one move, e.g. `NE*14`",
            );
            return;
        }
        Ok(s) => s,
        Err(e) => {
            c.err(
                &root().key("moves"),
                format!("bad move {e}"),
                "moves N NE E SE S SW W NW, optionally `DIR*count`, e.g. `NE*5 N NE E`",
            );
            return;
        }
    };
    let Some(s) = scenario else {
        return;
    };
    let mut cell = s.home.cell;
    for (i, (dx, dy)) in steps.iter().enumerate() {
        cell = Cell {
            x: cell.x + dx,
            y: cell.y + dy,
        };
        if !s.grid.contains(cell) {
            c.err(
                &root().key("moves"),
                format!(
                    "move {} leaves the {}×{} grid at {cell}",
                    i + 1,
                    s.grid.width,
                    s.grid.height
                ),
                "a route that stays on the grid",
            );
            break;
        }
    }
    let entities: Vec<&str> = s
        .enemy
        .iter()
        .map(|e| e.id.as_str())
        .chain(s.neutral.iter().map(|n| n.id.as_str()))
        .collect();
    if !entities.contains(&r.target.as_str()) {
        unknown(c, "target", "entity", &r.target, &entities);
    }
    let aircraft: Vec<&str> = s.aircraft.iter().map(|a| a.id.as_str()).collect();
    if let Some(id) = &r.shooter {
        if !aircraft.contains(&id.as_str()) {
            unknown(c, "shooter", "aircraft", id, &aircraft);
        }
    }
    if let Some(cell) = r.relay {
        if !s.grid.contains(cell) {
            c.err(
                &root().key("relay"),
                format!("cell {cell} is off the grid"),
                format!(
                    "[x, y] with 0 ≤ x < {} and 0 ≤ y < {}",
                    s.grid.width, s.grid.height
                ),
            );
        }
    }
}
