# Claims of the paper (issue #8) that the reduced reproduction (10 trials) does not show
# holding, each with the reason; `hydra-exp claims --known` (run by scripts/reproduce.sh
# --reduced) fails if any other claim does not hold, or if one listed here starts to hold.
# Most are inconclusive for sample size alone; the full run (reports/paper/) shows all 32.
# Details: reports/paper/DIFFERENCES.md.
medium.detection.object: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.detection.agent: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.detection.relation: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.detection.environment: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.detection.goal: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.detection.event: >-
  Sample size, not a failure: 10 campaigns per column cannot show a rate of at least 90 %; 10 of 10 detected is a Wilson interval of [72-100], which straddles the bound (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.relation: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.environment: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.goal: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.event: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
high.beats_baseline.environment: >-
  Our high-fidelity weather follows SIMULATION.md's Rankine vortex, which guidance flies
  through: in these 10 campaigns HYDRA and the baseline have identical post-novelty
  outcomes (target within ROE 97.5 % each, all aircraft survived 100 %), so the paired
  difference is exactly 0 and HYDRA cannot be better (contradicted). The full run's +0.9
  points comes from 10 of 1147 battles. SIMULATION.md's storm-cell decision, which lets
  HF weather stop a strike as the paper's did, is not built yet.
