# CartPole, HYDRA's second domain (issue #19): SAIL-ON-style trials of 20 episodes in which
# one constant of the simulator changes from a random episode on, in both presets, for the
# baseline (never repairs), HYDRA and the oracle (plans with the true constants).
name: cartpole
description: "CartPole: single-constant novelties (x0.5..x2 and SAIL-ON pole lengths), both presets, baseline / hydra / oracle."
seed: 19
trials: 10
battles: 20                 # episodes per trial (200 steps each)
fidelities: [medium, high]
agents: [baseline, hydra, oracle]
novelties:
  - none
  - ../novelties/cartpole_gravity_up.yaml
  - ../novelties/cartpole_gravity_down.yaml
  - ../novelties/cartpole_length_up.yaml
  - ../novelties/cartpole_length_down.yaml
  - ../novelties/cartpole_length_sailon.yaml
  - ../novelties/cartpole_masspole_up.yaml
  - ../novelties/cartpole_masspole_down.yaml
  - ../novelties/cartpole_masscart_up.yaml
  - ../novelties/cartpole_masscart_down.yaml
  - ../novelties/cartpole_force_mag_up.yaml
  - ../novelties/cartpole_force_mag_down.yaml
  - ../novelties/cartpole_friction.yaml
domain: ../domains/cartpole
inconsistency:
  gamma: 0.9
  thresholds:               # the score's floor differs by orders of magnitude per preset
    medium: 0.001           # exact sensors: no-novelty C ~ 1e-6 (the model's sin/cos polynomials)
    high: 0.12              # sensor noise and RK4: no-novelty C 0.079, max 0.091; weak novelties go to the shift test (docs/domains.md, "Agents")
repair:
  budget: 3000              # candidate models per repair
output:
  dir: results/cartpole
