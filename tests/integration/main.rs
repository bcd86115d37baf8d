//! The one integration-test binary (see ../shared/STYLE.md: the suite links once).

mod agent_classes;
mod architecture;
mod campaign;
mod cartpole;
mod cartpole_agent;
mod cartpole_campaign;
mod claims_cli;
mod common;
mod config;
mod durability;
mod layouts;
mod military;
mod pddl;
mod pipeline;
mod planner;
mod reproduction;
mod sim_calibration;
mod sim_cli;
mod sweep;
