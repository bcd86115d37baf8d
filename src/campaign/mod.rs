//! Campaigns: expanding an experiment's matrix into runs (`expand`, pure), flying each run's
//! battles (`battle`), running, resuming and assembling the runs (`run`), and CartPole's
//! runs and trials of episodes on the same machinery (`cartpole`).

pub mod battle;
pub mod cartpole;
pub mod expand;
pub mod run;
