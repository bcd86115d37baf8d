//! The one integration-test binary (see ../shared/STYLE.md: the suite links once).

mod campaign;
mod config;
mod military;
mod pddl;
mod pipeline;
mod planner;
mod sim_calibration;
