//! Semantic checks of typed configuration: ranges, references, geometry. Each check adds a
//! located [`ConfigError`]; all checks of a document run, so every error is reported.
//!
//! Invariant: checks only read; they never fix a value silently.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use super::diag::{ConfigError, KeyPath};
use super::domain::{Mmo, MmoFile, MmoKind, ObservationMapping};
use super::experiment::{ExperimentFile, Onset};
use super::load::Loaded;
use super::novelty::{NoveltyFile, NoveltyParams, Strength};
use crate::diagnostic::did_you_mean;
use crate::domains::Plugin;
use crate::world::Fidelity;
use crate::world::{Cell, EnemyKind, Engager, Scenario};

/// Collects diagnostics against one document.
pub struct Checker<'a> {
    doc: &'a Loaded,
    /// Where the checked value sits inside the document.
    at: KeyPath,
    /// The diagnostics found so far.
    pub diags: &'a mut Vec<ConfigError>,
}

impl<'a> Checker<'a> {
    /// A checker for the value at `at` in `doc`.
    pub fn new(doc: &'a Loaded, at: KeyPath, diags: &'a mut Vec<ConfigError>) -> Self {
        Checker { doc, at, diags }
    }

    /// Reports an error at `path` (relative to the checked value).
    pub fn err(&mut self, path: &KeyPath, message: impl Into<String>, expected: impl Into<String>) {
        let full = self.at.join(path);
        let d = self.doc.diag(&full, message).expected(expected);
        self.diags.push(d);
    }

    /// Reports an error with a hint.
    pub fn err_help(
        &mut self,
        path: &KeyPath,
        message: impl Into<String>,
        expected: impl Into<String>,
        help: impl Into<String>,
    ) {
        let full = self.at.join(path);
        let d = self.doc.diag(&full, message).expected(expected).help(help);
        self.diags.push(d);
    }

    /// Reports an error, with a hint when there is one (a did-you-mean).
    pub fn err_hint(
        &mut self,
        path: &KeyPath,
        message: impl Into<String>,
        expected: impl Into<String>,
        help: Option<String>,
    ) {
        match help {
            Some(h) => self.err_help(path, message, expected, h),
            None => self.err(path, message, expected),
        }
    }

    fn positive(&mut self, path: &KeyPath, v: f64) {
        if !(v.is_finite() && v > 0.0) {
            self.err(path, format!("must be positive, found {v}"), "a number > 0");
        }
    }

    fn non_negative(&mut self, path: &KeyPath, v: f64) {
        if !(v.is_finite() && v >= 0.0) {
            self.err(
                path,
                format!("must not be negative, found {v}"),
                "a number ≥ 0",
            );
        }
    }

    fn probability(&mut self, path: &KeyPath, v: f64) {
        if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
            self.err(
                path,
                format!("is not a probability: {v}"),
                "a number in [0, 1]",
            );
        }
    }
}

fn root() -> KeyPath {
    KeyPath::root()
}

