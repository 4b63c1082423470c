//! coplan-world
