//! Missions: what the agent flies, derived from a timed PDDL+ plan.
//!
//! A [`Mission`] is the formation route of the first shooter up to its release, the
//! releases in order, then every aircraft home (SIMULATION.md §2's reference plan has this
//! shape: `NE*14`, A1 fires, both return). The same mission drives the simulator (through
//! the MF route executor) and the model's expected trajectory ([`Mission::timed_plan`]), so
//! what the agent expects is exactly what it commanded, tick for tick.
//!
//! Invariant: pure; knows the plan's action names of domains/military/domain.pddl (`move`,
//! `fire`, `land`) and nothing of the simulator's internals.

use crate::pddl::plan::PlanStep;
use crate::pddl::{Plan, Span};

use super::model::{object, Model, DIRECTIONS};

/// A mission: formation moves, releases at the end of the route, then home.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mission {
    /// Direction names (`n`, `ne`, …) from HOME to the fire cell, flown in formation.
    pub route: Vec<String>,
    /// Releases in order: (aircraft index in the model, entity id).
    pub shots: Vec<(usize, String)>,
}

impl Mission {
    /// No strike: every aircraft stays home (the plan when the mission is impossible).
    pub fn stay_home() -> Self {
        Mission {
            route: Vec::new(),
            shots: Vec::new(),
        }
    }

    /// Whether this mission strikes anything.
    pub fn strikes(&self) -> bool {
        !self.shots.is_empty()
    }

    /// Reads a timed plan: the first shooter's moves before its first release form the
    /// route; every release of the plan, in time order, is a shot.
    pub fn from_plan(plan: &Plan, m: &Model) -> Self {
        let index = |name: &str| m.aircraft.iter().position(|a| object(&a.id) == name);
        let fires: Vec<&PlanStep> = plan
            .steps
            .iter()
            .filter(|s| s.name == "fire" && s.args.len() == 2)
            .collect();
        let Some(first) = fires.first() else {
            return Mission::stay_home();
        };
        let shooter = first.args[0].clone();
        let route = plan
            .steps
            .iter()
            .filter(|s| {
                s.name == "move" && s.args.len() == 2 && s.args[0] == shooter && s.time < first.time
            })
            .map(|s| s.args[1].clone())
            .collect();
        let shots = fires
            .iter()
            .filter_map(|s| {
                let a = index(&s.args[0])?;
                let e = m.enemies.iter().find(|e| object(&e.id) == s.args[1])?;
                Some((a, e.id.clone()))
            })
            .collect();
        Mission { route, shots }
    }

    /// The cells of the route after HOME, in order, or `None` if a direction is unknown.
    pub fn route_cells(&self, m: &Model) -> Option<Vec<crate::config::domain::Cell>> {
        let mut c = m.home;
        self.route
            .iter()
            .map(|d| {
                let &(_, dx, dy) = DIRECTIONS.iter().find(|x| x.0 == d)?;
                c = crate::config::domain::Cell {
                    x: c.x + dx,
                    y: c.y + dy,
                };
                Some(c)
            })
            .collect()
    }

    /// The mission as a timed plan on the model, tick by tick as the MF executor flies it:
    /// ticks `0..n` every aircraft moves along the route; one release per tick after that
    /// (the others hold); then every aircraft flies the route back and lands.
    pub fn timed_plan(&self, m: &Model) -> Plan {
        let all = vec![self.route.clone(); m.aircraft.len()];
        self.timed_plan_returning(m, &all)
    }

    /// The outbound moves each aircraft made when the plan [`timed_plan`](Self::timed_plan)
    /// was simulated with the steps `skipped` (their indices) left out, or `None` when no
    /// outbound move was skipped.
    pub fn flown_outbound(&self, m: &Model, skipped: &[usize]) -> Option<Vec<Vec<String>>> {
        let planes = m.aircraft.len();
        if !self.strikes() || planes == 0 {
            return None;
        }
        let outbound = self.route.len() * planes;
        let cut: Vec<usize> = skipped.iter().copied().filter(|i| *i < outbound).collect();
        if cut.is_empty() {
            return None;
        }
        Some(
            (0..planes)
                .map(|a| {
                    self.route
                        .iter()
                        .enumerate()
                        .filter(|(t, _)| !cut.contains(&(t * planes + a)))
                        .map(|(_, d)| d.clone())
                        .collect()
                })
                .collect(),
        )
    }

    /// As [`timed_plan`](Self::timed_plan), but each aircraft flies home by reversing the
    /// outbound moves it made (`flown[a]`), as the aircraft's autopilot steps back along
    /// its breadcrumb trail: an aircraft held short of the fire cell (a zone in the model)
    /// comes home from where it stopped.
    pub fn timed_plan_returning(&self, m: &Model, flown: &[Vec<String>]) -> Plan {
        let mut steps = Vec::new();
        let step = |time: f64, name: &str, args: Vec<String>| PlanStep {
            time,
            name: name.to_string(),
            args,
            duration: None,
            span: Span::synthetic(),
        };
        let names: Vec<String> = m.aircraft.iter().map(|a| object(&a.id)).collect();
        let n = self.route.len();
        if !self.strikes() {
            for a in &names {
                steps.push(step(0.0, "land", vec![a.clone()]));
            }
            return Plan {
                steps,
                end_time: None,
            };
        }
        for (t, d) in self.route.iter().enumerate() {
            for a in &names {
                steps.push(step(t as f64, "move", vec![a.clone(), d.clone()]));
            }
        }
        let mut t = n;
        for (a, e) in &self.shots {
            if let Some(name) = names.get(*a) {
                steps.push(step(t as f64, "fire", vec![name.clone(), object(e)]));
            }
            t += 1;
        }
        let longest = flown.iter().map(Vec::len).max().unwrap_or(0);
        for k in 0..longest {
            for (a, name) in names.iter().enumerate() {
                let Some(moves) = flown.get(a) else { continue };
                if let Some(d) = moves.len().checked_sub(k + 1).and_then(|i| moves.get(i)) {
                    steps.push(step(
                        (t + k) as f64,
                        "move",
                        vec![name.clone(), opposite(d)],
                    ));
                }
            }
        }
        let t = t + longest;
        for a in &names {
            steps.push(step(t as f64, "land", vec![a.clone()]));
        }
        Plan {
            steps,
            end_time: None,
        }
    }
}

/// The direction name opposite to `d`.
fn opposite(d: &str) -> String {
    let Some(&(_, dx, dy)) = DIRECTIONS.iter().find(|x| x.0 == d) else {
        return d.to_string();
    };
    DIRECTIONS
        .iter()
        .find(|x| x.1 == -dx && x.2 == -dy)
        .map_or_else(|| d.to_string(), |x| x.0.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposites() {
        assert_eq!(opposite("ne"), "sw");
        assert_eq!(opposite("n"), "s");
        assert_eq!(opposite("w"), "e");
    }
}
