name: bad
seed: 1
novelties:
  - ../../../novelties/sam_range.yaml
  - ../../../novelties/does_not_exist.yaml
domain: ../../../domains/military
