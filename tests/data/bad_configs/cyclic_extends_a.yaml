extends: cyclic_extends_b.yaml
name: bad
