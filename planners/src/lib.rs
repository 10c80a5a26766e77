//! # planners — the domain of swarmbench and the planners it compares
//!
//! This crate holds everything a planner needs and nothing about running experiments:
//! the scenario description ([`scenario`]), the vehicle model ([`dynamics`], [`attitude`]),
//! the stage cost and exact-penalty terms of Cui, Zeng & Li (Drones 2026) ([`cost`]), the
//! per-UAV nonlinear program ([`nlp`]) and its native solver ([`solver`]), the [`Planner`]
//! seam through which the closed-loop runner drives any planner ([`planner`], with the one
//! timing boundary of [`timing`]), and the planners themselves ([`dnmpc`], [`hybrid_astar`],
//! …). The list of planners, the closed loop and everything that does I/O live in the `sim`
//! crate; Ipopt is linked only with the `ipopt` cargo feature, OpEn (`optimization_engine`)
//! only with the `open` feature (both default on).
//!
//! Sign conventions follow `../shared/paper/ERRATA.md`; each reconstructed formula is a named
//! function in [`cost`] whose doc comment quotes the reading it implements.

pub mod apf;
pub mod attitude;
pub mod backend_choice;
pub mod bvc;
pub mod cbf;
pub mod cnmpc;
pub mod cost;
pub mod dnmpc;
pub mod dynamics;
pub mod error;
pub mod exact_len;
pub mod geometry;
pub mod hybrid_astar;
pub mod ipopt;
#[cfg(feature = "ipopt")]
pub mod luis_nlp;
pub mod luis_qp;
pub mod neighbours;
pub mod nlp;
pub mod obstacle;
pub mod open_panoc;
pub mod orca;
pub mod plan;
pub mod planner;
pub mod scenario;
pub mod solver;
pub mod template;
#[cfg(test)]
pub(crate) mod testing;
pub mod timing;
pub mod trajectory;

pub use error::{FieldError, InputError};
pub use geometry::Vec3;
pub use planner::{
    BuildContext, Built, Complexity, NeighbourInfo, Observation, Plan, Planner, PlannerEntry, PlannerKind, PlannerParams, SolveStatus,
    UavPlan, UavState,
};
pub use scenario::Scenario;
