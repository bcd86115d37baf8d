# Event novelty: a new advanced enemy fighter appears near the corridor and pursues
# aircraft inside detect_radius.
class: event
variant: advanced_fighter
description: "A new advanced enemy aircraft engages."
onset: {min: 3, max: 12}
strength: {param: detect_radius, unit: cells, mean: 4.3, sd: 0.5, min: 3.5, max: 5.5}
params:
  normal_offset: 4.24
  ring_radius: 1
  speed: 1.0
  range: 2.5
  magazine: 2
  salvo: 2
  pk: 0.2928932188134524
  hf_speed_mps: 300.0
  hf_detect_probability: 0.9
