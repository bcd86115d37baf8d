# Medium-fidelity CartPole preset: gymnasium's CartPole-v1 dynamics (explicit Euler,
# tau 0.02 s, limits 12 degrees and 2.4 m) with 200-step episodes (CartPole-v0's limit,
# the SAIL-ON episode length). Units: m, s, kg, N, degrees where named _deg. Every number
# of the simulator lives here; src/domains/cartpole/preset.rs reads it.
fidelity: medium
integrator: euler          # gymnasium's kinematics_integrator "euler"
tau_s: 0.02                # seconds per step
max_steps: 200             # an episode is done after this many steps
physics:
  gravity: 9.8             # m/s^2
  masscart: 1.0            # kg
  masspole: 0.1            # kg
  length: 0.5              # m, half the pole's length (gymnasium's `length`)
  force_mag: 10.0          # N per push
  friction: 0.0            # N s/m, viscous cart friction
limits:
  theta_deg: 12.0          # |theta| > 12 * 2 * pi / 360 ends the episode
  x: 2.4                   # |x| > 2.4 ends the episode
reset:
  bound: 0.05              # each state component ~ U[-0.05, 0.05) at reset
sensor:
  noise_sd: [0.0, 0.0, 0.0, 0.0]   # Gaussian sd of (x, x_dot, theta, theta_dot); 0 = exact
  quantum: [0.0, 0.0, 0.0, 0.0]    # observations rounded to multiples of these; 0 = none
actuation:
  delay_steps: 0           # a push takes effect this many steps after it is commanded
