# Claims of the paper (issue #8) that the full reproduction (96 trials) measures as not
# holding (contradicted or inconclusive), each with the reason; `hydra-exp claims --known`
# (run by scripts/reproduce.sh) fails if any other claim does not hold, or if one listed
# here starts to hold. Details: reports/paper/DIFFERENCES.md. With METRICS.md §2c's
# verdicts and measures all 32 hold, so none is listed.
