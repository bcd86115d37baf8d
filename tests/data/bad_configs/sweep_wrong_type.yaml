name: bad
seed: 1
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
sweep:
  repair.budget: [50, 100, lots]
