//! The two fidelities and their simulator presets (`domains/<name>/fidelity/{medium,high}.yaml`):
//! every simulator parameter of ../shared/SIMULATION.md §3–4, so that no number is buried
//! in code. `config` deserialises and checks the files; `sim` reads the values.
//!
//! Invariant: no field has a code default; a preset file states every value, and a missing
//! one is a validation error. Units: MF cells and ticks; HF m, s, rad-free degrees where
//! named `_deg`, kg.

use serde::{Deserialize, Serialize};

/// Simulator fidelity preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fidelity {
    /// Grid, discrete ticks (the paper's AFSIM role).
    Medium,
    /// Continuous 2-D, dt 0.1 s (the paper's SOLVE role).
    High,
}

impl Fidelity {
    /// Both fidelities.
    pub const ALL: [Fidelity; 2] = [Fidelity::Medium, Fidelity::High];

    /// The fidelity of a name, if it is one.
    pub fn parse(name: &str) -> Option<Self> {
        Fidelity::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The name used in YAML, Parquet and reports.
    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Medium => "medium",
            Fidelity::High => "high",
        }
    }
}

/// Medium-fidelity preset (grid, discrete ticks; SIMULATION.md §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumPreset {
    /// Must be `medium`.
    pub fidelity: Fidelity,
    /// The battle ends at this tick at the latest.
    pub max_ticks: u32,
    /// Actuation slips.
    pub slip: Slip,
    /// Moves from or into a weather-zone cell.
    pub weather: MediumWeather,
    /// Communication coverage.
    pub comms: MediumComms,
    /// Firing.
    pub fire: MediumFire,
    /// Fuel and onboard logic.
    pub fuel: MediumFuel,
    /// Swarm cells (environment novelty).
    pub swarm: MediumSwarm,
}

/// Slip: an action is not executed this tick and stays pending.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slip {
    /// Probability per action and tick.
    pub probability: f64,
}

/// Weather-zone move outcomes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumWeather {
    /// Probability the aircraft stays put.
    pub stay: f64,
    /// Probability it goes to a uniform in-grid 8-neighbour of its origin.
    pub displace: f64,
}

/// MF coverage: `d(c,HOME) ≤ R_h ∨ (d(UAV,HOME) ≤ R_h ∧ d(c,UAV) ≤ R_r)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumComms {
    /// R_h in cells.
    pub home_radius: f64,
    /// R_r in cells.
    pub relay_radius: f64,
    /// More consecutive uncovered ticks than this ⇒ lost-link RTB.
    pub lost_link_ticks: u32,
}

/// MF firing rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumFire {
    /// Hit probability of a valid release.
    pub hit_probability: f64,
    /// A failed fire is retried on this many following ticks, then skipped.
    pub retry_ticks: u32,
    /// Protected entities within this Chebyshev distance of a destroyed target die.
    pub collateral_chebyshev: i64,
}

/// MF fuel and onboard logic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumFuel {
    /// Fuel burnt per airborne tick.
    pub burn_per_tick: u32,
    /// Bingo when fuel ≤ breadcrumb length + this margin.
    pub bingo_margin: u32,
}

/// MF swarm hazard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MediumSwarm {
    /// Swarm cells are those within this Manhattan radius of the swarm centre (plus shape).
    pub manhattan_radius: i64,
}

