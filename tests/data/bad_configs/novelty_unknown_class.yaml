class: weather
variant: weather_zone
strength: {param: radius, unit: cells, mean: 1.0, sd: 0.4, min: 0.5, max: 2.0}
params: {route_index: {min: 2, max: 5}, lateral_offset: 0}
