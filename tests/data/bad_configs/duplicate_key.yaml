name: bad
seed: 1
seed: 2
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
