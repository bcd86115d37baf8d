name: bad
seed: 1
battles: 20
injection: {min: 3, max: 25}
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
