# P3 (SIMULATION.md §2): the route that keeps 3.16 cells from the SAM, for SAM range 3
# (the repaired route of the agent novelty, sam_range +1). Fires from (14,15), d(TGT) 2.
name: p3
description: "P3: around a SAM of range 3, one release at TGT from distance 2."
moves: "NE*5 N NE N NE E NE*5"
target: TGT
shooter: A1
shots: 1
