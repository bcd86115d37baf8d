# The paper's environment campaign on battlefields the agent was never tuned on (issue #15):
# experiments/paper.yaml's design with the weather novelty only, on the layout that
# `--set domain=domains/layouts/<name>` names (relative to the working directory) (domains/layouts/README.md; default: the
# reference, for comparison). tests/integration/layouts.rs runs every layout and checks them (docs/agent.md).
extends: paper.yaml
name: layouts
description: "Weather on unseen battlefield layouts, both fidelities."
trials: 24
novelties:
  - ../novelties/weather_zone.yaml
output:
  dir: results/layouts
