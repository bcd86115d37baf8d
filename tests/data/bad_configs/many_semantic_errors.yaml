# Well-formed, but four values out of range: all four must be reported.
name: bad
seed: 1
trials: 0
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
inconsistency: {gamma: 1.5, threshold: -1}
planner: {delta_t: -0.5}
