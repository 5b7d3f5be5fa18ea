//! Helpers shared by the integration tests: small reference NLPs and a finite-difference
//! check of their derivatives. Each test file uses a part of it.
#![allow(dead_code)]

pub mod derivatives;
pub mod problems;
