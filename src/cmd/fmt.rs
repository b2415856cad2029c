//! `pddl-refine fmt FILE... [--check] [--write]`.

use std::path::PathBuf;
use std::process::ExitCode;

use pddl_parse::ast::PddlFile;

use crate::cmd::{exit, print_stdout, CliError};
use crate::fsutil::write_atomic;
use crate::load::Loaded;

pub enum Mode {
    Print,
    Check,
    Write,
}

impl Mode {
    pub fn from_flags(check: bool, write: bool) -> Mode {
        match (check, write) {
            (true, _) => Mode::Check,
            (false, true) => Mode::Write,
            (false, false) => Mode::Print,
        }
    }
}

pub fn run(files: &[PathBuf], mode: Mode) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded::default();
    let mut n_would_change = 0;
    let mut failed = false;
    for path in files {
        let (file, tree) = loaded.any(path)?;
        // A file with syntax errors is never rewritten: the printer would
        // drop whatever the parser could not understand.
        if loaded.has_errors() || tree.is_none() {
            failed = true;
            loaded.report();
            eprintln!("{}: not formatted because it has errors", path.display());
            continue;
        }
        loaded.report();
        let printed = match tree.expect("checked above") {
            PddlFile::Domain(domain) => pddl_parse::print_domain(&domain),
            PddlFile::Problem(problem) => pddl_parse::print_problem(&problem),
        };
        let original = &loaded.sources.get(file).expect("loaded").text;
        match mode {
            Mode::Print => print_stdout(&printed)?,
            Mode::Check => {
                if *original != printed {
                    n_would_change += 1;
                    println!("{}", path.display());
                }
            }
            Mode::Write => {
                if *original != printed {
                    write_atomic(path, printed.as_bytes())
                        .map_err(|err| CliError::io(path, err))?;
                    eprintln!("formatted {}", path.display());
                }
            }
        }
    }
    if failed || n_would_change > 0 {
        Ok(ExitCode::from(exit::INPUT))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}
