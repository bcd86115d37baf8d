//! Campaigns: expanding an experiment's matrix into runs (pure), and later running them.

pub mod battle;
pub mod expand;
pub mod record;
pub mod run;
