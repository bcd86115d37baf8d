name: bad
seed: 1
fidelities: [medum, high]
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
