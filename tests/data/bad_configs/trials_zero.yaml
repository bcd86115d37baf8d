name: bad
seed: 1
trials: 0
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
