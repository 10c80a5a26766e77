//! External planners: a planner that is another program, in any language, spoken to over
//! newline-delimited JSON on its stdin and stdout (protocol version
//! [`messages::PROTOCOL_VERSION`], schemas in `sim/protocol/`).
//!
//! It lives in `sim`, not `planners`, because it does process I/O. The pieces, one concept
//! each: [`messages`] (the wire format), [`process`] (the child process: no shell, stderr to a
//! log, killed on drop), [`validate`] (a reply → checked plans), [`session`] (the conversation
//! and its timeouts), [`error`] (what went wrong, said with planner, step and cause) and
//! [`planner`] (the registry's `external` kind).

pub mod cpu;
pub mod error;
pub mod messages;
pub mod planner;
pub mod process;
pub mod session;
pub mod validate;

pub use error::{ExternalError, Fault, Phase};
pub use planner::{disabled_by_env, ExternalKind, ExternalParams, NO_EXTERNAL_ENV};
pub use session::{Session, Timeouts};
