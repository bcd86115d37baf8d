name: bad
seed: 1
fidelities: []
agents: [hydra]
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
