# The detection / false-alarm trade-off (issue #18): experiments/paper.yaml's design in high
# fidelity, where sensor noise and weather make the inconsistency of an unchanged world
# non-zero, with the threshold T swept from 0.25 to 20. A low T flags noise (false
# positives, spurious repairs); a high T misses the weaker novelties (false negatives).
# Only HYDRA flies: the baseline never detects, so the threshold changes none of its runs.
# C takes values on the grid its weights make (1 per HP or protected entity, 10 per aircraft
# or movement fault), so thresholds between two attainable values (0.25 and 0.5; 5 and 10)
# flag the same battles and give the same rows.
# `hydra-exp expand experiments/ablation-threshold.yaml --count` is 7 × 10 × 24 = 1680 runs.
extends: paper.yaml
name: ablation-threshold
description: "HF detection and false alarms against the inconsistency threshold."
trials: 24
fidelities: [high]
agents: [hydra]
sweep:
  inconsistency.threshold: [0.25, 0.5, 1, 2, 5, 10, 20]
output:
  dir: results/ablation-threshold
