# The paper's design on battlefields the agent was never tuned on (issues #15, #18): the
# reference and every layout of domains/layouts/ as one sweep axis over the scenario file
# (domains/layouts/README.md says how each was built), both fidelities, baseline and
# HYDRA, with the weather novelty (the environment class, drawn as in the paper) and the
# agent novelty at SAM range +1 (so its right repair is `red_weapon_range SAM +1`).
# tests/integration/layouts.rs runs it and checks every layout (docs/agent.md).
extends: paper.yaml
name: layouts
description: "Weather and SAM range +1 on unseen battlefield layouts, both fidelities."
trials: 24
novelties:
  - ../novelties/weather_zone.yaml
  - extends: ../novelties/sam_range.yaml
    name: sam_range_plus_1
    strength: {param: delta_range, unit: cells, mean: 1.0, sd: 0.5, min: 0.5, max: 3.0, round: true, fixed: 1.0}
sweep:
  scenario:
    - ../domains/military/scenario.yaml
    - ../domains/layouts/north-west/scenario.yaml
    - ../domains/layouts/south-west/scenario.yaml
    - ../domains/layouts/south-east/scenario.yaml
    - ../domains/layouts/west-edge/scenario.yaml
    - ../domains/layouts/south-edge/scenario.yaml
    - ../domains/layouts/east-edge/scenario.yaml
    - ../domains/layouts/north-edge/scenario.yaml
output:
  dir: results/layouts
