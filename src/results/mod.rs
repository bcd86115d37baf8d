//! The results schema, below both `campaign` (which writes results) and `report` (which
//! reads them): one row per battle and per battle's timing (`record`), their Parquet files
//! (`parquet`), and run.json, the manifest of a results directory (`manifest`).
//!
//! Invariant: knows nothing of simulators, agents or Markdown; the one home of the
//! battles/trials/timings Parquet layout (documented in docs/results.md).

pub mod manifest;
pub mod parquet;
pub mod record;
