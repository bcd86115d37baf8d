# The west-edge battlefield turned 90° clockwise: the route runs north and ends at weapon range (2.0 cells).
# Generated from the west-edge scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: north-edge
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [9, 1]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [9, 9], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [9, 16], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [11, 8]
    hp: 1
    engager: {range: 1.5, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [14, 4]}
  - {id: R02, kind: radar, cell: [15, 12]}
  - {id: R03, kind: radar, cell: [17, 17]}
  - {id: R04, kind: radar, cell: [3, 6]}
  - {id: R05, kind: radar, cell: [4, 13]}
  - {id: R06, kind: radar, cell: [2, 18]}
  - {id: R07, kind: radar, cell: [6, 10]}
  - {id: R08, kind: radar, cell: [18, 2]}
  - {id: R09, kind: radar, cell: [17, 8]}
  - {id: R10, kind: radar, cell: [2, 1]}
  - {id: DEPOT, kind: supply_depot, cell: [14, 15]}
  - {id: AMMO, kind: ammunition_storage, cell: [5, 18]}
  - {id: CHEM, kind: chemical_storage, cell: [16, 5]}
  - {id: CP, kind: command_post, cell: [18, 13]}
  - {id: DHQ, kind: defense_headquarters, cell: [13, 17]}
neutral:
  - {id: N1, kind: village, cell: [13, 11]}
  - {id: N2, kind: hospital, cell: [5, 4]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [2, 11]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "N*13"
