# P2 with the UAV relay moved to (10,10) on the first tick (MF only: the HF preset flies
# the UAV to the scenario relay). The relay must stay within R_h = 14 of HOME (here
# 12.7) to be linked itself; it brings the fire cell (15,15) to 7.1 of the relay
# (8.5 from the scenario's (9,9)).
name: relay
description: "P2 with the relay moved nearer the fire cell."
moves: "NE*14"
target: TGT
shooter: A1
shots: 1
relay: [10, 10]
