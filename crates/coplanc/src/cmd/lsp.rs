//! `coplanc lsp`: the language server of `coplan-lsp`, over stdio.

use crate::output::{Context, Status};

/// `coplanc lsp`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Accepted for editors that pass it; stdio is the only transport.
    #[arg(long)]
    stdio: bool,
}

pub fn run(_ctx: &Context, _args: Args) -> anyhow::Result<Status> {
    Ok(match coplan_lsp::run_stdio()? {
        coplan_lsp::Ending::AfterShutdown => Status::Clean,
        coplan_lsp::Ending::WithoutShutdown => Status::Errors,
    })
}
