mmos:
  - {id: g, kind: numeric, variable: gravty, delta: 0.98, bounds: {min: 1, max: 20}}
  - {id: l, kind: numeric, variable: length, applies_to: aircraft, delta: 50, bounds: {min: 0.05, max: 7}}
  - {id: z, kind: zone, zone: environment, position_step: 1, radius_step: 1, bounds: {min: 1, max: 3}}
