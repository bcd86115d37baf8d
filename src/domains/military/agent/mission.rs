//! Missions: what the agent flies, derived from a timed PDDL+ plan.
//!
//! A [`Mission`] is each aircraft's own route (its planned moves up to its last release),
//! the releases in order, each flown once its shooter has reached the end of its route, then
//! every aircraft home. An aircraft the plan gives no release flies as the escort of the
//! first shooter, along its route (the doctrine of SIMULATION.md §2's reference plan: a
//! wingman at the fire cell can take over the releases, §3.2); the domain has no escort
//! action, so this is the one rule the plan does not decide. The relay cell is the model's
//! (see `Model::relay_for_strike`), commanded on the first tick. The same mission drives
//! the simulator (through the MF and HF route executors) and the model's expected
//! trajectory ([`Mission::timed_plan`]), so what the agent expects is exactly what it
//! commanded, tick for tick.
//!
//! Invariant: pure; knows the plan's action names of domains/military/domain.pddl (`move`,
//! `fire`, `land`) and nothing of the simulator's internals.

use crate::pddl::plan::PlanStep;
use crate::pddl::{Plan, Span};
use crate::world::Cell;

use super::model::{object, Model, DIRECTIONS};

/// A mission: each aircraft's route, releases at the routes' ends, then home.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mission {
    /// Per aircraft of the model (by index): the direction names (`n`, `ne`, …) it flies
    /// from HOME to where it releases (an escort: the first shooter's route). Empty for
    /// every aircraft when the mission strikes nothing.
    pub routes: Vec<Vec<String>>,
    /// Releases in order: (aircraft index in the model, entity id).
    pub shots: Vec<(usize, String)>,
    /// The relay cell commanded to the UAV on the first tick, if any.
    pub relay: Option<Cell>,
}

/// One step of a mission's timed plan and, for an outbound move, whose and which.
type Scheduled = (PlanStep, Option<(usize, usize)>);

impl Mission {
    /// No strike: every aircraft stays home (the plan when the mission is impossible).
    pub fn stay_home() -> Self {
        Mission {
            routes: Vec::new(),
            shots: Vec::new(),
            relay: None,
        }
    }

    /// Whether this mission strikes anything.
    pub fn strikes(&self) -> bool {
        !self.shots.is_empty()
    }

    /// The route of the first shooter (the escorts' route), empty when nothing is struck.
    pub fn lead_route(&self) -> &[String] {
        self.shots
            .first()
            .and_then(|(a, _)| self.routes.get(*a))
            .map_or(&[], Vec::as_slice)
    }

    /// Reads a timed plan on `m`: each shooter's moves before its last release form its
    /// route; every other aircraft escorts the first shooter; every release of the plan, in
    /// time order, is a shot; the relay is the model's.
    pub fn from_plan(plan: &Plan, m: &Model) -> Self {
        let names: Vec<String> = m.aircraft.iter().map(|a| object(&a.id)).collect();
        let index = |name: &str| names.iter().position(|n| n == name);
        let shots: Vec<(usize, String, f64)> = plan
            .steps
            .iter()
            .filter(|s| s.name == "fire" && s.args.len() == 2)
            .filter_map(|s| {
                let a = index(&s.args[0])?;
                let e = m.enemies.iter().find(|e| object(&e.id) == s.args[1])?;
                Some((a, e.id.clone(), s.time))
            })
            .collect();
        if shots.is_empty() {
            return Mission::stay_home();
        }
        let last_release = |a: usize| {
            shots
                .iter()
                .filter(|s| s.0 == a)
                .map(|s| s.2)
                .reduce(f64::max)
        };
        let own_route = |a: usize, until: f64| -> Vec<String> {
            plan.steps
                .iter()
                .filter(|s| {
                    s.name == "move" && s.args.len() == 2 && s.args[0] == names[a] && s.time < until
                })
                .map(|s| s.args[1].clone())
                .collect()
        };
        let lead = shots[0].0;
        let lead_route = last_release(lead).map_or_else(Vec::new, |t| own_route(lead, t));
        let routes = (0..names.len())
            .map(|a| match last_release(a) {
                Some(t) if a != lead => own_route(a, t),
                _ => lead_route.clone(),
            })
            .collect();
        Mission {
            routes,
            shots: shots.into_iter().map(|(a, e, _)| (a, e)).collect(),
            relay: Some(m.relay),
        }
    }

