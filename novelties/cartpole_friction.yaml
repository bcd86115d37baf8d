# CartPole novelty (plugin cartpole): Cart friction set to 0.1..1.0 N s/m (the model's prior is 0).
plugin: cartpole
class: environment
constant: friction
change: set
description: "Cart friction set to 0.1..1.0 N s/m (the model's prior is 0)."
onset: {min: 3, max: 12}
strength: {param: value, unit: N s/m, mean: 0.4, sd: 0.2, min: 0.1, max: 1.0}
