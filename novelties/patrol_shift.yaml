# Goal novelty: the enemy patrol fighter's ring moves by shift cells toward the corridor.
class: goal
variant: patrol_shift
description: "The enemy aircraft patrol area moves across the route."
onset: {min: 3, max: 12}
strength: {param: shift, unit: cells, mean: 7.0, sd: 0.8, min: 6.0, max: 9.0}
params: {fighter: F1}
