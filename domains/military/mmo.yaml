# Model manipulation operators (paper, "Meta Model Repair"; Table 1's repairs). Numeric and
# boolean MMOs are instantiated per entity of `applies_to`; zone MMOs move a zone by
# `position_step` cells along a row or column, or change its radius by `radius_step`.
mmos:
  - id: red_weapon_range
    kind: numeric
    description: "Each enemy missile range (SAM sites), in cells."
    variable: red_weapon_range
    applies_to: enemy_engager
    delta: 1.0
    bounds: {min: 0.5, max: 8.0}
  - id: enemy_hp
    kind: numeric
    description: "Each enemy's HP."
    variable: enemy_hp
    applies_to: objective
    delta: 1
    integer: true
    bounds: {min: 1, max: 6}
  - id: no_fire_entity
    kind: boolean
    description: "A no-fire entity within collateral distance of target X."
    variable: no_fire_near
    applies_to: objective
  - id: environment_zone
    kind: zone
    description: "Position and area of an environment (weather) zone."
    zone: environment
    position_step: 1
    radius_step: 0.5
    bounds: {min: 0.5, max: 3.0}
  - id: no_fly_zone
    kind: zone
    description: "Area of a no-fly (or no-fire) zone."
    zone: no_fly
    position_step: 1
    radius_step: 0.5
    bounds: {min: 0.5, max: 3.0}
  - id: comm_radius
    kind: numeric
    description: "Beyond the paper: the communication radius of HOME and the relay, in cells."
    variable: comm_radius
    applies_to: home
    delta: -1.0
    bounds: {min: 2.0, max: 20.0}
