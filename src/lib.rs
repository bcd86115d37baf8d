//! hydra-exp: a declarative experiment pipeline reproducing HYDRA (novelty-accommodating
//! multi-agent PDDL+ planning). See ARCHITECTURE.md for the module map and invariants.

pub mod atomic;
pub mod campaign;
pub mod cli;
pub mod config;
pub mod diagnostic;
pub mod domains;
pub mod metrics;
pub mod pddl;
pub mod planner;
pub mod report;
pub mod results;
pub mod rng;
pub mod world;