/// High-fidelity preset (continuous 2-D; SIMULATION.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighPreset {
    /// Must be `high`.
    pub fidelity: Fidelity,
    /// Integration step in seconds.
    pub dt_s: f64,
    /// The battle ends at this time at the latest.
    pub max_time_s: f64,
    /// Aircraft kinematics and guidance.
    pub kinematics: Kinematics,
    /// Fuel model.
    pub fuel: HighFuel,
    /// Wind (OU gusts on a per-battle mean).
    pub wind: Wind,
    /// SAM radar and early-warning radar.
    pub radar: Radar,
    /// SAM launch computer.
    pub sam: HighSam,
    /// SAM missile.
    pub missile: Missile,
    /// Missile warning and evasion.
    pub warning: Warning,
    /// Friendly weapon (JDAM-like).
    pub weapon: Weapon,
    /// Communication frames.
    pub comms: HighComms,
    /// Command timing.
    pub timing: Timing,
    /// Weather zone as a Rankine vortex.
    pub vortex: Vortex,
    /// Severe weather in the vortex core.
    pub weather: HighWeather,
    /// Per-battle nuisance.
    pub nuisance: Nuisance,
    /// Plan translation.
    pub translation: Translation,
    /// Enemy air-to-air engagers.
    pub engagers: HighEngagers,
    /// Swarm hazard.
    pub swarm: HighSwarm,
}

/// Coordinated-turn kinematics and L1-like guidance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kinematics {
    /// Cruise airspeed V_c, m/s.
    pub cruise_speed_mps: f64,
    /// Lowest airspeed, m/s.
    pub min_speed_mps: f64,
    /// Highest airspeed, m/s.
    pub max_speed_mps: f64,
    /// a_max, m/s².
    pub max_accel_mps2: f64,
    /// τ_V, s.
    pub speed_tau_s: f64,
    /// φ_max, degrees.
    pub max_bank_deg: f64,
    /// p_max, degrees/s.
    pub max_roll_rate_dps: f64,
    /// τ_φ, s.
    pub bank_tau_s: f64,
    /// K_χ.
    pub course_gain: f64,
    /// L₁, m.
    pub l1_m: f64,
    /// g, m/s².
    pub gravity_mps2: f64,
    /// Next leg on capture within this distance, m.
    pub capture_m: f64,
}

/// `ṁ = ṁ_c (0.4 + 0.6 (V/V_c)³)(1 + 0.5(n − 1))`; bingo `m_f ≤ k ṁ_c L/V_c + reserve`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighFuel {
    /// Mission fuel, kg.
    pub mission_kg: f64,
    /// ṁ_c at cruise, kg/s.
    pub cruise_burn_kgps: f64,
    /// Constant term of the speed factor.
    pub base_fraction: f64,
    /// Cubic term of the speed factor.
    pub speed_fraction: f64,
    /// Load-factor penalty per g above 1.
    pub load_penalty: f64,
    /// Bingo factor k.
    pub bingo_factor: f64,
    /// Bingo reserve, kg.
    pub bingo_reserve_kg: f64,
}

/// Wind: per axis `w = w̄ + g`, OU gust g updated at `update_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// sd of the per-battle mean w̄ per axis, m/s.
    pub mean_sd_mps: f64,
    /// σ_g, m/s.
    pub gust_sd_mps: f64,
    /// τ_g, s.
    pub gust_tau_s: f64,
    /// OU update interval Δ, s.
    pub update_s: f64,
}

/// Swerling I radar: `SNR = SNR₀(σ/σ₀)(R₀/R)⁴ 10^{b/10}`, `P_d = P_fa^{1/(1+SNR)}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Radar {
    /// SAM radar scan period, s.
    pub scan_s: f64,
    /// P_fa.
    pub false_alarm: f64,
    /// SNR₀ (linear) at R₀.
    pub snr0: f64,
    /// R₀, m.
    pub reference_range_m: f64,
    /// Target RCS σ, m².
    pub rcs_m2: f64,
    /// Reference RCS σ₀, m².
    pub reference_rcs_m2: f64,
    /// Firm track: this many hits …
    pub firm_hits: u32,
    /// … in the last this many scans.
    pub firm_window: u32,
    /// Hits needed when an EW radar holds a track (cued).
    pub cued_hits: u32,
    /// EW radar scan period, s.
    pub ew_scan_s: f64,
    /// EW SNR₀ (linear) at its reference range.
    pub ew_snr0: f64,
    /// EW reference range, m.
    pub ew_reference_range_m: f64,
    /// α of the α-β tracker.
    pub alpha: f64,
    /// β of the α-β tracker.
    pub beta: f64,
    /// Measurement noise per axis, m.
    pub noise_m: f64,
}

