//! coplan-driver
