# Every novelty at the top of the strength range its file declares (issue #15: "every
# strength a novelty file may declare is accommodated, not only the common ones").
# experiments/paper.yaml's design, each strength drawn from a narrow band just under its
# maximum (rounded strengths: [2.5, 3.49] rounds to 3), with the oracle beside baseline and
# HYDRA to show what the domain allows at that strength. 8 trials; the test
# `top_strengths_are_accommodated` (tests/integration/agent_classes.rs) runs it and
# checks it.
extends: paper.yaml
name: top-strength
description: "Each novelty at the top of its declared strength range."
trials: 8
agents: [baseline, hydra, oracle]
novelties:
  - extends: ../novelties/no_fire_entity.yaml
    name: no_fire_entity
    strength: {param: count, unit: entities, mean: 3.2, sd: 0.01, min: 2.5, max: 3.49, round: true}
  - extends: ../novelties/sam_range.yaml
    name: sam_range
    strength: {param: delta_range, unit: cells, mean: 3.0, sd: 0.01, min: 2.5, max: 3.0, round: true}
  - extends: ../novelties/sam_mobile.yaml
    name: sam_mobile
    strength: {param: max_cells, unit: cells, mean: 3.2, sd: 0.01, min: 2.5, max: 3.49, round: true}
  - extends: ../novelties/target_hardening.yaml
    name: target_hardening
    strength: {param: delta_hp, unit: hp, mean: 3.2, sd: 0.01, min: 2.5, max: 3.49, round: true}
  - extends: ../novelties/no_fire_zone.yaml
    name: no_fire_zone
    strength: {param: radius, unit: cells, mean: 1.9, sd: 0.01, min: 1.88, max: 1.9}
  - extends: ../novelties/comm_shrink.yaml
    name: comm_shrink
    strength: {param: delta_radius, unit: cells, mean: 6.0, sd: 0.01, min: 5.95, max: 6.0}
  - extends: ../novelties/weather_zone.yaml
    name: weather_zone
    strength: {param: radius, unit: cells, mean: 2.0, sd: 0.01, min: 1.98, max: 2.0}
  - extends: ../novelties/drone_swarm.yaml
    name: drone_swarm
    strength: {param: p_intercept, unit: per tick, mean: 0.35, sd: 0.01, min: 0.34, max: 0.35}
  - extends: ../novelties/patrol_shift.yaml
    name: patrol_shift
    strength: {param: shift, unit: cells, mean: 9.0, sd: 0.01, min: 8.95, max: 9.0}
  - extends: ../novelties/advanced_fighter.yaml
    name: advanced_fighter
    strength: {param: detect_radius, unit: cells, mean: 5.5, sd: 0.01, min: 5.45, max: 5.5}
output:
  dir: results/top-strength
