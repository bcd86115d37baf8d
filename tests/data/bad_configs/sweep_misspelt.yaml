# A misspelt `sweep:` section: an unknown key, with the document-level keys among those
# expected and a did-you-mean.
extends: ../../../experiments/smoke.yaml
sweeep:
  trials: [1, 2]