    /// The cells of the first shooter's route after HOME, in order, or `None` if a
    /// direction is unknown.
    pub fn route_cells(&self, m: &Model) -> Option<Vec<Cell>> {
        let mut c = m.home;
        self.lead_route()
            .iter()
            .map(|d| {
                let &(_, dx, dy) = DIRECTIONS.iter().find(|x| x.0 == d)?;
                c = Cell {
                    x: c.x + dx,
                    y: c.y + dy,
                };
                Some(c)
            })
            .collect()
    }

    /// The mission as a timed plan on the model, tick by tick as the MF executor flies it:
    /// from tick 0 each aircraft moves along its route; shot k is released on the first tick
    /// after shot k−1 at which its shooter has flown its whole route (the others hold);
    /// each aircraft then flies its route back, from the tick after the last release or
    /// the tick it arrives, whichever is later, and all land together.
    pub fn timed_plan(&self, m: &Model) -> Plan {
        self.timed_plan_returning(m, &self.routes)
    }

    /// The outbound moves each aircraft made when the plan [`timed_plan`](Self::timed_plan)
    /// was simulated with the steps `skipped` (their indices) left out, or `None` when no
    /// outbound move was skipped.
    pub fn flown_outbound(&self, m: &Model, skipped: &[usize]) -> Option<Vec<Vec<String>>> {
        if !self.strikes() || m.aircraft.is_empty() {
            return None;
        }
        let steps = self.schedule(m, &self.routes);
        let cut: Vec<(usize, usize)> = skipped
            .iter()
            .filter_map(|&i| steps.get(i).and_then(|s| s.1))
            .collect();
        if cut.is_empty() {
            return None;
        }
        Some(
            (0..m.aircraft.len())
                .map(|a| {
                    self.routes
                        .get(a)
                        .map_or(&[][..], Vec::as_slice)
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| !cut.contains(&(a, *k)))
                        .map(|(_, d)| d.clone())
                        .collect()
                })
                .collect(),
        )
    }

    /// As [`timed_plan`](Self::timed_plan), but each aircraft flies home by reversing the
    /// outbound moves it made (`flown[a]`), as the aircraft's autopilot steps back along
    /// its breadcrumb trail: an aircraft held short of its fire cell (a zone in the model)
    /// comes home from where it stopped.
    pub fn timed_plan_returning(&self, m: &Model, flown: &[Vec<String>]) -> Plan {
        Plan {
            steps: self
                .schedule(m, flown)
                .into_iter()
                .map(|(s, _)| s)
                .collect(),
            end_time: None,
        }
    }

    /// The timed plan (steps in time order, within a tick in aircraft order), each step
    /// with its (aircraft, route index) when it is an outbound move.
    fn schedule(&self, m: &Model, flown: &[Vec<String>]) -> Vec<Scheduled> {
        let step = |time: usize, name: &str, args: Vec<String>| PlanStep {
            time: time as f64,
            name: name.to_string(),
            args,
            duration: None,
            span: Span::synthetic(),
        };
        let names: Vec<String> = m.aircraft.iter().map(|a| object(&a.id)).collect();
        let mut steps: Vec<(usize, usize, Scheduled)> = Vec::new();
        if !self.strikes() {
            for (a, name) in names.iter().enumerate() {
                steps.push((0, a, (step(0, "land", vec![name.clone()]), None)));
            }
            return steps.into_iter().map(|s| s.2).collect();
        }
        let route = |a: usize| self.routes.get(a).map_or(&[][..], Vec::as_slice);
        for (a, name) in names.iter().enumerate() {
            for (t, d) in route(a).iter().enumerate() {
                let mv = step(t, "move", vec![name.clone(), d.clone()]);
                steps.push((t, a, (mv, Some((a, t)))));
            }
        }
        // Releases in order, each once its shooter is at the end of its route.
        let mut next = 0;
        for (a, e) in &self.shots {
            let Some(name) = names.get(*a) else { continue };
            let t = next.max(route(*a).len());
            steps.push((
                t,
                *a,
                (step(t, "fire", vec![name.clone(), object(e)]), None),
            ));
            next = t + 1;
        }
        let mut end = 0;
        for (a, name) in names.iter().enumerate() {
            let moves = flown.get(a).map_or(&[][..], Vec::as_slice);
            let back = next.max(route(a).len());
            for (k, d) in moves.iter().rev().enumerate() {
                let mv = step(back + k, "move", vec![name.clone(), opposite(d)]);
                steps.push((back + k, a, (mv, None)));
            }
            end = end.max(back + moves.len());
        }
        for (a, name) in names.iter().enumerate() {
            steps.push((end, a, (step(end, "land", vec![name.clone()]), None)));
        }
        // Stable: within a tick and aircraft, outbound before release before return.
        steps.sort_by_key(|s| (s.0, s.1));
        steps.into_iter().map(|s| s.2).collect()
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

    fn plane(id: &str) -> super::super::model::ModelAircraft {
        super::super::model::ModelAircraft {
            id: id.to_string(),
            cell: Cell { x: 1, y: 1 },
            fuel: 40.0,
            missiles: 2.0,
            weapon_range: 2.0,
        }
    }

    /// Two routes of different lengths: each release waits for its shooter and the one
    /// before it; both return from the tick after the last release, and land together.
    #[test]
    fn releases_wait_for_their_shooters() {
        let m = Model {
            grid_width: 20,
            grid_height: 20,
            home: Cell { x: 1, y: 1 },
            relay: Cell { x: 9, y: 9 },
            comm_radius: 14.0,
            relay_radius: 10.0,
            aircraft: vec![plane("A1"), plane("A2")],
            enemies: Vec::new(),
            zones: Vec::new(),
        };
        let mission = Mission {
            routes: vec![vec!["ne".into(); 3], vec!["n".into(); 5]],
            shots: vec![(0, "TGT".into()), (1, "TGT".into())],
            relay: None,
        };
        let plan = mission.timed_plan(&m);
        let at = |name: &str, who: &str| -> Vec<f64> {
            plan.steps
                .iter()
                .filter(|s| s.name == name && s.args[0] == who)
                .map(|s| s.time)
                .collect()
        };
        assert_eq!(at("fire", "a1"), [3.0]);
        assert_eq!(at("fire", "a2"), [5.0]);
        assert_eq!(at("move", "a1"), [0.0, 1.0, 2.0, 6.0, 7.0, 8.0]);
        assert_eq!(
            at("move", "a2"),
            [0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 7.0, 8.0, 9.0, 10.0]
        );
        assert_eq!(at("land", "a1"), [11.0]);
        assert_eq!(at("land", "a2"), [11.0]);
        assert!(plan.steps.windows(2).all(|w| w[0].time <= w[1].time));
        // A2's third outbound move left out: it comes home by its four flown moves.
        let third = plan
            .steps
            .iter()
            .position(|s| s.name == "move" && s.args[0] == "a2" && s.time == 2.0)
            .expect("a2 moves at 2");
        let flown = mission
            .flown_outbound(&m, &[third])
            .expect("a move was cut");
        assert_eq!(flown[0].len(), 3);
        assert_eq!(flown[1].len(), 4);
    }

    #[test]
    fn opposites() {
        assert_eq!(opposite("ne"), "sw");
        assert_eq!(opposite("n"), "s");
        assert_eq!(opposite("w"), "e");
    }
}
