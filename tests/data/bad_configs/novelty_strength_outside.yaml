class: agent
variant: sam_range
strength: {param: delta_range, unit: cells, mean: 1.0, sd: 0.5, min: 0.5, max: 3.0, round: true, fixed: 5.0}
params: {sam: SAM}
