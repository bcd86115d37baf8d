//! The one integration-test binary (see ../shared/STYLE.md: the suite links once).

mod config;
mod pddl;
mod sim_calibration;
