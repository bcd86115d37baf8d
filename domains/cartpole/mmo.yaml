# Model manipulation operators of CartPole (paper, "Meta Model Repair"): each changes one
# constant of the agent's model (a PDDL function of domain.pddl, set by the problem file)
# by `delta` per application, within `bounds`. Steps are about a tenth of the prior
# value (length 0.05 on 0.5; gravity 0.98 on 9.8), so the SAIL-ON pole-length levels
# (x4 to x14) take 30-130 applications of one MMO and a x2 change of any other constant
# 10 or so. Friction's prior is 0 (gymnasium's cart has none), so its step is absolute.
mmos:
  - id: gravity
    kind: numeric
    description: "g, m/s^2."
    variable: gravity
    delta: 0.98
    bounds: {min: 0.98, max: 39.2}
  - id: masscart
    kind: numeric
    description: "Cart mass, kg."
    variable: masscart
    delta: 0.1
    bounds: {min: 0.1, max: 4.0}
  - id: masspole
    kind: numeric
    description: "Pole mass, kg."
    variable: masspole
    delta: 0.01
    bounds: {min: 0.01, max: 0.4}
  - id: length
    kind: numeric
    description: "Half the pole's length, m (gymnasium's `length`)."
    variable: length
    delta: 0.05
    bounds: {min: 0.05, max: 7.0}
  - id: force_mag
    kind: numeric
    description: "Magnitude of a push, N."
    variable: force_mag
    delta: 1.0
    bounds: {min: 1.0, max: 40.0}
  - id: friction
    kind: numeric
    description: "Viscous cart friction, N s/m."
    variable: friction
    delta: 0.05
    bounds: {min: 0.0, max: 2.0}
