//! `coplan-lsp`: the coplan language server over standard input and output.

use std::process::ExitCode;

fn main() -> ExitCode {
    match coplan_lsp::run_stdio() {
        Ok(ending) => ExitCode::from(ending.exit_code()),
        Err(e) => {
            eprintln!("coplan-lsp: error: {e}");
            ExitCode::from(2)
        }
    }
}
