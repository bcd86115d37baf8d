# Sensitivity of reports/paper/ to the truncation of two novelty strengths (issue #16):
# experiments/paper.yaml's design with the environment and goal novelties drawn from
# SIMULATION.md §5's original bounds (weather radius from 0.5 cells, patrol shift from 6),
# which novelties/weather_zone.yaml and novelties/patrol_shift.yaml narrowed after the
# first reproduction had been seen. 32 trials (the main run has 96): scripts/reproduce.sh
# runs it and `hydra-exp report --sensitivity` puts it beside the main tables.
extends: paper.yaml
name: paper-sensitivity
description: "The environment and goal novelties with SIMULATION.md §5's original strength bounds."
trials: 32
novelties:
  - extends: ../novelties/weather_zone.yaml
    name: weather_zone
    strength: {param: radius, unit: cells, mean: 1.0, sd: 0.4, min: 0.5, max: 2.0}
  - extends: ../novelties/patrol_shift.yaml
    name: patrol_shift
    strength: {param: shift, unit: cells, mean: 7.0, sd: 0.8, min: 6.0, max: 9.0}
output:
  dir: results/paper-sensitivity
