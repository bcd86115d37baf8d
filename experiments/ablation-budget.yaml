# What the repair budget buys (issue #18): experiments/paper.yaml's design, both
# fidelities, HYDRA only (the baseline never repairs, so the budget changes none of its
# runs), with repair.budget (candidate models the repair search may evaluate per
# detection) swept over 1, 3, 5, 20, 50 and the paper's 200. A budget too small to reach the
# right MMO leaves a detected novelty unrepaired, which shows in the post-novelty rates.
extends: paper.yaml
name: ablation-budget
description: "Post-novelty performance against the repair budget, both fidelities."
trials: 24
agents: [hydra]
sweep:
  repair.budget: [1, 3, 5, 20, 50, 200]
output:
  dir: results/ablation-budget