/// SAM launch computer and magazine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighSam {
    /// Missile speed after boost V_m, m/s.
    pub missile_speed_mps: f64,
    /// Boost duration, s.
    pub boost_s: f64,
    /// Effective delay t₀ in the fly-out model, s.
    pub flyout_delay_s: f64,
    /// Track age needed before launch, s.
    pub reaction_s: f64,
    /// Track age needed when cued by EW, s.
    pub cued_reaction_s: f64,
    /// R_max, m.
    pub max_range_m: f64,
    /// Extra fly-out time over R_max/V_m, s.
    pub flyout_margin_s: f64,
    /// Missiles in the magazine (HF).
    pub magazine: u32,
    /// Missiles per salvo.
    pub salvo: u32,
    /// Spacing of the missiles of a salvo, s.
    pub salvo_spacing_s: f64,
    /// Next salvo this long after the previous one's closest approach, s.
    pub reattack_delay_s: f64,
    /// k_p, the present-range gate: launch only while the tracked target is within this
    /// multiple of R_max now, besides the predicted intercept being inside R_max
    /// (SIMULATION.md decision 1: 0.95; absent: no gate). Straight-line prediction from a
    /// leg that points into the envelope otherwise launches at aircraft whose route turns
    /// away and never comes within R_max: see docs/simulation.md, test 9.
    #[serde(default)]
    pub launch_present_range: Option<f64>,
}

/// SAM missile: proportional navigation and kill model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Missile {
    /// Navigation constant N.
    pub nav_constant: f64,
    /// Lateral acceleration limit, in g.
    pub max_accel_g: f64,
    /// Kill radius at closest approach, m.
    pub lethal_radius_m: f64,
    /// Base Pk.
    pub pk: f64,
    /// Pk loss at the edge of the envelope (g_R).
    pub range_falloff: f64,
    /// Envelope fraction ρ where the range falloff begins.
    pub range_falloff_start: f64,
    /// Pk loss for a manoeuvring target (g_M).
    pub maneuver_falloff: f64,
    /// Target load factor of full manoeuvre falloff.
    pub max_load_factor: f64,
}

/// Missile warning and beam manoeuvre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Warning {
    /// Probability a launch is seen.
    pub probability: f64,
    /// Delay after launch, s.
    pub delay_s: f64,
    /// Beam until this long after closest approach, s.
    pub beam_after_cpa_s: f64,
}

/// The friendly guided weapon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weapon {
    /// Release only within this range of the aimpoint, m.
    pub release_range_m: f64,
    /// Release only within this off-boresight angle, degrees.
    pub off_boresight_deg: f64,
    /// A link frame must have arrived within this window, s.
    pub link_window_s: f64,
    /// Pod lock probability per try.
    pub lock_probability: f64,
    /// Lock retry interval, s.
    pub lock_retry_s: f64,
    /// Give up locking after, s.
    pub lock_timeout_s: f64,
    /// Glide speed, m/s.
    pub glide_speed_mps: f64,
    /// Guidance CEP, m.
    pub cep_m: f64,
    /// Dud probability.
    pub dud_probability: f64,
    /// Hit iff impact within this radius, m.
    pub lethal_radius_m: f64,
    /// Probability a battle is GPS-degraded.
    pub gps_degraded_probability: f64,
    /// CEP in a GPS-degraded battle, m.
    pub gps_degraded_cep_m: f64,
    /// Protected entities within this distance of an impact die, m.
    pub collateral_radius_m: f64,
}

