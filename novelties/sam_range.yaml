# Agent novelty: the SAM's engagement range grows by delta_range cells.
class: agent
variant: sam_range
description: "SAM range up."
onset: {min: 3, max: 12}
strength: {param: delta_range, unit: cells, mean: 1.0, sd: 0.5, min: 0.5, max: 3.0, round: true}
params: {sam: SAM}
