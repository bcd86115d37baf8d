# Environment novelty: a weather zone of the given radius on a corridor cell.
class: environment
variant: weather_zone
description: "A weather zone across the route."
onset: {min: 3, max: 12}
strength: {param: radius, unit: cells, mean: 1.0, sd: 0.4, min: 0.5, max: 2.0}
params:
  route_index: {min: 2, max: 5}
  lateral_offset: 0
