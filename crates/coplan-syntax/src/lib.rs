//! coplan-syntax
