# A domain folder with another battlefield; everything else is the military domain's.
name: military
pddl: ../../../domains/military/domain.pddl
scenario: scenario.yaml
mmo: ../../../domains/military/mmo.yaml
observation: ../../../domains/military/observation.yaml
fidelity:
  medium: ../../../domains/military/fidelity/medium.yaml
  high: ../../../domains/military/fidelity/high.yaml
