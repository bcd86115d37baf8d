//! The corridor (SIMULATION.md §2): the shortest 8-neighbour route from HOME to a cell
//! within weapon range of the objective that avoids the nominal SAM range; ties → fewest
//! turns, then least summed distance to the HOME–TGT line, then lexicographic order of
//! the cell sequence. Corridor-relative novelty placement uses it on any layout.
//!
//! Invariants: deterministic and exact (integer BFS layers; the only float criterion is
//! compared with a 1e-9 tolerance so that summation order cannot break a tie).

use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::world::{neighbours, Dir8};
use crate::world::{Cell, EnemyKind, Scenario};

/// A route from HOME: its moves and the cells visited (HOME at index 0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Route {
    /// The moves.
    pub moves: Vec<Dir8>,
    /// The cells, HOME first, fire cell last.
    pub cells: Vec<Cell>,
}

impl Route {
    /// The route in move notation (`NE*14`).
    pub fn notation(&self) -> String {
        crate::world::format_moves(&self.moves)
    }
}

/// The objective's cell (the first `objective: true` enemy).
pub fn objective_cell(scenario: &Scenario) -> Option<Cell> {
    scenario.enemy.iter().find(|e| e.objective).map(|e| e.cell)
}

/// Whether `c` lies within the nominal range of any SAM site.
pub fn in_nominal_sam_range(scenario: &Scenario, c: Cell) -> bool {
    scenario
        .enemy
        .iter()
        .filter(|e| e.kind == EnemyKind::SamSite)
        .filter_map(|e| e.engager.as_ref().map(|g| (e.cell, g.range)))
        .any(|(s, r)| c.dist(s) <= r)
}

/// Perpendicular distance from `c` to the line through `a` and `b`, in cells.
fn line_distance(a: Cell, b: Cell, c: Cell) -> f64 {
    let (dx, dy) = ((b.x - a.x) as f64, (b.y - a.y) as f64);
    let len = libm::sqrt(dx * dx + dy * dy);
    if len == 0.0 {
        return c.dist(a);
    }
    let cross = dx * (c.y - a.y) as f64 - dy * (c.x - a.x) as f64;
    cross.abs() / len
}

/// The corridor of `scenario`, or `None` if no route avoids the nominal SAM range.
pub fn corridor(scenario: &Scenario) -> Option<Route> {
    shortest_route(scenario, &|c| in_nominal_sam_range(scenario, c))
}

#[derive(Debug, Clone)]
struct Best {
    turns: u32,
    offset: f64,
    cells: Vec<Cell>,
}

fn better(a: &Best, b: &Best) -> bool {
    match a.turns.cmp(&b.turns) {
        Ordering::Less => return true,
        Ordering::Greater => return false,
        Ordering::Equal => {}
    }
    if (a.offset - b.offset).abs() > 1e-9 {
        return a.offset < b.offset;
    }
    a.cells < b.cells
}

/// The corridor rule with an arbitrary set of cells to avoid (besides leaving the grid):
/// the shortest route from HOME to a cell within the smallest aircraft weapon range of the
/// objective, tie-broken as [`corridor`]. `None` if the objective is unreachable.
pub fn shortest_route(scenario: &Scenario, avoid: &dyn Fn(Cell) -> bool) -> Option<Route> {
    let home = scenario.home.cell;
    let tgt = objective_cell(scenario)?;
    let range = scenario
        .aircraft
        .iter()
        .map(|a| a.weapon_range)
        .fold(f64::INFINITY, f64::min);
    let grid = scenario.grid;
    let goal = |c: Cell| c.dist(tgt) <= range && !avoid(c);
    if !grid.contains(home) {
        return None;
    }
    // BFS layers: only cells at depth k can be the k-th cell of a shortest route.
    let w = grid.width.max(0) as usize;
    let idx = |c: Cell| c.y as usize * w + c.x as usize;
    let mut depth = vec![u32::MAX; w * grid.height.max(0) as usize];
    depth[idx(home)] = 0;
    let mut layer = vec![home];
    let mut layers = vec![layer.clone()];
    let mut found = goal(home);
    while !found && !layer.is_empty() {
        let mut next = Vec::new();
        for &c in &layer {
            for n in neighbours(&grid, c) {
                if depth[idx(n)] == u32::MAX && !avoid(n) {
                    depth[idx(n)] = layers.len() as u32;
                    next.push(n);
                    found |= goal(n);
                }
            }
        }
        next.sort();
        layers.push(next.clone());
        layer = next;
    }
    if !found {
        return None;
    }
    // DP over layers on (cell, incoming move): turns, then line offset, then cells.
    let mut states: BTreeMap<(Cell, Option<Dir8>), Best> = BTreeMap::new();
    states.insert(
        (home, None),
        Best {
            turns: 0,
            offset: 0.0,
            cells: vec![home],
        },
    );
    for k in 1..layers.len() {
        let mut next: BTreeMap<(Cell, Option<Dir8>), Best> = BTreeMap::new();
        for ((c, incoming), best) in &states {
            for d in Dir8::ALL {
                let n = crate::world::step(*c, d);
                if !grid.contains(n) || depth[idx(n)] != k as u32 {
                    continue;
                }
                let turn = u32::from(incoming.is_some_and(|i| i != d));
                let mut cells = best.cells.clone();
                cells.push(n);
                let cand = Best {
                    turns: best.turns + turn,
                    offset: best.offset + line_distance(home, tgt, n),
                    cells,
                };
                match next.get(&(n, Some(d))) {
                    Some(b) if !better(&cand, b) => {}
                    _ => {
                        next.insert((n, Some(d)), cand);
                    }
                }
            }
        }
        states = next;
    }
    let best = states
        .into_iter()
        .filter(|((c, _), _)| goal(*c))
        .map(|(_, b)| b)
        .reduce(|a, b| if better(&b, &a) { b } else { a })?;
    let moves = best
        .cells
        .windows(2)
        .filter_map(|w| Dir8::toward(w[0], w[1]))
        .collect();
    Some(Route {
        moves,
        cells: best.cells,
    })
}