/// Checks an experiment file's own values (references are checked by the resolver).
pub fn check_experiment(c: &mut Checker, e: &ExperimentFile, unit: Unit) {
    if e.name.trim().is_empty() {
        c.err(&root().key("name"), "is empty", "a short name, e.g. paper");
    } else if !e
        .name
        .chars()
        .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
    {
        c.err(
            &root().key("name"),
            format!("`{}` is not usable as a directory name", e.name),
            "letters, digits, `-`, `_` and `.`",
        );
    }
    if e.trials == 0 {
        c.err(
            &root().key("trials"),
            "the matrix is empty: `trials` is 0",
            "trials ≥ 1",
        );
    }
    if e.battles < 2 {
        c.err(
            &root().key("battles"),
            format!(
                "a campaign of {} battles has no pre-novelty battle",
                e.battles
            ),
            "battles ≥ 2",
        );
    }
    for (key, len) in [
        ("fidelities", e.fidelities.len()),
        ("agents", e.agents.len()),
        ("novelties", e.novelties.len()),
    ] {
        if len == 0 {
            c.err(
                &root().key(key),
                format!("the matrix is empty: `{key}` has no entries"),
                "at least one entry",
            );
        }
    }
    let mut seen = BTreeSet::new();
    for (i, f) in e.fidelities.iter().enumerate() {
        if !seen.insert(*f) {
            c.err(
                &root().key("fidelities").index(i),
                format!("`{}` is listed twice", f.name()),
                "each fidelity once",
            );
        }
    }
    let mut seen = BTreeSet::new();
    for (i, a) in e.agents.iter().enumerate() {
        if !seen.insert(*a) {
            c.err(
                &root().key("agents").index(i),
                format!("`{}` is listed twice", a.name()),
                "each agent once",
            );
        }
    }
    if let Some(inj) = e.injection {
        check_onset(c, &root().key("injection"), inj, e.battles, unit);
    }
    let inc = &e.inconsistency;
    let p = root().key("inconsistency");
    if !(inc.gamma.is_finite() && inc.gamma > 0.0 && inc.gamma < 1.0) {
        c.err(
            &p.key("gamma"),
            format!("γ = {} is outside (0, 1)", inc.gamma),
            "0 < gamma < 1",
        );
    }
    c.non_negative(&p.key("threshold"), inc.threshold);
    if let Some(t) = inc.thresholds {
        c.non_negative(&p.key("thresholds").key("medium"), t.medium);
        c.non_negative(&p.key("thresholds").key("high"), t.high);
    }
    for (k, w) in inc.weights.entries() {
        c.non_negative(&p.key("weights").key(k), w);
    }
    for (f, m) in [("medium", inc.movement.medium), ("high", inc.movement.high)] {
        c.non_negative(&p.key("movement").key(f).key("min"), m.min);
        c.non_negative(&p.key("movement").key(f).key("margin"), m.margin);
    }
    let pl = &e.planner;
    let p = root().key("planner");
    c.positive(&p.key("delta_t"), pl.delta_t);
    if !(pl.weight.is_finite() && pl.weight >= 1.0) {
        c.err(
            &p.key("weight"),
            format!("weight {} is below 1", pl.weight),
            "weight ≥ 1",
        );
    }
    if pl.max_nodes == 0 {
        c.err(
            &p.key("max_nodes"),
            "is 0: no node could be expanded",
            "max_nodes ≥ 1",
        );
    }
    c.positive(&p.key("timeout_s"), pl.timeout_s);
    if pl.max_memory_mb < 16 {
        c.err(
            &p.key("max_memory_mb"),
            format!("{} MiB is too little for any search", pl.max_memory_mb),
            "max_memory_mb ≥ 16",
        );
    }
    if let Some(h) = pl.horizon {
        c.positive(&p.key("horizon"), h);
    }
    if e.repair.budget == 0 {
        c.err(
            &root().key("repair").key("budget"),
            "is 0: repair could not evaluate any candidate",
            "budget ≥ 1",
        );
    }
    if e.repair.max_depth == 0 {
        c.err(
            &root().key("repair").key("max_depth"),
            "is 0: no MMO could be applied",
            "max_depth ≥ 1",
        );
    }
}

/// What the `battles` of an experiment are: the battlefield's battles or CartPole's
/// episodes (the word its diagnostics use).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// A battle of a campaign.
    Battle,
    /// An episode of a trial.
    Episode,
}

impl Unit {
    fn word(self) -> &'static str {
        match self {
            Unit::Battle => "battle",
            Unit::Episode => "episode",
        }
    }
}

/// Checks that an onset range lies inside a campaign of `battles` battles (or a trial of
/// that many episodes), leaving at least one before the novelty (which calibrates the
/// movement threshold and gives the pre-novelty score).
pub fn check_onset(c: &mut Checker, path: &KeyPath, onset: Onset, battles: u32, unit: Unit) {
    if onset.min > onset.max {
        c.err(
            path,
            format!("min {} > max {}", onset.min, onset.max),
            "min ≤ max",
        );
        return;
    }
    if onset.min < 1 || onset.max >= battles {
        c.err(
            path,
            format!(
                "t_N in {}..={} is outside the {} of {battles} {}s",
                onset.min,
                onset.max,
                if unit == Unit::Battle {
                    "campaign"
                } else {
                    "trial"
                },
                unit.word()
            ),
            format!(
                "1 ≤ min ≤ max ≤ {} ({w}s are numbered 0..{battles}, {w} 0 is pre-novelty)",
                battles.saturating_sub(1),
                w = unit.word()
            ),
        );
    }
}

