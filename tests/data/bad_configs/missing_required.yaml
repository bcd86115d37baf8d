name: bad
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
