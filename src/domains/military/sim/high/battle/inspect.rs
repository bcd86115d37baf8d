//! Reading the HF battle's true state for [`crate::domains::military::sim::trace`]: the layout after reset
//! (novelty applied) and per-step snapshots, metres converted to map units (cells).
//! Read-only: nothing here touches the RNG streams or the battle state.

use crate::domains::military::sim::trace::{
    AircraftState, EntityInfo, EntityRole, EntityState, FighterInfo, FighterState, FlightStatus,
    Inspect, Layout, MapPoint, Snapshot, TraceZone, ZoneEffect, ZoneShape,
};
use crate::world::{Cell, Grid};

use super::{cell_of, HighSim, JetState, Phase, V2};

fn point(p: V2, cell_m: f64) -> MapPoint {
    [p.x / cell_m, p.y / cell_m]
}

impl Inspect for HighSim {
    fn layout(&self) -> Layout {
        let Some(b) = &self.battle else {
            return Layout {
                grid: Grid {
                    width: 0,
                    height: 0,
                },
                cell_m: None,
                dt_s: Some(self.preset.dt_s),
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
        let m = b.cell_m;
        let mut zones = Vec::new();
        if let Some((c, rc)) = b.vortex {
            zones.push(TraceZone {
                kind: ZoneEffect::Weather,
                shape: ZoneShape::Disc {
                    centre: point(c, m),
                    radius: rc / m,
                },
            });
        }
        if let Some((c, r, _)) = b.swarm {
            zones.push(TraceZone {
                kind: ZoneEffect::Swarm,
                shape: ZoneShape::Disc {
                    centre: point(c, m),
                    radius: r / m,
                },
            });
        }
        for &(c, r) in &b.no_fire {
            zones.push(TraceZone {
                kind: ZoneEffect::NoFire,
                shape: ZoneShape::Disc {
                    centre: point(c, m),
                    radius: r / m,
                },
            });
        }
        let sam = |i: usize| b.sams.iter().find(|s| s.entity == i);
        Layout {
            grid: b.grid,
            cell_m: Some(m),
            dt_s: Some(self.preset.dt_s),
            home: cell_of(b.home, m),
            relay: point(b.relay, m),
            home_radius: b.home_radius / m,
            relay_radius: b.relay_radius / m,
            aircraft: b.jets.iter().map(|j| j.id.clone()).collect(),
            weapon_range: b
                .jets
                .iter()
                .map(|_| self.preset.weapon.release_range_m / m)
                .collect(),
            entities: b
                .ground
                .iter()
                .enumerate()
                .map(|(i, g)| EntityInfo {
                    id: g.id.clone(),
                    role: EntityRole::from_survey(g.survey),
                    objective: b.target == Some(i),
                    engagement_range: sam(i).map(|s| s.range / m),
                    mobile: sam(i).is_some_and(|s| s.mobile.is_some()),
                })
                .collect(),
            fighters: b
                .fighters
                .iter()
                .map(|f| FighterInfo {
                    id: f.id.clone(),
                    centre: point(f.centre, m),
                    ring_radius: f.ring_r / m,
                    square_ring: false,
                    engagement_range: f.range / m,
                    detect_radius: f.detect.map(|(r, _)| r / m),
                })
                .collect(),
            zones,
        }
    }

    fn snapshot(&self) -> Snapshot {
        let Some(b) = &self.battle else {
            return Snapshot::default();
        };
        let m = b.cell_m;
        Snapshot {
            step: b.step,
            aircraft: b
                .jets
                .iter()
                .map(|j| {
                    let pos = match j.state {
                        JetState::Destroyed { pos, .. } => pos,
                        _ => j.pos,
                    };
                    AircraftState {
                        point: point(pos, m),
                        cell: cell_of(pos, m),
                        position_m: Some([pos.x, pos.y]),
                        status: match j.state {
                            JetState::Ground => FlightStatus::Ground,
                            JetState::Airborne if j.phase == Phase::Returning => {
                                FlightStatus::Returning
                            }
                            JetState::Airborne => FlightStatus::Airborne,
                            JetState::Landed => FlightStatus::Landed,
                            JetState::Destroyed { .. } => FlightStatus::Destroyed,
                            JetState::Diverted => FlightStatus::Diverted,
                        },
                        fuel: j.fuel.max(0.0),
                        missiles: j.missiles,
                        abort: j.abort,
                    }
                })
                .collect(),
            entities: b
                .ground
                .iter()
                .enumerate()
                .map(|(i, g)| EntityState {
                    point: point(g.pos, m),
                    alive: g.alive,
                    hp: g.hp.max(0),
                    magazine: b.sams.iter().find(|s| s.entity == i).map(|s| s.magazine),
                })
                .collect(),
            fighters: b
                .fighters
                .iter()
                .map(|f| FighterState {
                    point: point(f.pos, m),
                    magazine: f.magazine,
                })
                .collect(),
            uav: point(b.uav, m),
        }
    }
}