/// Checks a novelty file's values (typed params are checked by the resolver).
pub fn check_novelty(c: &mut Checker, n: &NoveltyFile) {
    if n.variant.class() != n.class {
        c.err(
            &root().key("class"),
            format!(
                "variant `{}` belongs to class `{}`, not `{}`",
                n.variant.name(),
                n.variant.class().name(),
                n.class.name()
            ),
            format!("class: {}", n.variant.class().name()),
        );
    }
    check_strength(c, &n.strength, n.variant.name(), n.variant.strength_param());
    check_onset_order(c, n.onset);
}

/// Checks a strength distribution: the parameter `param` of novelty `variant`, a positive
/// sd, finite bounds around the mean, a fixed value within them.
pub fn check_strength(c: &mut Checker, s: &Strength, variant: &str, param: &str) {
    let p = root().key("strength");
    if s.param != param {
        c.err(
            &p.key("param"),
            format!("`{}` is not the strength of `{variant}`", s.param),
            format!("param: {param}"),
        );
    }
    if !(s.sd.is_finite() && s.sd > 0.0) {
        c.err(
            &p.key("sd"),
            format!("sd = {} must be positive", s.sd),
            "sd > 0",
        );
    }
    let bounded = s.min.is_finite() && s.max.is_finite() && s.min < s.max;
    if !bounded {
        c.err(
            &p.key("min"),
            format!("min {} must be below max {}", s.min, s.max),
            "min < max, both finite",
        );
    }
    if bounded && !(s.min..=s.max).contains(&s.mean) {
        c.err(
            &p.key("mean"),
            format!("mean {} lies outside [{}, {}]", s.mean, s.min, s.max),
            "min ≤ mean ≤ max",
        );
    }
    if let Some(x) = s.fixed {
        if !s.admits(x) {
            c.err(
                &p.key("fixed"),
                format!("strength {x} is outside its bounds [{}, {}]", s.min, s.max),
                "min ≤ fixed ≤ max",
            );
        }
    }
}

/// Checks that a novelty file's onset range is not empty.
pub fn check_onset_order(c: &mut Checker, onset: Onset) {
    if onset.min > onset.max {
        c.err(
            &root().key("onset"),
            format!("min {} > max {}", onset.min, onset.max),
            "min ≤ max",
        );
    }
}

/// Checks typed novelty params against the scenario they will act on.
pub fn check_novelty_params(c: &mut Checker, params: &NoveltyParams, scenario: &Scenario) {
    let p = root().key("params");
    let enemy = |id: &str| scenario.enemy.iter().find(|e| e.id == id);
    let want_enemy = |c: &mut Checker, key: &str, id: &str, kind: Option<EnemyKind>| match enemy(id)
    {
        None => {
            let ids: Vec<&str> = scenario.enemy.iter().map(|e| e.id.as_str()).collect();
            let help =
                did_you_mean(id, ids.iter().copied()).map(|s| format!("did you mean `{s}`?"));
            let expected = format!("an enemy id of scenario `{}`", scenario.name);
            c.err_hint(
                &p.key(key),
                format!("no enemy entity `{id}`"),
                expected,
                help,
            );
        }
        Some(e) => {
            if let Some(k) = kind {
                if e.kind != k {
                    c.err(
                        &p.key(key),
                        format!("`{id}` is a {}, not a {}", e.kind.name(), k.name()),
                        format!("the id of a {}", k.name()),
                    );
                }
            }
        }
    };
    match params {
        NoveltyParams::NoFireEntity(x) => {
            want_enemy(c, "target", &x.target, None);
            if x.within_chebyshev < 1 {
                c.err(
                    &p.key("within_chebyshev"),
                    "must be at least 1",
                    "within_chebyshev ≥ 1",
                );
            }
        }
        NoveltyParams::SamRange(x) => want_enemy(c, "sam", &x.sam, Some(EnemyKind::SamSite)),
        NoveltyParams::SamMobile(x) => want_enemy(c, "sam", &x.sam, Some(EnemyKind::SamSite)),
        NoveltyParams::TargetHardening(x) | NoveltyParams::NoFireZone(x) => {
            want_enemy(c, "target", &x.target, None)
        }
        NoveltyParams::CommShrink(x) => {
            if !x.home && !x.relay {
                c.err(&p, "shrinks nothing", "home: true or relay: true");
            }
        }
        NoveltyParams::WeatherZone(x) | NoveltyParams::DroneSwarm(x) => {
            if x.route_index.min > x.route_index.max {
                c.err(&p.key("route_index"), "min > max", "min ≤ max");
            } else if x.route_index.min == 0 {
                c.err(
                    &p.key("route_index").key("min"),
                    "index 0 is HOME; a zone is never placed there",
                    "min ≥ 1",
                );
            }
        }
        NoveltyParams::PatrolShift(x) => {
            if !scenario.enemy_aircraft.iter().any(|a| a.id == x.fighter) {
                c.err(
                    &p.key("fighter"),
                    format!("no enemy aircraft `{}`", x.fighter),
                    format!("an enemy_aircraft id of scenario `{}`", scenario.name),
                );
            }
        }
        NoveltyParams::AdvancedFighter(x) => {
            c.positive(&p.key("range"), x.range);
            c.positive(&p.key("speed"), x.speed);
            c.probability(&p.key("pk"), x.pk);
            if let Some(cell) = x.cell {
                if !scenario.grid.contains(cell) {
                    c.err(
                        &p.key("cell"),
                        format!("cell {cell} is off the grid"),
                        grid_expect(scenario),
                    );
                }
            }
        }
    }
}

