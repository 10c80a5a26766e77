//! Process-level services the pipeline runs on: pinning run workers to CPUs, the peak resident
//! set size, fault injection into file operations, and the standard streams.

pub mod cpu_pinning;
pub mod fault;
pub mod rss;
pub mod stdout;
