# Object novelty: hidden protected entities on distinct empty cells next to the target.
# The agent sees only the post-battle news report (a count, no place).
class: object
variant: no_fire_entity
description: "A hidden no-fire entity near the target; a news report when it is destroyed."
onset: {min: 3, max: 12}
strength: {param: count, unit: entities, mean: 1.0, sd: 0.5, min: 0.5, max: 3.49, round: true}
params:
  target: TGT
  within_chebyshev: 1
  hidden: true
  hf_distance_m: {min: 50.0, max: 400.0}
