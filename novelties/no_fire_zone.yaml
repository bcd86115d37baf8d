# Relation novelty: no weapon release within radius cells of the target.
class: relation
variant: no_fire_zone
description: "A no-fire zone around the target."
onset: {min: 3, max: 12}
strength: {param: radius, unit: cells, mean: 1.4, sd: 0.3, min: 1.0, max: 1.9}
params: {target: TGT}
