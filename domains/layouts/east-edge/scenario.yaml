# The west-edge battlefield turned 180°: the route runs east and ends at weapon range (2.0 cells).
# Generated from the west-edge scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: east-edge
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [1, 10]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [9, 10], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [16, 10], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [8, 8]
    hp: 1
    engager: {range: 1.5, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [4, 5]}
  - {id: R02, kind: radar, cell: [12, 4]}
  - {id: R03, kind: radar, cell: [17, 2]}
  - {id: R04, kind: radar, cell: [6, 16]}
  - {id: R05, kind: radar, cell: [13, 15]}
  - {id: R06, kind: radar, cell: [18, 17]}
  - {id: R07, kind: radar, cell: [10, 13]}
  - {id: R08, kind: radar, cell: [2, 1]}
  - {id: R09, kind: radar, cell: [8, 2]}
  - {id: R10, kind: radar, cell: [1, 17]}
  - {id: DEPOT, kind: supply_depot, cell: [15, 5]}
  - {id: AMMO, kind: ammunition_storage, cell: [18, 14]}
  - {id: CHEM, kind: chemical_storage, cell: [5, 3]}
  - {id: CP, kind: command_post, cell: [13, 1]}
  - {id: DHQ, kind: defense_headquarters, cell: [17, 6]}
neutral:
  - {id: N1, kind: village, cell: [11, 6]}
  - {id: N2, kind: hospital, cell: [4, 14]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [11, 17]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "E*13"
