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
medium.battles_to_repair.goal: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.event: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles to repair reaches past the paper's # Repairs (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
medium.repair.environment: >-
  Sample size: in 8 of the 10 detected campaigns the first repair changes only
  `environment_zone` (a zone placed by the repair search where telemetry showed the
  aircraft held or thrown off), a Wilson interval of [49-94] % that straddles the 50 % bound
  (inconclusive). In the other two the detection battle showed only a displaced aircraft
  (C = 10), which no candidate explained better, so no repair was accepted in it; the zone
  came a battle later. The full run (96 campaigns, reports/paper/) shows it.
medium.battles_to_repair.environment: >-
  Sample size: with 10 detected campaigns the bootstrap interval of the median battles from the detection to a consistent model is 2 [1-4], which reaches past Table 1's 3 (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
high.false_positive.agent: >-
  Sample size: 3 false alarms in 60 pre-novelty battles (5.0 %, campaign bootstrap [0.0-14.3]); the interval reaches 0, so "present" cannot be shown (inconclusive). The full run (96 campaigns, reports/paper/) shows it.
