# The military domain folder: what HYDRA plans with and what the simulators run.
# Paths are relative to this folder.
name: military
plugin: military         # the plug-in that reads this folder (src/agent, src/sim)
pddl: domain.pddl            # hand-written PDDL+ domain (arrives with the agent)
scenario: scenario.yaml      # the reference battlefield (SIMULATION.md §2)
mmo: mmo.yaml                # the MMO set repair searches over
observation: observation.yaml
fidelity:
  medium: fidelity/medium.yaml
  high: fidelity/high.yaml
