# Claims of the paper (issue #8) that our reproduction measures as not holding, each with
# the reason; `hydra-exp claims --known` (run by scripts/reproduce.sh) fails if any other
# claim fails, or if one listed here starts to hold. Details: reports/paper/DIFFERENCES.md.
high.beats_baseline.object: >-
  Not reachable by any agent under the paper's own design: the baseline destroys the
  target in every post-novelty battle (its strike also kills the protected entity) and
  loses no aircraft, while HYDRA aborts a strike that would kill a no-fire entity (PAPER.tex:
  "the only viable outcome is to abort the mission entirely"). HYDRA does better on the
  paper's own measure for this column, no-fire entity destroyed (8 vs 99 %).
high.beats_baseline.environment: >-
  Our high-fidelity weather follows SIMULATION.md (a Rankine vortex near HOME on the
  corridor, r_c 10-20 km, V_max 80 m/s): guidance flies through it, so the baseline's
  target destroyed (97 %) and aircraft survived (100 %) stay as without novelty and
  there is nothing to beat. The paper's SOLVE weather stopped every baseline strike.
