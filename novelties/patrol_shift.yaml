# Goal novelty: the enemy patrol fighter's ring moves by shift cells toward the corridor.
# Strength: SIMULATION.md §5's N(7.0, 0.8) truncated to [7, 9] instead of [6, 9]. On the
# reference layout a ring moved less than about 6.9 cells never reaches the route HYDRA
# flies: 21 of 48 campaigns with the wider range showed no observable change at all (the
# baseline's every post-novelty battle identical to a novelty-free one), so no agent could
# detect them. The paper's goal novelty costs an aircraft in half its post-novelty
# battles; this range keeps that (baseline: one loss in ≈ 50 %). docs/results.md.
class: goal
variant: patrol_shift
description: "The enemy aircraft patrol area moves across the route."
onset: {min: 3, max: 12}
strength: {param: shift, unit: cells, mean: 7.0, sd: 0.8, min: 7.0, max: 9.0}
params: {fighter: F1}
