//! Benchmark instances: finding them in a folder and loading their ASTs.

use std::path::{Path, PathBuf};

use pddl_parse::{ast, FileId};

use crate::TaskError;

/// One `(domain, problem)` pair of the benchmark folder.
#[derive(Clone, Debug)]
pub struct Instance {
    /// The domain folder's name.
    pub domain_name: String,
    /// The problem file's stem (`p01`).
    pub problem_name: String,
    /// Path of `domain.pddl`.
    pub domain_path: PathBuf,
    /// Path of the problem file.
    pub problem_path: PathBuf,
}

/// Every `<dir>/<domain>/p*.pddl` with its `<dir>/<domain>/domain.pddl`,
/// sorted by domain then problem. `domains` (lower case names) restricts
/// the domains; `max_problems` keeps the first N problems of each.
pub fn discover(
    dir: &Path,
    domains: Option<&[String]>,
    max_problems: Option<usize>,
) -> Result<Vec<Instance>, TaskError> {
    let mut res = Vec::new();
    for domain_dir in sorted_entries(dir)? {
        let domain_path = domain_dir.join("domain.pddl");
        if !domain_path.is_file() {
            continue;
        }
        let domain_name = file_name(&domain_dir);
        if let Some(wanted) = domains {
            if !wanted
                .iter()
                .any(|it| it.eq_ignore_ascii_case(&domain_name))
            {
                continue;
            }
        }
        let problems: Vec<PathBuf> = sorted_entries(&domain_dir)?
            .into_iter()
            .filter(|it| it.extension().is_some_and(|ext| ext == "pddl") && *it != domain_path)
            .take(max_problems.unwrap_or(usize::MAX))
            .collect();
        for problem_path in problems {
            res.push(Instance {
                domain_name: domain_name.clone(),
                problem_name: problem_path
                    .file_stem()
                    .map(|it| it.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                domain_path: domain_path.clone(),
                problem_path,
            });
        }
    }
    if let Some(wanted) = domains {
        for name in wanted {
            if !res
                .iter()
                .any(|it| it.domain_name.eq_ignore_ascii_case(name))
            {
                return Err(TaskError(format!(
                    "no domain `{name}` with problems under `{}`",
                    dir.display()
                )));
            }
        }
    }
    Ok(res)
}

/// The entries of `dir`, sorted by name.
pub fn sorted_entries(dir: &Path) -> Result<Vec<PathBuf>, TaskError> {
    let reader = std::fs::read_dir(dir).map_err(|err| TaskError::io("read folder", dir, err))?;
    let mut res: Vec<PathBuf> = reader
        .filter_map(|it| it.ok().map(|entry| entry.path()))
        .collect();
    res.sort();
    Ok(res)
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|it| it.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Reads and parses a domain and a problem; parse errors become one
/// message naming the first error.
pub fn load(
    domain_path: &Path,
    problem_path: &Path,
) -> Result<(ast::Domain, ast::Problem), TaskError> {
    let domain_text = read(domain_path)?;
    let problem_text = read(problem_path)?;
    let domain = pddl_parse::parse_domain(&domain_text, FileId(0));
    if let Some(error) = domain.diagnostics.iter().find(|it| it.is_error()) {
        return Err(TaskError(format!(
            "{}: {}",
            domain_path.display(),
            error.message
        )));
    }
    let problem = pddl_parse::parse_problem(&problem_text, FileId(1));
    if let Some(error) = problem.diagnostics.iter().find(|it| it.is_error()) {
        return Err(TaskError(format!(
            "{}: {}",
            problem_path.display(),
            error.message
        )));
    }
    Ok((domain.tree, problem.tree))
}

/// The file's text.
pub fn read(path: &Path) -> Result<String, TaskError> {
    std::fs::read_to_string(path).map_err(|err| TaskError::io("read", path, err))
}
