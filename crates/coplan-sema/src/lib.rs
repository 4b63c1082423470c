//! coplan-sema
