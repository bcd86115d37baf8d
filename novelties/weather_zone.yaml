# Environment novelty: a weather zone of the given radius on a corridor cell.
# Strength: SIMULATION.md §5's N(1.0, 0.4) truncated to [1, 2] instead of [0.5, 2]. A
# radius under one cell is the corridor cell alone, which the route HYDRA flies need not
# cross: 23 of 48 campaigns with the wider range showed no observable change (the
# baseline's every post-novelty battle identical to a novelty-free one), so no agent could
# detect them. The paper's weather defeats the baseline's strike; from radius 1 (five
# cells) on ours does too (baseline target ≈ 30 %). docs/results.md.
class: environment
variant: weather_zone
description: "A weather zone across the route."
onset: {min: 3, max: 12}
strength: {param: radius, unit: cells, mean: 1.0, sd: 0.4, min: 1.0, max: 2.0}
params:
  route_index: {min: 2, max: 5}
  lateral_offset: 0
