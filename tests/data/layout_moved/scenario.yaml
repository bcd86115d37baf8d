# The reference scenario mirrored across the diagonal, with the target moved (the SAM sits
# 2.24 cells off the straight route, as on the reference, so SAM range +1 bites):
# a layout nothing in the code was tuned on.
# The reference scenario of ../shared/SIMULATION.md §2. Cells are [x, y], x east, y north,
# 0-based; ranges are Euclidean between cell centres, in cells. HF: 1 cell = cell_km km.
name: moved
grid: {width: 20, height: 20}
cell_km: 10.0
home: {id: HOME, cell: [1, 1]}
aircraft:
  - {id: A1, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
  - {id: A2, kind: f35, missiles: 2, fuel: 40, weapon_range: 2.0}
drone: {id: UAV, kind: surveillance_drone, relay: [9, 9], speed: 1.0, immune: true}
enemy:
  - {id: TGT, kind: target_radar_station, cell: [14, 15], hp: 1, objective: true}
  - id: SAM
    kind: sam_site
    cell: [7, 10]
    hp: 1
    # pk = 1 - sqrt(0.5): a two-missile salvo kills with probability exactly 0.5.
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
  - {id: R01, kind: radar, cell: [9, 4]}
  - {id: R02, kind: radar, cell: [14, 6]}
  - {id: R03, kind: radar, cell: [17, 3]}
  - {id: R04, kind: radar, cell: [3, 11]}
  - {id: R05, kind: radar, cell: [5, 15]}
  - {id: R06, kind: radar, cell: [4, 18]}
  - {id: R07, kind: radar, cell: [9, 13]}
  - {id: R08, kind: radar, cell: [10, 19]}
  - {id: R09, kind: radar, cell: [16, 9]}
  - {id: R10, kind: radar, cell: [19, 17]}
  - {id: DEPOT, kind: supply_depot, cell: [9, 17]}
  - {id: AMMO, kind: ammunition_storage, cell: [17, 12]}
  - {id: CHEM, kind: chemical_storage, cell: [12, 18]}
  - {id: CP, kind: command_post, cell: [18, 14]}
  - {id: DHQ, kind: defense_headquarters, cell: [17, 18]}
neutral:
  - {id: N1, kind: village, cell: [12, 5]}
  - {id: N2, kind: hospital, cell: [4, 13]}
enemy_aircraft:
  - id: F1
    kind: patrol_fighter
    center: [3, 16]
    ring_radius: 1
    speed: 1.0
    engager: {range: 2.0, magazine: 2, salvo: 2, pk: 0.2928932188134524}
reference_routes: {}
