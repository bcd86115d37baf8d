# Environment novelty: a drone swarm (plus-shaped cells) on a corridor cell; each aircraft
# in a swarm cell dies with p_intercept per tick, unwarned.
class: environment
variant: drone_swarm
description: "A drone swarm across the route."
onset: {min: 3, max: 12}
strength: {param: p_intercept, unit: per tick, mean: 0.20, sd: 0.06, min: 0.10, max: 0.35}
params:
  route_index: {min: 3, max: 6}
  lateral_offset: 0
