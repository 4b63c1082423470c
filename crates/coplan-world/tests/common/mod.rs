//! Fixtures shared by the integration tests.

pub mod seed_tasks;
