# The nominal strike P2 (SIMULATION.md §2): both aircraft fly NE*14 in formation from
# HOME to the fire cell (15,15), A1 releases once at TGT, then both return home.
# Schema: docs/simulation.md, "Route files". Fly it with
#   hydra-exp sim domains/military --route domains/military/routes/nominal.yaml
name: nominal
description: "P2: the shortest SAM-free route, one release at TGT."
moves: "NE*14"        # move notation from HOME: N NE E SE S SW W NW, optionally DIR*count
target: TGT           # the entity the shots aim at
shooter: A1           # designated shooter (default: the first aircraft)
shots: 1              # releases at the fire cell (default 1)
