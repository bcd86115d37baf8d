# Multi-byte text before the mistakes on their lines: columns and carets count characters.
name: "é café"
seed: 1
fidelities: [médium, hihg]
novelties: [../../../novelties/sam_range.yaml]
domain: ../../../domains/military
inconsistency: {ü: 1, gama: 0.9}
