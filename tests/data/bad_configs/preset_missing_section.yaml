# Medium-fidelity preset (SIMULATION.md §3): grid, discrete ticks, 8-neighbour moves.
fidelity: medium
max_ticks: 44
weather:
  stay: 0.5                  # a move from or into a zone cell stays put
  displace: 0.2              # ... or goes to a uniform in-grid 8-neighbour of its origin
comms:
  home_radius: 14.0          # R_h, cells
  relay_radius: 10.0         # R_r, cells
  lost_link_ticks: 3         # more consecutive uncovered ticks => lost-link RTB
fire:
  hit_probability: 1.0
  retry_ticks: 2             # a failed Fire is retried on the next 2 ticks, then skipped
  collateral_chebyshev: 1    # protected entities within Chebyshev 1 of a killed target die
fuel:
  burn_per_tick: 1
  bingo_margin: 1            # RTB when fuel <= breadcrumb length + 1
swarm:
  manhattan_radius: 1        # radius-1 plus-shaped swarm cells
