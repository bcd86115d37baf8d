# SAM range +1 from battle 3 on, on the moved layout.
name: layout-moved
seed: 11
trials: 4
battles: 12
injection: {min: 3, max: 3}
fidelities: [medium]
agents: [baseline, hydra]
novelties:
  - extends: ../../../novelties/sam_range.yaml
    name: sam_range_plus_one
    strength: {param: delta_range, unit: cells, mean: 1.0, sd: 0.5, min: 0.5, max: 3.0, round: true, fixed: 1.0}
domain: .
