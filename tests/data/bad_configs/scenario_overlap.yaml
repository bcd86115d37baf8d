# The reference scenario of ../shared/SIMULATION.md §2. Cells are [x, y], x east, y north,
# 0-based; ranges are Euclidean between cell centres, in cells. HF: 1 cell = cell_km km.
name: reference
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [1, 1]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [9, 9], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [16, 15], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [10, 7]
    hp: 1
    # pk = 1 - sqrt(0.5): a two-missile salvo kills with probability exactly 0.5.
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [4, 9]}
  - {id: R02, kind: radar, cell: [6, 14]}
  - {id: R03, kind: radar, cell: [4, 9]}
  - {id: R04, kind: radar, cell: [11, 3]}
  - {id: R05, kind: radar, cell: [15, 5]}
  - {id: R06, kind: radar, cell: [18, 4]}
  - {id: R07, kind: radar, cell: [13, 9]}
  - {id: R08, kind: radar, cell: [19, 10]}
  - {id: R09, kind: radar, cell: [9, 16]}
  - {id: R10, kind: radar, cell: [17, 19]}
  - {id: DEPOT, kind: supply_depot, cell: [17, 9]}
  - {id: AMMO, kind: ammunition_storage, cell: [12, 17]}
  - {id: CHEM, kind: chemical_storage, cell: [18, 12]}
  - {id: CP, kind: command_post, cell: [14, 18]}
  - {id: DHQ, kind: defense_headquarters, cell: [18, 17]}
neutral:
  - {id: N1, kind: village, cell: [5, 12]}
  - {id: N2, kind: hospital, cell: [13, 4]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [16, 3]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes:
  P2: "NE*14"
  P3: "NE*5 N NE N NE E NE*5"
  P4: "NE*5 NW NE N NE*2 E NE E NE*3"
