name: broken
plugin: cartpole
pddl: nowhere.pddl
mmo: mmo.yaml
fidelity: {medium: fidelity/medium.yaml, high: fidelity/high.yaml}
control: {horizon_steps: 4, replan_every: 8, node_limit: 0}
prior: {gravity: 9.8, masscart: 0, masspole: 0.1, length: 0.5, force_mag: 10, friction: 0}
simulator: {command: [], timeout_ms: 0}