fn grid_expect(s: &Scenario) -> String {
    format!(
        "a cell [x, y] with 0 ≤ x < {} and 0 ≤ y < {}",
        s.grid.width, s.grid.height
    )
}

fn check_engager(c: &mut Checker, path: &KeyPath, e: &Engager) {
    c.positive(&path.key("range"), e.range);
    if e.magazine == 0 {
        c.err(&path.key("magazine"), "is 0", "magazine ≥ 1");
    }
    if e.salvo == 0 || e.salvo > e.magazine {
        c.err(
            &path.key("salvo"),
            format!("salvo {} with magazine {}", e.salvo, e.magazine),
            "1 ≤ salvo ≤ magazine",
        );
    }
    if !(e.pk.is_finite() && e.pk > 0.0 && e.pk <= 1.0) {
        c.err(
            &path.key("pk"),
            format!("pk {} is not a kill probability", e.pk),
            "0 < pk ≤ 1",
        );
    }
}

/// Checks a scenario: geometry, ids, engagers, routes, and that a corridor exists.
pub fn check_scenario(c: &mut Checker, s: &Scenario) {
    if s.grid.width < 1 || s.grid.height < 1 || s.grid.width > 1000 || s.grid.height > 1000 {
        c.err(
            &root().key("grid"),
            format!("{}×{} is not a usable grid", s.grid.width, s.grid.height),
            "1 ≤ width, height ≤ 1000",
        );
        return;
    }
    c.positive(&root().key("cell_km"), s.cell_km);
    let in_grid = |c: &mut Checker, path: KeyPath, cell: Cell| {
        if !s.grid.contains(cell) {
            c.err(
                &path,
                format!(
                    "cell {cell} is off the {}×{} grid",
                    s.grid.width, s.grid.height
                ),
                grid_expect(s),
            );
        }
    };
    in_grid(c, root().key("home").key("cell"), s.home.cell);
    in_grid(c, root().key("drone").key("relay"), s.drone.relay);
    c.positive(&root().key("drone").key("speed"), s.drone.speed);
    if s.aircraft.is_empty() {
        c.err(
            &root().key("aircraft"),
            "no aircraft",
            "at least one aircraft",
        );
    }
    for (i, a) in s.aircraft.iter().enumerate() {
        let p = root().key("aircraft").index(i);
        if a.fuel == 0 {
            c.err(&p.key("fuel"), "is 0", "fuel ≥ 1");
        }
        c.positive(&p.key("weapon_range"), a.weapon_range);
    }
    for (i, e) in s.enemy.iter().enumerate() {
        let p = root().key("enemy").index(i);
        in_grid(c, p.key("cell"), e.cell);
        if e.hp <= 0 {
            c.err(
                &p.key("hp"),
                format!("HP {} must be positive", e.hp),
                "hp ≥ 1",
            );
        }
        match (&e.engager, e.kind) {
            (Some(g), _) => check_engager(c, &p.key("engager"), g),
            (None, EnemyKind::SamSite) => c.err(
                &p,
                format!("SAM site `{}` has no engager", e.id),
                "engager: {range, magazine, salvo, pk}",
            ),
            (None, _) => {}
        }
    }
    if !s.enemy.iter().any(|e| e.objective) {
        c.err(
            &root().key("enemy"),
            "no enemy entity is the objective",
            "one entity with objective: true",
        );
    }
    for (i, n) in s.neutral.iter().enumerate() {
        in_grid(c, root().key("neutral").index(i).key("cell"), n.cell);
    }
    for (i, a) in s.enemy_aircraft.iter().enumerate() {
        let p = root().key("enemy_aircraft").index(i);
        in_grid(c, p.key("center"), a.center);
        if a.ring_radius < 0 {
            c.err(&p.key("ring_radius"), "is negative", "ring_radius ≥ 0");
        }
        c.positive(&p.key("speed"), a.speed);
        check_engager(c, &p.key("engager"), &a.engager);
    }
    // Unique ids across every entity.
    let mut ids: BTreeMap<&str, KeyPath> = BTreeMap::new();
    let mut all: Vec<(&str, KeyPath)> = vec![
        (s.home.id.as_str(), root().key("home").key("id")),
        (s.drone.id.as_str(), root().key("drone").key("id")),
    ];
    all.extend(
        s.aircraft
            .iter()
            .enumerate()
            .map(|(i, a)| (a.id.as_str(), root().key("aircraft").index(i).key("id"))),
    );
    all.extend(
        s.enemy
            .iter()
            .enumerate()
            .map(|(i, e)| (e.id.as_str(), root().key("enemy").index(i).key("id"))),
    );
    all.extend(
        s.neutral
            .iter()
            .enumerate()
            .map(|(i, e)| (e.id.as_str(), root().key("neutral").index(i).key("id"))),
    );
    all.extend(s.enemy_aircraft.iter().enumerate().map(|(i, e)| {
        (
            e.id.as_str(),
            root().key("enemy_aircraft").index(i).key("id"),
        )
    }));
    for (id, path) in all {
        if id.is_empty() {
            c.err(&path, "is empty", "a unique entity id");
        } else if let Some(first) = ids.get(id) {
            c.err(
                &path,
                format!("id `{id}` is already used at {first}"),
                "a unique entity id",
            );
        } else {
            ids.insert(id, path);
        }
    }
    // Ground entities never share a cell.
    let mut cells: BTreeMap<Cell, String> = BTreeMap::new();
    cells.insert(s.home.cell, s.home.id.clone());
    let ground = s
        .enemy
        .iter()
        .enumerate()
        .map(|(i, e)| (e.cell, &e.id, root().key("enemy").index(i).key("cell")))
        .chain(
            s.neutral
                .iter()
                .enumerate()
                .map(|(i, n)| (n.cell, &n.id, root().key("neutral").index(i).key("cell"))),
        );
    for (cell, id, path) in ground {
        if let Some(other) = cells.get(&cell) {
            c.err(
                &path,
                format!("`{id}` and `{other}` are both in cell {cell}"),
                "one ground entity per cell",
            );
        } else {
            cells.insert(cell, id.clone());
        }
    }
    for (i, e) in s.enemy.iter().enumerate() {
        if let Some(g) = &e.engager {
            let d = s.home.cell.dist(e.cell);
            if d <= g.range {
                c.err(
                    &root().key("enemy").index(i).key("engager").key("range"),
                    format!(
                        "HOME {} is within range {} of `{}` (distance {d:.2})",
                        s.home.cell, g.range, e.id
                    ),
                    "HOME outside every SAM's range",
                );
            }
        }
    }
    for (name, route) in &s.reference_routes {
        if let Err(msg) = check_route(route, s) {
            c.err(
                &root().key("reference_routes").key(name),
                msg,
                "moves N NE E SE S SW W NW, each optionally `*k`, staying on the grid",
            );
        }
    }
    if c.diags.is_empty() && !corridor_exists(s) {
        c.err(&root().key("enemy"), "no corridor: every route from HOME to the objective's weapon range crosses a SAM's range", "a layout where the objective can be reached outside nominal SAM ranges");
    }
}