/// HF comms: `P_link(d) = 1/(1 + exp((d − R)/scale))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighComms {
    /// Frame interval, s.
    pub frame_s: f64,
    /// R_h, m.
    pub home_radius_m: f64,
    /// R_r, m.
    pub relay_radius_m: f64,
    /// Logistic scale, m.
    pub scale_m: f64,
    /// Link probability factor inside a vortex core.
    pub vortex_factor: f64,
    /// Lost-link RTB after this long without a frame, s.
    pub lost_link_s: f64,
}

/// Command timing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Shape k of the Gamma delay (the sampler implements k = 2).
    pub delay_shape: f64,
    /// Scale θ of the Gamma delay, s.
    pub delay_scale_s: f64,
    /// sd of the per-battle clock offset, s.
    pub clock_offset_sd_s: f64,
    /// A2 takes off this long after A1, s.
    pub trail_s: f64,
}

/// Severe weather in a storm cell's core (SIMULATION.md §4 decision 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighWeather {
    /// Hazard of a weather abort per second for an aircraft inside the core, /s.
    pub abort_hazard: f64,
}

/// Weather zone as a Rankine vortex.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vortex {
    /// Core radius per cell of zone radius, m.
    pub core_m_per_cell: f64,
    /// Smallest zone radius used for the core, cells.
    pub min_radius_cells: f64,
    /// V_max, m/s.
    pub max_speed_mps: f64,
    /// Inflow ratio v_r/v_θ.
    pub inflow: f64,
    /// Taper starts at this many core radii.
    pub taper_start: f64,
    /// Taper ends (zero) at this many core radii.
    pub taper_end: f64,
    /// Turbulence σ, m/s.
    pub turbulence_sd_mps: f64,
    /// Turbulence τ, s.
    pub turbulence_tau_s: f64,
    /// Turbulence inside this many core radii.
    pub turbulence_radius: f64,
    /// Airspeed cap inside the core, m/s.
    pub core_max_airspeed_mps: f64,
}

/// Per-battle nuisance (stream 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nuisance {
    /// Survey error sd per entity and axis, m.
    pub survey_sd_m: f64,
    /// Telemetry bias sd per axis, m.
    pub telemetry_bias_sd_m: f64,
    /// Telemetry bias sd when GPS-degraded, m.
    pub telemetry_bias_degraded_sd_m: f64,
    /// Telemetry white noise sd, m.
    pub telemetry_noise_sd_m: f64,
    /// Telemetry white noise sd when GPS-degraded, m.
    pub telemetry_noise_degraded_sd_m: f64,
    /// SNR bias sd, dB.
    pub snr_bias_sd_db: f64,
    /// BDA status flip probability.
    pub bda_flip_probability: f64,
    /// Landing point within this distance of HOME, m.
    pub landing_radius_m: f64,
    /// Telemetry heading noise, degrees.
    pub heading_noise_deg: f64,
    /// Telemetry speed noise, m/s.
    pub speed_noise_mps: f64,
}

/// Plan translation to HF commands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Translation {
    /// UAV speed to its relay, m/s.
    pub uav_speed_mps: f64,
    /// UAV orbit radius at the relay, m.
    pub uav_orbit_m: f64,
}

/// Air-to-air engagers in HF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighEngagers {
    /// Patrol fighter speed on its ring, m/s.
    pub patrol_speed_mps: f64,
    /// Patrol fighter AAM range, m.
    pub patrol_range_m: f64,
    /// Patrol fighter base Pk.
    pub patrol_pk: f64,
    /// Advanced fighter AAM range, m.
    pub advanced_range_m: f64,
    /// Advanced fighter base Pk.
    pub advanced_pk: f64,
    /// AAM speed, m/s.
    pub aam_speed_mps: f64,
}

/// HF swarm hazard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighSwarm {
    /// Swarm disc radius, m.
    pub radius_m: f64,
    /// Hazard rate `−ln(1−p)/window`, window in s.
    pub hazard_window_s: f64,
}
