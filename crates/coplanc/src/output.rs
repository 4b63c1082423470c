//! Terminal output: colours and the exit status.

use std::io::IsTerminal as _;

/// `--color`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ColorChoice {
    /// Colour when stdout is a terminal and `NO_COLOR` is not set.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

/// What every command needs.
#[derive(Debug)]
pub struct Context {
    /// Colour stdout.
    pub color: bool,
    /// The file system.
    pub io: coplan_driver::FsIo,
    /// `--cell-path` directories.
    pub cell_paths: Vec<std::path::PathBuf>,
}

impl Context {
    /// The cell search path for a task file (`--cell-path`, `coplan.toml`, shipped cells).
    pub fn search(
        &self,
        task: &std::path::Path,
    ) -> anyhow::Result<coplan_driver::world::CellSearchPath> {
        coplan_driver::cell_search_path(Some(task), &self.cell_paths)
            .map_err(|e| anyhow::anyhow!("{e}"))
    }

    pub fn new(choice: ColorChoice, cell_paths: Vec<std::path::PathBuf>) -> Context {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        let color = match choice {
            ColorChoice::Always => true,
            ColorChoice::Never => false,
            ColorChoice::Auto => !no_color && std::io::stdout().is_terminal(),
        };
        Context {
            color,
            io: coplan_driver::FsIo,
            cell_paths,
        }
    }
}

/// The process outcome of a command that ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// Exit 0.
    Clean = 0,
    /// Exit 1.
    Errors = 1,
    /// Exit 2 (I/O errors on some files).
    Failure = 2,
}

/// Writes to stdout; a closed pipe (`coplanc … | head`) ends the output quietly.
pub fn write_stdout(text: &str) {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
    }
}

/// `print!` that survives a closed pipe.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::output::write_stdout(&format!($($arg)*)) };
}

/// `println!` that survives a closed pipe.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => { $crate::output::write_stdout(&format!("{}\n", format!($($arg)*))) };
}
