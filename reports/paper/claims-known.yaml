# Claims of the paper (issue #8) that the full reproduction (96 trials) measures as not
# holding (contradicted or inconclusive), each with the reason; `hydra-exp claims --known`
# (run by scripts/reproduce.sh) fails if any other claim does not hold, or if one listed
# here starts to hold. Details: reports/paper/DIFFERENCES.md.
high.beats_baseline.environment: >-
  Contradicted on the letter of METRICS.md §2c's rule, not on the effect: HYDRA destroys the
  target within the rules of engagement in 84.1 % of post-novelty battles against the
  baseline's 0.3 % (paired difference +83.8 [+79.9, +86.7] points; the paper's +71), but it
  loses an aircraft in 4 of 1231 battles where the baseline loses none (all aircraft
  survived -0.3 [-0.7, -0.1] points), each on a route re-planned around a placed zone that
  passes the SAM, in a battle that ends in a bingo abort. The rule counts any paired
  difference wholly below 0 as worse, however small; METRICS.md sets no minimum effect
  size.
