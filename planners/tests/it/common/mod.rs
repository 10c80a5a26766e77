//! Test problems shared by the integration tests.
#![allow(dead_code)]

pub mod counting_alloc;
pub mod hs071;
