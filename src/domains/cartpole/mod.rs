//! CartPole, HYDRA's second domain (issue #19): a pole balanced on a cart by pushes left
//! or right, with gymnasium's CartPole-v1 as the medium preset and a high preset with what
//! the planning model leaves out.
//!
//! Owns: the arithmetic both the Rust simulator and its Python twin
//! (tests/cartpole_env.py) use ([`numeric`]), the equations of motion and integrators
//! ([`dynamics`]), the preset files ([`preset`]), the episode interface and the built-in
//! simulator ([`env`]), an external simulator seen through that interface ([`remote`]),
//! the PDDL+ domain and the problem of a replanning step ([`problem`]), the planner-driven
//! controller ([`control`]), the model's expected trajectory with the trajectory
//! inconsistency ([`expect`]), model repair by a search over MMOs ([`repair`]), and the
//! baseline, HYDRA and oracle agents over a SAIL-ON trial of episodes ([`agent`]).
//!
//! Must not know: YAML schemas of experiments or novelties (`config`), campaigns, results.
//! The PDDL+ domain lives in domains/cartpole/domain.pddl (compiled in); the plug-in
//! boundary that makes this folder one of several domains is `config`'s (issue #19 item 1).

pub mod agent;
pub mod control;
pub mod dynamics;
pub mod env;
pub mod expect;
pub mod numeric;
pub mod planning;
pub mod preset;
pub mod problem;
pub mod remote;
pub mod repair;
