name: bad
seed: 1
trials: many
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
