//! Campaigns: expanding an experiment's matrix into runs (`expand`, pure), flying each run's
//! battles (`battle`), what a battle records (`record`), and running, resuming and
//! assembling the runs (`run`).

pub mod battle;
pub mod expand;
pub mod run;