/// Parses move notation (`NE*5 N NE`) into unit steps.
pub fn parse_route(route: &str) -> Result<Vec<(i64, i64)>, String> {
    let mut steps = Vec::new();
    for tok in route.split_whitespace() {
        let (dir, count) = match tok.split_once('*') {
            Some((d, k)) => (
                d,
                k.parse::<usize>()
                    .map_err(|_| format!("`{tok}`: `{k}` is not a count"))?,
            ),
            None => (tok, 1),
        };
        let step = match dir.to_ascii_uppercase().as_str() {
            "N" => (0, 1),
            "NE" => (1, 1),
            "E" => (1, 0),
            "SE" => (1, -1),
            "S" => (0, -1),
            "SW" => (-1, -1),
            "W" => (-1, 0),
            "NW" => (-1, 1),
            _ => return Err(format!("`{dir}` is not a direction")),
        };
        if count > 10_000 {
            return Err(format!("`{tok}`: count {count} is too large"));
        }
        steps.extend(std::iter::repeat_n(step, count));
    }
    Ok(steps)
}

fn check_route(route: &str, s: &Scenario) -> Result<(), String> {
    let steps = parse_route(route)?;
    let mut c = s.home.cell;
    for (i, (dx, dy)) in steps.iter().enumerate() {
        c = Cell {
            x: c.x + dx,
            y: c.y + dy,
        };
        if !s.grid.contains(c) {
            return Err(format!("move {} leaves the grid at {c}", i + 1));
        }
    }
    Ok(())
}

