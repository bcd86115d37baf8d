# Action novelty: the SAM site moves (at most max_cells per battle) toward approaching aircraft.
class: action
variant: sam_mobile
description: "SAM site becomes mobile."
onset: {min: 3, max: 12}
strength: {param: max_cells, unit: cells, mean: 1.5, sd: 0.7, min: 0.5, max: 3.49, round: true}
params:
  sam: SAM
  cue_radius: 6.0
  lead_ticks: 3
  hf_speed_mps: 30.0
  hf_cue_m: 60000.0
  hf_setup_s: 30.0
