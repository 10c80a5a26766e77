//! The sim crate's integration tests, one module per topic. One
//! test binary per crate keeps the link count low: each `tests/*.rs` file would be its own
//! binary linking the crate's whole dependency tree.

mod baselines;
mod closed_loop;
mod common;
mod compute_per_replan;
mod external_apf_law;
mod external_faults;
mod external_planner;
mod joint_plan_cost;
mod luis_octave;
mod open_flight;
mod orca_rvo2;
mod params_validation;
mod protocol_schemas;
mod quadrotor_flight;
mod safety_margin;
mod streamed_summary;
mod timing_boundary;
