# How the observed terminal state maps to the model (SIMULATION.md §6). Each observed
# variable is compared with the model's prediction of it; its weight is set in the
# experiment file (inconsistency.weights).
terminal:
  - variable: aircraft_status
    over: aircraft
    model: [destroyed]
    description: "Landed | Destroyed | Diverted per aircraft; a loss counts against `destroyed`."
  - variable: aircraft_location
    over: aircraft
    model: [x, y]
    description: "Final cell (wrecks included); the weak-fault check flags any Δxy above τ_xy."
  - variable: enemy_status
    over: enemy
    model: [enemy_hp]
    description: "BDA Intact | Destroyed per surveyed entity, compared as remaining HP."
  - variable: news_report
    model: [protected_destroyed]
    description: "Count of protected entities destroyed, from the post-battle news report."
  - variable: neutral_status
    over: neutral
    model: [neutral_destroyed]
    description: "Status of each known neutral."
