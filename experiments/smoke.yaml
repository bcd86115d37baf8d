# A tiny campaign for a first run and for CI: medium fidelity, two novelty classes.
name: smoke
description: "Smoke test: 2 trials, medium fidelity, agent and relation novelties."
seed: 7
trials: 2
battles: 20
fidelities: [medium]
agents: [baseline, hydra]
novelties:
  - ../novelties/sam_range.yaml
  - ../novelties/target_hardening.yaml
domain: ../domains/military
output:
  dir: results/smoke
