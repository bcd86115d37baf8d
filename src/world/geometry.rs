//! Battlefield geometry: grid cells, the grid, the eight compass moves and the move
//! notation (`NE*5 N NE`) of SIMULATION.md §2–3. Shared by the simulators, the novelty
//! placement, the route executors and the agent.
//!
//! Invariants: pure integer geometry (no randomness, no floats except the Euclidean range
//! checks of [`Cell::dist`]); knows nothing of entities, novelties or the agent. Positions
//! are cells `[x, y]`, x east, y north.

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

/// One of the eight 8-neighbour moves (SIMULATION.md §3: `Move(Dir8)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dir8 {
    /// North (+y).
    N,
    /// North-east.
    NE,
    /// East (+x).
    E,
    /// South-east.
    SE,
    /// South (−y).
    S,
    /// South-west.
    SW,
    /// West (−x).
    W,
    /// North-west.
    NW,
}

impl Dir8 {
    /// Every direction, in the fixed order used for uniform draws and tie-breaks.
    pub const ALL: [Dir8; 8] = [
        Dir8::N,
        Dir8::NE,
        Dir8::E,
        Dir8::SE,
        Dir8::S,
        Dir8::SW,
        Dir8::W,
        Dir8::NW,
    ];

    /// The cell offset `(dx, dy)`.
    pub fn delta(self) -> (i64, i64) {
        match self {
            Dir8::N => (0, 1),
            Dir8::NE => (1, 1),
            Dir8::E => (1, 0),
            Dir8::SE => (1, -1),
            Dir8::S => (0, -1),
            Dir8::SW => (-1, -1),
            Dir8::W => (-1, 0),
            Dir8::NW => (-1, 1),
        }
    }

    /// The notation name (`NE`).
    pub fn name(self) -> &'static str {
        match self {
            Dir8::N => "N",
            Dir8::NE => "NE",
            Dir8::E => "E",
            Dir8::SE => "SE",
            Dir8::S => "S",
            Dir8::SW => "SW",
            Dir8::W => "W",
            Dir8::NW => "NW",
        }
    }

    /// Parses a notation name.
    pub fn parse(s: &str) -> Option<Dir8> {
        Dir8::ALL.into_iter().find(|d| d.name() == s)
    }

    /// The direction of the greedy one-cell step from `from` toward `to` (sign of each
    /// axis), or `None` when they coincide.
    pub fn toward(from: Cell, to: Cell) -> Option<Dir8> {
        let d = ((to.x - from.x).signum(), (to.y - from.y).signum());
        Dir8::ALL.into_iter().find(|dir| dir.delta() == d)
    }
}

/// The cell one move from `c` (may lie off the grid).
pub fn step(c: Cell, d: Dir8) -> Cell {
    let (dx, dy) = d.delta();
    Cell {
        x: c.x + dx,
        y: c.y + dy,
    }
}

/// The in-grid 8-neighbours of `c`, in [`Dir8::ALL`] order.
pub fn neighbours(grid: &Grid, c: Cell) -> impl Iterator<Item = Cell> + '_ {
    Dir8::ALL
        .into_iter()
        .map(move |d| step(c, d))
        .filter(|n| grid.contains(*n))
}

/// Why a move string is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MoveNotationError {
    /// A token is not `DIR` or `DIR*count`.
    #[error("move token `{0}` is not one of N NE E SE S SW W NW, optionally `*count`")]
    BadToken(String),
}

/// Parses move notation: whitespace-separated `DIR` or `DIR*count` tokens.
pub fn parse_moves(s: &str) -> Result<Vec<Dir8>, MoveNotationError> {
    let mut out = Vec::new();
    for tok in s.split_whitespace() {
        let (name, count) = match tok.split_once('*') {
            Some((n, k)) => (
                n,
                k.parse::<usize>()
                    .map_err(|_| MoveNotationError::BadToken(tok.to_string()))?,
            ),
            None => (tok, 1),
        };
        let d = Dir8::parse(name).ok_or_else(|| MoveNotationError::BadToken(tok.to_string()))?;
        out.extend(std::iter::repeat_n(d, count));
    }
    Ok(out)
}

/// Writes moves back in notation, runs of equal moves as `DIR*count`.
pub fn format_moves(moves: &[Dir8]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < moves.len() {
        let mut j = i;
        while j < moves.len() && moves[j] == moves[i] {
            j += 1;
        }
        let n = j - i;
        parts.push(if n == 1 {
            moves[i].name().to_string()
        } else {
            format!("{}*{n}", moves[i].name())
        });
        i = j;
    }
    parts.join(" ")
}

/// The cells visited by `moves` from `start`, `start` included (index 0).
pub fn route_cells(start: Cell, moves: &[Dir8]) -> Vec<Cell> {
    let mut cells = Vec::with_capacity(moves.len() + 1);
    let mut c = start;
    cells.push(c);
    for &d in moves {
        c = step(c, d);
        cells.push(c);
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notation_round_trips() {
        let m = parse_moves("NE*5 NW NE N NE*2 E NE E NE*3").unwrap_or_default();
        assert_eq!(m.len(), 16);
        assert_eq!(format_moves(&m), "NE*5 NW NE N NE*2 E NE E NE*3");
        assert!(parse_moves("NE*x").is_err());
        assert!(parse_moves("Q").is_err());
    }

    #[test]
    fn p2_ends_at_the_fire_cell() {
        let m = parse_moves("NE*14").unwrap_or_default();
        let cells = route_cells(Cell { x: 1, y: 1 }, &m);
        assert_eq!(cells.last(), Some(&Cell { x: 15, y: 15 }));
    }
}
