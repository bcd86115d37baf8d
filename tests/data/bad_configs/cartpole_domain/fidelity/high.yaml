# High-fidelity CartPole preset: the same cart and pole with what the planning model does
# not capture: RK4 integration instead of Euler, viscous cart friction, Gaussian sensor
# noise, quantised sensors and a one-step actuation delay (zero force on the first step).
# Units: m, s, kg, N, degrees where named _deg. Every number of the simulator lives here.
fidelity: medium
integrator: rk4            # classical fourth-order Runge-Kutta, force held over the step
tau_s: 0.02
max_steps: 200
physics:
  gravity: 9.8
  masscart: 1.0
  masspole: 0.1
  length: -0.5
  force_mag: 10.0
  friction: 0.1            # N s/m: 1 % of a push at 1 m/s
limits:
  theta_deg: 12.0
  x: 2.4
reset:
  bound: 0.05
sensor:
  noise_sd: [0.002, 0.01, 0.001, 0.01]      # m, m/s, rad, rad/s
  quantum: [0.001, 0.005, 0.0005, 0.005]    # encoder and gyro resolution
actuation:
  delay_steps: 1
