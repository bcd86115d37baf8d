# Three independent mistakes: all three must be reported.
name: bad
seed: 1
fidelities: [medium, hihg]
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
inconsistency:
  gama: 0.9
  threshold: -1
planner:
  serch: bfs
