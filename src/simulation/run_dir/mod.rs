//! The run directory that `simulate` writes and `plot`, `compare` and the viewer
//! read: its file names, its naming rule, and (in [`write`](mod@write)) its atomic writer.
//!
//! ```text
//! DIR/trajectory.csv   one row per recorded sample, one named column per quantity
//! DIR/summary.json     run statistics, checks and flags
//! DIR/metrics.json     tracking metrics (controlled runs)
//! DIR/plots/           figures drawn from the files above
//! ```

pub mod read;
pub mod write;

/// The trajectory table.
pub const TRAJECTORY: &str = "trajectory.csv";
/// The run summary.
pub const SUMMARY: &str = "summary.json";
/// The tracking metrics of a controlled run.
pub const METRICS: &str = "metrics.json";
/// The figures.
pub const PLOTS: &str = "plots";

/// Why `name` cannot name a run directory, if it cannot: a run name must be a
/// plain file name (not empty, no `/` or `\`, not `.` or `..`, no leading `.`, no
/// control characters, at most 200 bytes), so that `out/<name>` stays in `out/`.
pub fn run_name_problem(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("it is empty")
    } else if name.contains(['/', '\\']) {
        Some("it contains a path separator ('/' or '\\')")
    } else if name.starts_with('.') {
        Some("it starts with '.' (a hidden name, '.' or '..')")
    } else if name.chars().any(char::is_control) {
        Some("it contains a control character")
    } else if name.len() > 200 {
        Some("it is longer than 200 bytes")
    } else {
        None
    }
}
