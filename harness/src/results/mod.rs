//! What a run leaves on disk: the rows and their tables (CSV, Parquet,
//! Markdown), the statistics over the runs, the all-or-nothing results folder with its lock
//! and manifest, the output paths, and the merging and comparing of results folders.

pub mod compare_rows;
pub mod entry;
pub mod lock;
pub mod manifest;
pub mod merge;
pub mod open_staging;
pub mod output;
pub mod paths;
pub mod repeats;
pub mod rows;
pub mod shard;
pub mod staging;
pub mod stats;
pub mod step_table;
pub mod tables;
