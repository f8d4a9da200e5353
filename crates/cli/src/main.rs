//! `bodyvib`: the command line. Argument parsing and formatting only; the
//! work is done by `bodyvib-core`.

mod args;
mod commands;
mod figures;
mod output;
mod progress;
mod table;
mod words;

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

/// Help and version go to stdout as clap prints them; a usage error becomes
/// one line, like every other error, with exit status 2.
fn usage_error(err: clap::Error) -> ExitCode {
    if matches!(
        err.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = err.print();
        return if err.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        };
    }
    let text = err.render().to_string();
    // The message and the lines that continue it (the names of missing
    // arguments), up to the blank line before the usage.
    let message: Vec<&str> = text
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let first = if message.is_empty() {
        "invalid arguments".to_string()
    } else {
        message.join(" ")
    };
    let first = first.strip_prefix("error: ").unwrap_or(&first);
    eprintln!("bodyvib: error: {first} (see `bodyvib --help`)");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = match args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => return usage_error(err),
    };
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if err
                .chain()
                .filter_map(|e| e.downcast_ref::<std::io::Error>())
                .any(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
            {
                return ExitCode::SUCCESS;
            }
            eprintln!("bodyvib: error: {}", words::one_line(&err));
            ExitCode::FAILURE
        }
    }
}
