//! Reading PDDL files into a [`SourceMap`] and parsing them.

use std::path::Path;

use pddl_parse::{ast, Diagnostic, FileId, SourceFile, SourceMap};

use crate::cmd::{exit, CliError};

/// The checker found errors in the input (they have been printed).
#[derive(Clone, Copy, Debug)]
pub struct InputRejected {
    pub n_errors: usize,
}

impl InputRejected {
    /// The error a command returns when it stops on rejected input:
    /// `the input has N error(s); nothing <done>` with exit 1.
    pub fn into_error(self, nothing_done: &str) -> CliError {
        CliError::Message {
            message: format!(
                "the input has {} error(s) (see above; `pddl-refine check` reports the same); {nothing_done}",
                self.n_errors
            ),
            code: exit::INPUT,
        }
    }
}

/// Reads a text file that is not PDDL (a plan, a JSON config). A file that
/// is not UTF-8 is an input error located like a diagnostic:
/// `PATH:LINE:COLUMN: not UTF-8: byte 0xXX at offset N`.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    let bytes = std::fs::read(path).map_err(|err| CliError::io(path, err))?;
    String::from_utf8(bytes).map_err(|err| {
        let offset = err.utf8_error().valid_up_to();
        let byte = err.as_bytes()[offset];
        // Everything before the bad byte is valid, so its place is the same
        // in the lossy text, which the source index locates as it does
        // every other diagnostic.
        let lossy = String::from_utf8_lossy(err.as_bytes()).into_owned();
        let (line, column) =
            SourceFile::new(path.display().to_string(), lossy).line_col(offset as u32);
        CliError::Message {
            message: format!(
                "{}:{line}:{column}: not UTF-8: byte 0x{byte:02x} at offset {offset}",
                path.display(),
            ),
            code: exit::INPUT,
        }
    })
}

/// Files loaded in one command, with every diagnostic found so far.
#[derive(Default)]
pub struct Loaded {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
    /// Keep the diagnostics instead of printing them, for a command that
    /// writes them as JSON.
    pub hold: bool,
}

impl Loaded {
    /// Reads a file into the source map. A file that is not UTF-8 gets a
    /// located `invalid-utf8` error (rendered like every other diagnostic)
    /// and is parsed with the bad bytes replaced, so its other mistakes are
    /// reported in the same run.
    pub fn read(&mut self, path: &Path) -> Result<FileId, CliError> {
        let bytes = std::fs::read(path).map_err(|err| CliError::io(path, err))?;
        let (file, invalid) = self.sources.add_bytes(path.display().to_string(), bytes);
        self.diagnostics.extend(invalid);
        Ok(file)
    }

    fn text(&self, file: FileId) -> &str {
        &self.sources.get(file).expect("file was added by read").text
    }

    /// Reads and parses a domain, keeping its diagnostics.
    pub fn domain(&mut self, path: &Path) -> Result<(FileId, ast::Domain), CliError> {
        let file = self.read(path)?;
        let parse = pddl_parse::parse_domain(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        Ok((file, parse.tree))
    }

    /// Reads and parses a problem, keeping its diagnostics.
    pub fn problem(&mut self, path: &Path) -> Result<(FileId, ast::Problem), CliError> {
        let file = self.read(path)?;
        let parse = pddl_parse::parse_problem(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        Ok((file, parse.tree))
    }

    /// Reads and parses a file of either kind.
    pub fn any(&mut self, path: &Path) -> Result<(FileId, Option<ast::PddlFile>), CliError> {
        let file = self.read(path)?;
        let parse = pddl_parse::parse_file(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        Ok((file, parse.tree))
    }

    /// Runs the checker over a domain and its problems, keeping its
    /// diagnostics. Every command that reads PDDL calls this before it
    /// uses the files, so its input verdict is `check`'s: the same errors
    /// stop it (exit 1) and the same warnings are printed.
    pub fn check(&mut self, domain: &ast::Domain, problems: &[&ast::Problem]) {
        self.diagnostics
            .extend(pddl_parse::check::check_all(domain, problems));
    }

    /// Reads, parses and checks a domain and one problem: the input of
    /// `plan`, `validate`, `refine` and `attributes`. The diagnostics are
    /// printed; any error is an [`InputRejected`].
    pub fn checked_pair(
        &mut self,
        domain_path: &Path,
        problem_path: &Path,
    ) -> Result<Result<(ast::Domain, ast::Problem), InputRejected>, CliError> {
        let (_, domain) = self.domain(domain_path)?;
        let (_, problem) = self.problem(problem_path)?;
        self.check(&domain, &[&problem]);
        let rejected = self.rejection();
        self.report();
        Ok(match rejected {
            Some(rejected) => Err(rejected),
            None => Ok((domain, problem)),
        })
    }

    /// [`InputRejected`] when an error has been found.
    pub fn rejection(&self) -> Option<InputRejected> {
        let n_errors = self.diagnostics.iter().filter(|it| it.is_error()).count();
        (n_errors > 0).then_some(InputRejected { n_errors })
    }

    /// Whether any error has been found.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The diagnostics found so far, as `--format json` writes them.
    pub fn diagnostics_json(&self) -> serde_json::Value {
        driver::json::diagnostics(&self.diagnostics, &self.sources)
    }

    /// Prints the diagnostics found so far to stderr and forgets them
    /// (unless they are held for JSON).
    pub fn report(&mut self) {
        if !self.hold && !self.diagnostics.is_empty() {
            eprint!(
                "{}",
                crate::render::diagnostics(&self.diagnostics, &self.sources)
            );
            self.diagnostics.clear();
        }
    }
}
