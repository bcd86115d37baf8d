# CartPole novelty (plugin cartpole): Push force down x0.5..x0.8.
plugin: cartpole
class: action
constant: force_mag
change: scale
description: "Push force down x0.5..x0.8."
onset: {min: 3, max: 12}
strength: {param: factor, unit: x, mean: 0.65, sd: 0.1, min: 0.5, max: 0.8}
