//! The paper's battlefield: two F-35s and a surveillance drone against a defended target.
//! `sim` holds its two simulator presets behind one `Simulator` trait (medium: grid and
//! ticks; high: continuous 2-D) with the observations the agent may see and the ground
//! truth only the runner reads; `agent` is HYDRA on it (the belief and its PDDL+ problem,
//! plan → mission, the expected outcome, the inconsistency C, Algorithm 1's repair and the
//! domain heuristic); `novelty` turns a typed novelty into its effect on one trial.
//!
//! Invariants: as for every domain ([`crate::domains`]): typed values in (the experiment's
//! settings as [`crate::world::settings`], MMOs as [`crate::world::mmo`], novelties as
//! [`crate::world::novelty`]), no YAML read and no results written; the agent sees the
//! survey and observations only (`sim::tests::agent_sources_never_name_ground_truth`).

pub mod agent;
pub mod novelty;
pub mod sim;
