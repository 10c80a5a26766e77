//! Test problems shared by the integration tests.
#![allow(dead_code)]

pub mod hs071;
pub mod counting_alloc;
