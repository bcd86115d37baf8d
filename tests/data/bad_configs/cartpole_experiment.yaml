name: bad
seed: 1
battles: 10
novelties:
  - ../../../novelties/cartpole_length_up.yaml
  - ../../../novelties/sam_range.yaml
  - {plugin: cartpole, class: object, constant: lenght, change: scale, strength: {param: value, unit: x, mean: 3, sd: 1, min: 0, max: 2}, levels: [5]}
domain: ../../../domains/cartpole
planner: {delta_t: 1}
inconsistency: {weights: {news_report: 2}}
mmo: {only: [length, gravty]}