/// Whether an 8-neighbour route exists from HOME to a cell within an aircraft's weapon
/// range of an objective, avoiding every engager's nominal range.
fn corridor_exists(s: &Scenario) -> bool {
    let reach = s
        .aircraft
        .iter()
        .map(|a| a.weapon_range)
        .fold(0.0, f64::max);
    let threatened = |c: Cell| {
        s.enemy.iter().any(|e| {
            e.engager
                .as_ref()
                .is_some_and(|g| c.dist(e.cell) <= g.range)
        })
    };
    let goal = |c: Cell| {
        s.enemy
            .iter()
            .any(|e| e.objective && c.dist(e.cell) <= reach)
    };
    let mut seen = BTreeSet::new();
    let mut queue = VecDeque::from([s.home.cell]);
    seen.insert(s.home.cell);
    while let Some(c) = queue.pop_front() {
        if goal(c) {
            return true;
        }
        for dx in -1..=1 {
            for dy in -1..=1 {
                let n = Cell {
                    x: c.x + dx,
                    y: c.y + dy,
                };
                if s.grid.contains(n) && !threatened(n) && seen.insert(n) {
                    queue.push_back(n);
                }
            }
        }
    }
    false
}

/// Checks an MMO set: unique ids and variables, and the fields each kind needs.
/// Checks an MMO set of `plugin`'s domain: ids and variables unique, each MMO's keys
/// those of its kind (the military domain's numeric and boolean MMOs name the entities they
/// apply to; CartPole's own rules are `config::cartpole::check_mmo`'s).
pub fn check_mmos(c: &mut Checker, f: &MmoFile, plugin: Plugin) {
    if f.mmos.is_empty() {
        c.err(&root().key("mmos"), "no MMOs", "at least one MMO");
    }
    let mut ids = BTreeMap::new();
    let mut vars = BTreeMap::new();
    for (i, m) in f.mmos.iter().enumerate() {
        let p = root().key("mmos").index(i);
        if let Some(j) = ids.insert(m.id.clone(), i) {
            c.err(
                &p.key("id"),
                format!("MMO id `{}` is already used by mmos[{j}]", m.id),
                "unique MMO ids",
            );
        }
        if let Some(v) = &m.variable {
            if let Some(j) = vars.insert(v.clone(), i) {
                c.err(
                    &p.key("variable"),
                    format!("variable `{v}` is already manipulated by mmos[{j}]"),
                    "one MMO per model variable",
                );
            }
        }
        check_mmo(c, &p, m, plugin);
    }
}

