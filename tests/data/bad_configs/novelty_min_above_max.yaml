class: relation
variant: target_hardening
strength: {param: delta_hp, unit: hp, mean: 1.0, sd: 0.7, min: 3.49, max: 0.5, round: true}
params: {target: TGT}
