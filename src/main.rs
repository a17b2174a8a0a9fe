//! The `cfplan` command line: thin subcommands over the library (see `cfplan --help`).

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that closed our stdout (`cfplan demo | head -1`) wanted no more: the
        // subcommand has cleaned up on its way out, and there is nobody to tell.
        Err(e) if cli::output::is_broken_pipe(e.as_ref()) => ExitCode::SUCCESS,
        Err(e) => {
            let mut lines = cli::output::chain_lines(e.as_ref()).into_iter();
            if let Some(first) = lines.next() {
                eprintln!("error: {first}");
            }
            for cause in lines {
                eprintln!("  caused by: {cause}");
            }
            if e.downcast_ref::<cli::execute::Unreported>().is_some() {
                ExitCode::from(cli::execute::Unreported::EXIT_CODE)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
