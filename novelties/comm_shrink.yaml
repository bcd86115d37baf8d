# Interaction novelty: the home and relay communication radii shrink by delta_radius cells.
class: interaction
variant: comm_shrink
description: "Communication radius down."
onset: {min: 3, max: 12}
strength: {param: delta_radius, unit: cells, mean: 3.0, sd: 1.0, min: 1.0, max: 6.0}
params: {home: true, relay: true}
