//! Reports and result files: the only module that knows Parquet (and, later, Markdown).

pub mod agreement;
pub mod cartpole;
pub mod cells;
pub mod claims;
pub mod false_alarms;
pub mod markdown;
pub mod plots;
pub mod published;
pub mod sweep;
