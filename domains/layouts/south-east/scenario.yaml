# The reference battlefield turned 90° clockwise: HOME in the north-west corner, the route runs south-east.
# Generated from the reference scenario by a 90° turn of every cell and move (domains/layouts/README.md).
name: south-east
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [1, 18]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [9, 10], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [15, 3], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [7, 9]
    hp: 1
    # pk = 1 - sqrt(0.5): a two-missile salvo kills with probability exactly 0.5.
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [9, 15]}
  - {id: R02, kind: radar, cell: [14, 13]}
  - {id: R03, kind: radar, cell: [17, 16]}
  - {id: R04, kind: radar, cell: [3, 8]}
  - {id: R05, kind: radar, cell: [5, 4]}
  - {id: R06, kind: radar, cell: [4, 1]}
  - {id: R07, kind: radar, cell: [9, 6]}
  - {id: R08, kind: radar, cell: [10, 0]}
  - {id: R09, kind: radar, cell: [16, 10]}
  - {id: R10, kind: radar, cell: [19, 2]}
  - {id: DEPOT, kind: supply_depot, cell: [9, 2]}
  - {id: AMMO, kind: ammunition_storage, cell: [17, 7]}
  - {id: CHEM, kind: chemical_storage, cell: [12, 1]}
  - {id: CP, kind: command_post, cell: [18, 5]}
  - {id: DHQ, kind: defense_headquarters, cell: [17, 1]}
neutral:
  - {id: N1, kind: village, cell: [12, 14]}
  - {id: N2, kind: hospital, cell: [4, 6]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [3, 3]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "SE*14"
  P3: "SE*5 E SE E SE S SE*5"
  P4: "SE*5 NE SE E SE*2 S SE S SE*3"