fn check_mmo(c: &mut Checker, p: &KeyPath, m: &Mmo, plugin: Plugin) {
    let need = |c: &mut Checker, key: &str, present: bool, kind: &str| {
        if !present {
            c.err(
                &p.key(key),
                format!("a {kind} MMO needs `{key}`"),
                format!("`{key}` for kind {kind}"),
            );
        }
    };
    let forbid = |c: &mut Checker, key: &str, present: bool, kind: &str| {
        if present {
            c.err(
                &p.key(key),
                format!("`{key}` does not apply to a {kind} MMO"),
                format!("no `{key}` for kind {kind}"),
            );
        }
    };
    match m.kind {
        MmoKind::Numeric | MmoKind::Boolean => {
            let kind = if m.kind == MmoKind::Numeric {
                "numeric"
            } else {
                "boolean"
            };
            need(c, "variable", m.variable.is_some(), kind);
            if plugin == Plugin::Military {
                need(c, "applies_to", m.applies_to.is_some(), kind);
            }
            forbid(c, "zone", m.zone.is_some(), kind);
            forbid(c, "position_step", m.position_step.is_some(), kind);
            forbid(c, "radius_step", m.radius_step.is_some(), kind);
            if m.kind == MmoKind::Numeric {
                need(c, "delta", m.delta.is_some(), kind);
                need(c, "bounds", m.bounds.is_some(), kind);
                if let Some(d) = m.delta {
                    if !(d.is_finite() && d != 0.0) {
                        c.err(
                            &p.key("delta"),
                            format!("delta {d} changes nothing"),
                            "a non-zero finite step",
                        );
                    } else if m.integer && d.fract() != 0.0 {
                        c.err(
                            &p.key("delta"),
                            format!("delta {d} is not an integer step"),
                            "an integer delta for an integer variable",
                        );
                    }
                }
            } else {
                forbid(c, "delta", m.delta.is_some(), kind);
                forbid(c, "bounds", m.bounds.is_some(), kind);
            }
        }
        MmoKind::Zone => {
            need(c, "zone", m.zone.is_some(), "zone");
            need(c, "position_step", m.position_step.is_some(), "zone");
            need(c, "radius_step", m.radius_step.is_some(), "zone");
            need(c, "bounds", m.bounds.is_some(), "zone");
            forbid(c, "variable", m.variable.is_some(), "zone");
            forbid(c, "applies_to", m.applies_to.is_some(), "zone");
            forbid(c, "delta", m.delta.is_some(), "zone");
            if let Some(s) = m.position_step {
                if s < 1 {
                    c.err(
                        &p.key("position_step"),
                        format!("step {s}"),
                        "position_step ≥ 1",
                    );
                }
            }
            if let Some(r) = m.radius_step {
                c.positive(&p.key("radius_step"), r);
            }
        }
    }
    if let Some(b) = m.bounds {
        if !(b.min.is_finite() && b.max.is_finite() && b.min < b.max) {
            c.err(
                &p.key("bounds"),
                format!("[{}, {}] is empty", b.min, b.max),
                "min < max",
            );
        }
    }
}

/// Checks an observation mapping: each variable once, each with model symbols.
pub fn check_observation(c: &mut Checker, o: &ObservationMapping) {
    let mut seen = BTreeSet::new();
    for (i, e) in o.terminal.iter().enumerate() {
        let p = root().key("terminal").index(i);
        if !seen.insert(e.variable) {
            c.err(
                &p.key("variable"),
                format!("`{}` is mapped twice", e.variable.name()),
                "each observed variable once",
            );
        }
        if e.model.is_empty() {
            c.err(
                &p.key("model"),
                "no model symbols",
                "the PDDL functions or predicates that predict it",
            );
        }
    }
}

/// Checks a preset's numbers: finite and non-negative everywhere, probabilities in [0, 1],
/// and that the file is the preset it is used as.
pub fn check_preset(
    c: &mut Checker,
    value: &yaml_serde::Value,
    fidelity: Fidelity,
    slot: Option<Fidelity>,
) {
    if let Some(slot) = slot {
        if slot != fidelity {
            c.err(
                &root().key("fidelity"),
                format!(
                    "this is a {} preset, used as the {} one",
                    fidelity.name(),
                    slot.name()
                ),
                format!("fidelity: {}", slot.name()),
            );
        }
    }
    walk_numbers(c, value, &root());
}

fn walk_numbers(c: &mut Checker, v: &yaml_serde::Value, path: &KeyPath) {
    match v {
        yaml_serde::Value::Mapping(m) => {
            for (k, x) in m {
                if let Some(k) = k.as_str() {
                    walk_numbers(c, x, &path.key(k));
                }
            }
        }
        yaml_serde::Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            let name = match path.0.last() {
                Some(super::diag::Seg::Key(k)) => k.as_str(),
                _ => "",
            };
            if name.contains("probability")
                || name == "stay"
                || name == "displace"
                || name == "alpha"
                || name == "beta"
                || name == "vortex_factor"
            {
                c.probability(path, x);
            } else {
                c.non_negative(path, x);
            }
        }
        _ => {}
    }
}
