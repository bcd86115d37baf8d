name: bad
seed: 1
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
sweep:
  inconsistency.threshold: [0.5, 1]
  planner.serch: [gbfs, astar]
