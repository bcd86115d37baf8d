extends: no_such_base.yaml
name: bad
seed: 1
