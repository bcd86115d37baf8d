mmos:
  - {id: red_weapon_range, kind: numeric, variable: red_weapon_range, applies_to: enemy_engager, delta: 1.0, bounds: {min: 0.5, max: 8.0}}
  - {id: red_weapon_range, kind: numeric, variable: red_weapon_range, applies_to: enemy_engager, delta: 2.0, bounds: {min: 0.5, max: 8.0}}
  - {id: zone, kind: zone, zone: environment, position_step: 1, radius_step: 0.5, bounds: {min: 0.5, max: 3.0}}
