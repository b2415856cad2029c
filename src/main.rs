//! `pddl-refine`: the command-line front end. Only flag parsing, file IO,
//! diagnostic rendering and exit codes live here; everything else is in the
//! library crates.

mod cli;
mod cmd;
mod load;
mod memory;
mod render;

use std::process::ExitCode;

// Atomic writes live in the library the Python module shares; the binary's
// commands keep naming them `crate::fsutil`.
use driver::fsutil;

fn main() -> ExitCode {
    let args = cli::parse(std::env::args_os());
    match cmd::run(args) {
        Ok(code) => code,
        Err(err) => {
            // A closed pipe (`pddl-refine fmt x | head`) is the reader's choice, not a failure.
            if err.is_broken_pipe() {
                return ExitCode::SUCCESS;
            }
            eprintln!("{}", render::error_line(&err.to_string()));
            ExitCode::from(err.exit_code())
        }
    }
}
