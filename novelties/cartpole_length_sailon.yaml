# CartPole novelty (plugin cartpole): Pole length 0.5 m -> 2, 4 or 7 m (SAIL-ON phase 1; gymnasium's length is half the pole: x4, x8, x14).
plugin: cartpole
class: object
constant: length
change: scale
description: "Pole length 0.5 m -> 2, 4 or 7 m (SAIL-ON phase 1; gymnasium's length is half the pole: x4, x8, x14)."
onset: {min: 3, max: 12}
strength: {param: factor, unit: x, mean: 8.0, sd: 4.0, min: 4.0, max: 14.0}
levels: [4.0, 8.0, 14.0]
