# CartPole novelty (plugin cartpole): Cart mass down x0.5..x0.8.
plugin: cartpole
class: object
constant: masscart
change: scale
description: "Cart mass down x0.5..x0.8."
onset: {min: 3, max: 12}
strength: {param: factor, unit: x, mean: 0.65, sd: 0.1, min: 0.5, max: 0.8}
