name: bad
seed: 1
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
sweep:
  output.dir: [a, b]
  inconsistency.threshold: {from: 2, to: 1, step: 0.5}
  repair.budget: [50, 50]
  strength: [0.5, 9]
  scenario: [../../../domains/layouts/west-edge/scenario.yaml, ../../../domains/layouts/nowhere/scenario.yaml]
