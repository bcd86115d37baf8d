name: bad
seed: 1
novelties:
  - extends: ../../../novelties/sam_range.yaml
    name: sam_range_fixed
    strength: {param: delta_range, unit: cells, mean: 1.0, sd: 0.5, min: 0.5, max: 3.0, round: true, fixed: 2.0}
    params: {sam: SAM2}
domain: ../../../domains/military
