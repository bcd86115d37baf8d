# The reference battlefield turned 180°: HOME in the north-east corner, the route runs south-west.
# Generated from the reference scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: south-west
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [18, 18]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [10, 10], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [3, 4], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [9, 12]
    hp: 1
    # pk = 1 - sqrt(0.5): a two-missile salvo kills with probability exactly 0.5.
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [15, 10]}
  - {id: R02, kind: radar, cell: [13, 5]}
  - {id: R03, kind: radar, cell: [16, 2]}
  - {id: R04, kind: radar, cell: [8, 16]}
  - {id: R05, kind: radar, cell: [4, 14]}
  - {id: R06, kind: radar, cell: [1, 15]}
  - {id: R07, kind: radar, cell: [6, 10]}
  - {id: R08, kind: radar, cell: [0, 9]}
  - {id: R09, kind: radar, cell: [10, 3]}
  - {id: R10, kind: radar, cell: [2, 0]}
  - {id: DEPOT, kind: supply_depot, cell: [2, 10]}
  - {id: AMMO, kind: ammunition_storage, cell: [7, 2]}
  - {id: CHEM, kind: chemical_storage, cell: [1, 7]}
  - {id: CP, kind: command_post, cell: [5, 1]}
  - {id: DHQ, kind: defense_headquarters, cell: [1, 2]}
neutral:
  - {id: N1, kind: village, cell: [14, 7]}
  - {id: N2, kind: hospital, cell: [6, 15]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [3, 16]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "SW*14"
  P3: "SW*5 S SW S SW W SW*5"
  P4: "SW*5 SE SW S SW*2 W SW W SW*3"
