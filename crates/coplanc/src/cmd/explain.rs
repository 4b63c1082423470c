use crate::output::{Context, Status};

/// `coplanc explain`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A code (`CP0003`) or name (`unclosed-interpolation`).
    #[arg(required_unless_present = "markdown")]
    code: Option<String>,
    /// Print the documentation of every code as Markdown (this is docs/diagnostics.md).
    #[arg(long)]
    markdown: bool,
}

pub fn run(_ctx: &Context, args: Args) -> anyhow::Result<Status> {
    if args.markdown {
        crate::out!("{}", coplan_driver::diagnostics_markdown());
        return Ok(Status::Clean);
    }
    let code = args.code.unwrap_or_default();
    match coplan_driver::explain(&code) {
        Some(text) => {
            crate::out!("{text}");
            Ok(Status::Clean)
        }
        None => {
            anyhow::bail!("unknown diagnostic code `{code}` (see `coplanc explain --markdown`)")
        }
    }
}
