//! coplan-diagnostics
