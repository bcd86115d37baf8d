# A battlefield of our own (issue #15): HOME in the east, the target due west, so the
# shortest route (W*13) runs along one row and its fire cell (5, 9) is exactly at weapon
# range (2.0 cells) from the target. The SAM (range 1.5) sits 2 cells off the route: clear at
# its range, engaging at range 2.5 (the agent novelty's +1) in both presets, as the reference's
# SAM is at 2.24 cells of range 2 (issue #18: at 3 cells off with range 2, +1 reached the route
# only in MF, the HF launch computer's 0.95 present-range gate kept it silent). The patrol is
# 7 cells south of the route. Cells are [x, y], x east, y north.
name: west-edge
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [18, 9]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [10, 9], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [3, 9], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [11, 11]
    hp: 1
    engager: {range: 1.5, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [15, 14]}
  - {id: R02, kind: radar, cell: [7, 15]}
  - {id: R03, kind: radar, cell: [2, 17]}
  - {id: R04, kind: radar, cell: [13, 3]}
  - {id: R05, kind: radar, cell: [6, 4]}
  - {id: R06, kind: radar, cell: [1, 2]}
  - {id: R07, kind: radar, cell: [9, 6]}
  - {id: R08, kind: radar, cell: [17, 18]}
  - {id: R09, kind: radar, cell: [11, 17]}
  - {id: R10, kind: radar, cell: [18, 2]}
  - {id: DEPOT, kind: supply_depot, cell: [4, 14]}
  - {id: AMMO, kind: ammunition_storage, cell: [1, 5]}
  - {id: CHEM, kind: chemical_storage, cell: [14, 16]}
  - {id: CP, kind: command_post, cell: [6, 18]}
  - {id: DHQ, kind: defense_headquarters, cell: [2, 13]}
neutral:
  - {id: N1, kind: village, cell: [8, 13]}
  - {id: N2, kind: hospital, cell: [15, 5]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [8, 2]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "W*13"
