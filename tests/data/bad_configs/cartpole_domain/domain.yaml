name: broken
plugin: cartpole
pddl: nowhere.pddl
mmo: mmo.yaml
fidelity: {medium: fidelity/medium.yaml, high: fidelity/high.yaml}
control: {horizon_steps: 4, replan_every: 8, node_limit: 0}
simulator: {command: [], timeout_ms: 0}
