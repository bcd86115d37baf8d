# High-fidelity preset (SIMULATION.md §4): continuous 2-D, dt 0.1 s. Units: m, s, kg,
# degrees where named _deg. Every number of the HF simulator lives here.
fidelity: high
dt_s: 0.1
max_time_s: 2700.0
kinematics:
  cruise_speed_mps: 250.0    # V_c
  min_speed_mps: 180.0
  max_speed_mps: 300.0
  max_accel_mps2: 3.0        # a_max
  speed_tau_s: 5.0           # tau_V
  max_bank_deg: 60.0         # phi_max
  max_roll_rate_dps: 30.0    # p_max
  bank_tau_s: 0.5            # tau_phi
  course_gain: 1.5           # K_chi
  l1_m: 3000.0               # L_1
  gravity_mps2: 9.80665
  capture_m: 1500.0          # next leg on capture within 1.5 km
fuel:
  mission_kg: 2250.0
  cruise_burn_kgps: 1.0      # mdot_c
  base_fraction: 0.4
  speed_fraction: 0.6
  load_penalty: 0.5
  bingo_factor: 1.2
  bingo_reserve_kg: 150.0
wind:
  mean_sd_mps: 4.0           # per-battle mean per axis ~ N(0, 4^2)
  gust_sd_mps: 2.0           # sigma_g
  gust_tau_s: 120.0          # tau_g
  update_s: 1.0              # exact OU step at 1 Hz
radar:
  scan_s: 2.0
  false_alarm: 1.0e-6        # P_fa
  snr0: 130.0                # 21.1 dB at R_0
  reference_range_m: 20000.0
  rcs_m2: 1.0
  reference_rcs_m2: 1.0
  firm_hits: 3               # firm track = 3 hits in the last 5 scans
  firm_window: 5
  cued_hits: 2               # 2 of 5 when an EW radar holds a track
  ew_scan_s: 10.0
  ew_snr0: 130.0
  ew_reference_range_m: 60000.0
  alpha: 0.5
  beta: 0.2
  noise_m: 100.0
sam:
  missile_speed_mps: 1000.0  # V_m
  boost_s: 2.0
  flyout_delay_s: 1.0        # t_0
  reaction_s: 8.0            # t_react
  cued_reaction_s: 4.0
  max_range_m: 20000.0       # R_max
  flyout_margin_s: 6.0       # t_fmax = R_max/V_m + 6 s
  magazine: 4
  salvo: 2
  salvo_spacing_s: 2.0
  reattack_delay_s: 10.0
  launch_present_range: 0.95 # k_p: launch only on a track now within 0.95 R_max
missile:
  nav_constant: 4.0          # N
  max_accel_g: 30.0
  lethal_radius_m: 30.0
  pk: 0.7
  range_falloff: 0.4         # g_R = 1 - 0.4 clamp((rho - 0.5)/0.5, 0, 1)
  range_falloff_start: 0.5
  maneuver_falloff: 0.35     # g_M = 1 - 0.35 clamp(n_T - 1, 0, 1)
  max_load_factor: 2.0
warning:
  probability: 0.9
  delay_s: 1.0
  beam_after_cpa_s: 5.0
weapon:
  release_range_m: 20000.0
  off_boresight_deg: 60.0
  link_window_s: 5.0
  lock_probability: 0.98
  lock_retry_s: 5.0
  lock_timeout_s: 30.0
  glide_speed_mps: 280.0
  cep_m: 6.0
  dud_probability: 0.01
  lethal_radius_m: 25.0      # R_L
  gps_degraded_probability: 0.03
  gps_degraded_cep_m: 25.0
  collateral_radius_m: 500.0
comms:
  frame_s: 1.0
  home_radius_m: 140000.0    # R_h
  relay_radius_m: 100000.0   # R_r
  scale_m: 4000.0
  vortex_factor: 0.3
  lost_link_s: 30.0
timing:
  delay_shape: 2.0           # Gamma(k = 2, theta = 1 s)
  delay_scale_s: 1.0
  clock_offset_sd_s: 2.0
  trail_s: 10.0              # A2 takes off 10 s after A1
vortex:
  core_m_per_cell: 10000.0   # r_c = 10 km * max(radius, 0.5)
  min_radius_cells: 0.5
  max_speed_mps: 80.0        # V_max
  inflow: 0.3
  taper_start: 4.0
  taper_end: 5.0
  turbulence_sd_mps: 15.0
  turbulence_tau_s: 15.0
  turbulence_radius: 2.0
  core_max_airspeed_mps: 200.0
weather:
  abort_hazard: 0.05         # h_w, /s: an aircraft inside the core turns back (storm cell)
nuisance:
  survey_sd_m: 4.0
  telemetry_bias_sd_m: 50.0
  telemetry_bias_degraded_sd_m: 1500.0
  telemetry_noise_sd_m: 20.0
  telemetry_noise_degraded_sd_m: 100.0
  snr_bias_sd_db: 1.5
  bda_flip_probability: 0.005
  landing_radius_m: 1500.0
  heading_noise_deg: 0.5
  speed_noise_mps: 1.0
translation:
  uav_speed_mps: 170.0
  uav_orbit_m: 3000.0
engagers:
  patrol_speed_mps: 250.0    # MF: 1 cell/tick, as fast as the strike aircraft
  patrol_range_m: 20000.0
  patrol_pk: 0.6
  advanced_range_m: 25000.0
  advanced_pk: 0.7
  aam_speed_mps: 1200.0
swarm:
  radius_m: 10000.0
  hazard_window_s: 80.0
