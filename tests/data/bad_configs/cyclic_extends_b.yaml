extends: cyclic_extends_a.yaml
seed: 1
