# CartPole novelty (plugin cartpole): Cart mass up x1.25..x2.
plugin: cartpole
class: object
constant: masscart
change: scale
description: "Cart mass up x1.25..x2."
onset: {min: 3, max: 12}
strength: {param: factor, unit: x, mean: 1.6, sd: 0.25, min: 1.25, max: 2.0}
