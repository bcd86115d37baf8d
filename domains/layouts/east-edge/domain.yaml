# A battlefield layout the agent was never tuned on (issue #15): everything but the
# scenario is the military domain's. See domains/layouts/README.md.
name: military
pddl: ../../military/domain.pddl
scenario: scenario.yaml
mmo: ../../military/mmo.yaml
observation: ../../military/observation.yaml
fidelity:
  medium: ../../military/fidelity/medium.yaml
  high: ../../military/fidelity/high.yaml
