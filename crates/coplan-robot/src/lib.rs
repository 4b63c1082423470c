//! coplan-robot
