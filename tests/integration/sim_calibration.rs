//! Simulator calibration tests (../shared/SIMULATION.md §7).
