//! The domains HYDRA runs on besides the built-in military one, one folder each, and the
//! protocol of an external simulator a user brings ([`external`]).
//!
//! Invariant: a domain folder knows its own physics, presets, PDDL+ problems and
//! observations; it does not read experiment or novelty YAML (`config` hands it typed
//! values) and writes no results.

pub mod cartpole;
pub mod external;
