//! One module per subcommand.

pub mod bench;
pub mod build;
pub mod check;
pub mod cspace;
pub mod explain;
pub mod fmt;
pub mod graph;
pub mod lsp;
pub mod parse;
pub mod plan;
mod report;
pub mod verify;
pub mod view;
