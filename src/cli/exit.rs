//! The process exit codes, chosen only by `cli`.

/// Success.
pub const OK: i32 = 0;
/// A run or trial failed.
pub const FAILED: i32 = 1;
/// Bad input: configuration or arguments.
pub const BAD_INPUT: i32 = 2;
