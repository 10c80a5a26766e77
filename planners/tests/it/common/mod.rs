//! Test problems shared by the integration tests.
#![allow(dead_code)]

pub mod counting_alloc;
#[cfg(feature = "ipopt")]
pub mod hs071;
