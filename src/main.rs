//! The `cfplan` command line: thin subcommands over the library (see `cfplan --help`).

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = std::error::Error::source(e.as_ref());
            while let Some(s) = source {
                eprintln!("  caused by: {s}");
                source = s.source();
            }
            if e.downcast_ref::<cli::execute::Unreported>().is_some() {
                ExitCode::from(cli::execute::Unreported::EXIT_CODE)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
