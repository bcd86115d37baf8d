# The reference battlefield turned 90° anticlockwise: HOME in the south-east corner, the route runs north-west.
# Generated from the reference scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: north-west
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [18, 1]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [10, 9], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [4, 16], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [12, 10]
    hp: 1
    # pk = 1 - sqrt(0.5): a two-missile salvo kills with probability exactly 0.5.
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [10, 4]}
  - {id: R02, kind: radar, cell: [5, 6]}
  - {id: R03, kind: radar, cell: [2, 3]}
  - {id: R04, kind: radar, cell: [16, 11]}
  - {id: R05, kind: radar, cell: [14, 15]}
  - {id: R06, kind: radar, cell: [15, 18]}
  - {id: R07, kind: radar, cell: [10, 13]}
  - {id: R08, kind: radar, cell: [9, 19]}
  - {id: R09, kind: radar, cell: [3, 9]}
  - {id: R10, kind: radar, cell: [0, 17]}
  - {id: DEPOT, kind: supply_depot, cell: [10, 17]}
  - {id: AMMO, kind: ammunition_storage, cell: [2, 12]}
  - {id: CHEM, kind: chemical_storage, cell: [7, 18]}
  - {id: CP, kind: command_post, cell: [1, 14]}
  - {id: DHQ, kind: defense_headquarters, cell: [2, 18]}
neutral:
  - {id: N1, kind: village, cell: [7, 5]}
  - {id: N2, kind: hospital, cell: [15, 13]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [16, 16]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "NW*14"
  P3: "NW*5 W NW W NW N NW*5"
  P4: "NW*5 SW NW W NW*2 N NW N NW*3"
