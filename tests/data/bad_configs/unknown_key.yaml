name: bad
seed: 1
trails: 3
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
