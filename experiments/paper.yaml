# The paper's campaign (PAPER.tex, "Experiments"): 20 battles per campaign, one novelty
# injected at a random battle t_N ~ U{3..12}, both fidelity presets, all eight novelty
# classes (ten variants), baseline vs HYDRA. 96 trials: every 95 % Wilson interval of a cell
# is at most ±10 points (the widest, a campaign-level rate at 50 %, is ±9.6 with n = 96);
# 3 840 runs, about 16 minutes on 2 cores. scripts/reproduce.sh regenerates reports/paper/.
name: paper
description: "Reproduction of the paper's Tables 1-3, plus the classes it never tested."
seed: 20240601
trials: 96
battles: 20
fidelities: [medium, high]
agents: [baseline, hydra]
novelties:
  - ../novelties/no_fire_entity.yaml
  - ../novelties/sam_range.yaml
  - ../novelties/sam_mobile.yaml
  - ../novelties/target_hardening.yaml
  - ../novelties/no_fire_zone.yaml
  - ../novelties/comm_shrink.yaml
  - ../novelties/weather_zone.yaml
  - ../novelties/drone_swarm.yaml
  - ../novelties/patrol_shift.yaml
  - ../novelties/advanced_fighter.yaml
domain: ../domains/military
inconsistency:
  variant: terminal
  gamma: 0.9
  threshold: 0.5
  weights:
    aircraft_status: 10
    aircraft_location: 10
    enemy_status: 1
    news_report: 1
    neutral_status: 1
planner:
  delta_t: 1.0
  search: gbfs
  heuristic: domain
  max_nodes: 200000
repair:
  budget: 200
  max_depth: 3
output:
  dir: results/paper
