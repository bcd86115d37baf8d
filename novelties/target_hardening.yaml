# Relation novelty: the target's HP grows by delta_hp.
class: relation
variant: target_hardening
description: "Target hardening: HP up."
onset: {min: 3, max: 12}
strength: {param: delta_hp, unit: hp, mean: 1.0, sd: 0.7, min: 0.5, max: 3.49, round: true}
params: {target: TGT}
