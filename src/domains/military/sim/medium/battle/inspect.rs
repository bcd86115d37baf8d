//! Reading the MF battle's true state for [`crate::domains::military::sim::trace`]: the layout after reset
//! (novelty applied) and per-tick snapshots. Read-only: nothing here touches the RNG
//! streams or the battle state.

use crate::domains::military::sim::trace::{
    centre, AircraftState, EntityInfo, EntityRole, EntityState, FighterInfo, FighterState,
    FlightStatus, Inspect, Layout, Snapshot, TraceZone, ZoneEffect, ZoneShape,
};
use crate::world::Cell;

use super::{Battle, MediumSim, PlaneState};

fn flagged_cells(b: &Battle, flags: &[bool]) -> Vec<Cell> {
    let mut cells = Vec::new();
    for y in 0..b.grid.height {
        for x in 0..b.grid.width {
            let c = Cell { x, y };
            if b.idx(c).is_some_and(|i| flags[i]) {
                cells.push(c);
            }
        }
    }
    cells
}

impl Inspect for MediumSim {
    fn layout(&self) -> Layout {
        let Some(b) = &self.battle else {
            return Layout {
                grid: crate::world::Grid {
                    width: 0,
                    height: 0,
                },
                cell_m: None,
                dt_s: None,
                home: Cell { x: 0, y: 0 },
                relay: [0.0, 0.0],
                home_radius: 0.0,
                relay_radius: 0.0,
                aircraft: Vec::new(),
                weapon_range: Vec::new(),
                entities: Vec::new(),
                fighters: Vec::new(),
                zones: Vec::new(),
            };
        };
        let mut zones = Vec::new();
        let weather = flagged_cells(b, &b.zone);
        if !weather.is_empty() {
            zones.push(TraceZone {
                kind: ZoneEffect::Weather,
                shape: ZoneShape::Cells(weather),
            });
        }
        let swarm = flagged_cells(b, &b.swarm);
        if !swarm.is_empty() {
            zones.push(TraceZone {
                kind: ZoneEffect::Swarm,
                shape: ZoneShape::Cells(swarm),
            });
        }
        for &(c, r) in &b.no_fire {
            zones.push(TraceZone {
                kind: ZoneEffect::NoFire,
                shape: ZoneShape::Disc {
                    centre: centre(c),
                    radius: r,
                },
            });
        }
        Layout {
            grid: b.grid,
            cell_m: None,
            dt_s: None,
            home: b.home,
            relay: centre(b.relay),
            home_radius: b.home_radius,
            relay_radius: b.relay_radius,
            aircraft: b.planes.iter().map(|p| p.id.clone()).collect(),
            weapon_range: b.planes.iter().map(|p| p.weapon_range).collect(),
            entities: b
                .ground
                .iter()
                .enumerate()
                .map(|(i, g)| EntityInfo {
                    id: g.id.clone(),
                    role: EntityRole::from_survey(g.survey),
                    objective: b.target == Some(i),
                    engagement_range: g.engager.as_ref().map(|e| e.range),
                    mobile: g.mobility.is_some(),
                })
                .collect(),
            fighters: b
                .fighters
                .iter()
                .map(|f| {
                    // The ring's centre: the ring is a Chebyshev square around it.
                    let n = f.ring.len().max(1) as f64;
                    let cx = f.ring.iter().map(|c| c.x as f64).sum::<f64>() / n;
                    let cy = f.ring.iter().map(|c| c.y as f64).sum::<f64>() / n;
                    let r = f.ring.first().map_or(0.0, |c| {
                        (c.x as f64 - cx).abs().max((c.y as f64 - cy).abs())
                    });
                    FighterInfo {
                        id: f.id.clone(),
                        centre: [cx + 0.5, cy + 0.5],
                        ring_radius: r,
                        square_ring: true,
                        engagement_range: f.engager.range,
                        detect_radius: f.detect_radius,
                    }
                })
                .collect(),
            zones,
        }
    }

    fn snapshot(&self) -> Snapshot {
        let Some(b) = &self.battle else {
            return Snapshot::default();
        };
        Snapshot {
            step: u64::from(b.tick),
            aircraft: b
                .planes
                .iter()
                .map(|p| {
                    let cell = match p.state {
                        PlaneState::Destroyed { cell, .. } => cell,
                        _ => p.cell,
                    };
                    AircraftState {
                        point: centre(cell),
                        cell,
                        position_m: None,
                        status: match p.state {
                            PlaneState::Airborne if p.rtb => FlightStatus::Returning,
                            PlaneState::Airborne => FlightStatus::Airborne,
                            PlaneState::Landed => FlightStatus::Landed,
                            PlaneState::Destroyed { .. } => FlightStatus::Destroyed,
                            PlaneState::Diverted => FlightStatus::Diverted,
                        },
                        fuel: f64::from(p.fuel),
                        missiles: p.missiles,
                        abort: p.abort,
                    }
                })
                .collect(),
            entities: b
                .ground
                .iter()
                .map(|g| EntityState {
                    point: centre(g.cell),
                    alive: g.alive,
                    hp: g.hp.max(0),
                    magazine: g.engager.as_ref().map(|_| g.magazine),
                })
                .collect(),
            fighters: b
                .fighters
                .iter()
                .map(|f| FighterState {
                    point: centre(f.cell),
                    magazine: f.magazine,
                })
                .collect(),
            uav: centre(b.uav),
        }
    }
}
