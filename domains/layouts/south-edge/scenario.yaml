# The west-edge battlefield turned 90° anticlockwise: the route runs south and ends at weapon range (2.0 cells).
# Generated from the west-edge scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: south-edge
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [10, 18]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [10, 10], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [10, 3], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [8, 11]
    hp: 1
    engager: {range: 1.5, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [5, 15]}
  - {id: R02, kind: radar, cell: [4, 7]}
  - {id: R03, kind: radar, cell: [2, 2]}
  - {id: R04, kind: radar, cell: [16, 13]}
  - {id: R05, kind: radar, cell: [15, 6]}
  - {id: R06, kind: radar, cell: [17, 1]}
  - {id: R07, kind: radar, cell: [13, 9]}
  - {id: R08, kind: radar, cell: [1, 17]}
  - {id: R09, kind: radar, cell: [2, 11]}
  - {id: R10, kind: radar, cell: [17, 18]}
  - {id: DEPOT, kind: supply_depot, cell: [5, 4]}
  - {id: AMMO, kind: ammunition_storage, cell: [14, 1]}
  - {id: CHEM, kind: chemical_storage, cell: [3, 14]}
  - {id: CP, kind: command_post, cell: [1, 6]}
  - {id: DHQ, kind: defense_headquarters, cell: [6, 2]}
neutral:
  - {id: N1, kind: village, cell: [6, 8]}
  - {id: N2, kind: hospital, cell: [14, 15]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [17, 8]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "S*13"
