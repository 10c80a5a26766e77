//! Test problems shared by the integration tests.
#![allow(dead_code)]

pub mod hs071;
