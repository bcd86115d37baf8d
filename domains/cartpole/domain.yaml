# The CartPole domain folder: a pole balanced on a cart by pushes left or right (issue #19;
# docs/domains.md). Paths are relative to this folder.
name: cartpole
plugin: cartpole
pddl: domain.pddl            # push_left / push_right, the motion process, the fall events
mmo: mmo.yaml                # one numeric MMO per constant of the model
fidelity:
  medium: fidelity/medium.yaml   # gymnasium's CartPole-v1 (Euler, exact sensors)
  high: fidelity/high.yaml       # RK4, friction, sensor noise and quantisation, delay
control:
  horizon_steps: 20          # each plan looks 20 steps (0.4 s) ahead
  replan_every: 5            # and is followed for 5 steps before the next plan
  node_limit: 5000           # nodes per plan call (a count: runs are deterministic)
  assumed_delay_steps:       # the agent's model of its actuator, per preset
    medium: 0                # pushes act at once
    high: 1                  # a push acts one step later
prior:                       # the constants the agent plans with before any repair
  gravity: 9.8               # (gymnasium's CartPole-v1; no friction in the model)
  masscart: 1.0
  masspole: 0.1
  length: 0.5
  force_mag: 10.0
  friction: 0.0
