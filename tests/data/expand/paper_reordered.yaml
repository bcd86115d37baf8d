# experiments/paper.yaml with its keys reordered, defaults written out and paths spelt
# differently: it must expand to exactly the same run ids.
domain: ../../../experiments/../domains/military
agents: [baseline, hydra]
fidelities: [medium, high]
seed: 20240601
battles: 20
trials: 96
name: paper-reordered
output: {dir: results/other}
mmo: {}
novelties:
  - ../../../novelties/no_fire_entity.yaml
  - ../../../novelties/sam_range.yaml
  - ../../../novelties/sam_mobile.yaml
  - ../../../novelties/target_hardening.yaml
  - ../../../novelties/no_fire_zone.yaml
  - ../../../novelties/comm_shrink.yaml
  - ../../../novelties/weather_zone.yaml
  - ../../../novelties/drone_swarm.yaml
  - ../../../novelties/patrol_shift.yaml
  - ../../../novelties/advanced_fighter.yaml
repair: {max_depth: 3, budget: 200}
planner:
  max_nodes: 200000
  heuristic: domain
  search: gbfs
  delta_t: 1
  weight: 2.0
  timeout_s: 60
  max_memory_mb: 2048
inconsistency:
  weights: {neutral_status: 1, news_report: 1, enemy_status: 1, aircraft_location: 10, aircraft_status: 10}
  threshold: 0.5
  gamma: 0.9
  variant: terminal
  movement:
    high: {margin: 0.1, min: 0.2}
    medium: {min: 1.0, margin: 0.5}
report: {plots: true, paper_values: true}
