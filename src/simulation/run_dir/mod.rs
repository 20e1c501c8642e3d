//! The run-directory format written by `compound simulate`: `trajectory.csv`,
//! `summary.json` and, for controlled runs, `metrics.json`.

pub mod read;
