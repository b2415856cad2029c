//! Benchmark instances: finding them in a folder and loading their ASTs.

use std::path::{Path, PathBuf};

use pddl_parse::{ast, FileId};

use crate::TaskError;

/// One `(domain, problem)` pair of the benchmark folder.
#[derive(Clone, Debug)]
pub struct Instance {
    /// The benchmark set (`numeric`, `classical`) it belongs to.
    pub set: String,
    /// The domain folder's name.
    pub domain_name: String,
    /// The problem file's stem (`p01`).
    pub problem_name: String,
    /// Path of `domain.pddl`, or of the problem's own `domain-<problem>.pddl`.
    pub domain_path: PathBuf,
    /// Path of the problem file.
    pub problem_path: PathBuf,
}

/// Every problem `<dir>/<domain>/*.pddl` with its domain, sorted by domain
/// then problem; `set` names the set in each instance. The pairing rule is
/// `pddl_fuzz::seeds::pairs_in_folder`'s (the fuzzer mutates the same
/// pairs): a problem's domain is `domain-<problem file name>` beside it
/// when that exists, else `domain.pddl` beside it. `domains` (lower case names)
/// restricts the domains; `max_problems` keeps the first N problems of each.
pub fn discover(
    set: &str,
    dir: &Path,
    domains: Option<&[String]>,
    max_problems: Option<usize>,
) -> Result<Vec<Instance>, TaskError> {
    let mut res = Vec::new();
    for domain_dir in sorted_entries(dir)? {
        if !domain_dir.is_dir() {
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
        let problems: Vec<(PathBuf, PathBuf)> = pddl_fuzz::seeds::pairs_in_folder(&domain_dir)
            .map_err(|err| TaskError::io("read folder", &domain_dir, err))?
            .into_iter()
            .take(max_problems.unwrap_or(usize::MAX))
            .collect();
        for (domain_path, problem_path) in problems {
            res.push(Instance {
                set: set.to_string(),
                domain_name: domain_name.clone(),
                problem_name: problem_path
                    .file_stem()
                    .map(|it| it.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                domain_path,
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
    pddl_fuzz::seeds::sorted_entries(dir).map_err(|err| TaskError::io("read folder", dir, err))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_problem_with_its_own_domain_file_uses_it() {
        let dir = std::env::temp_dir().join(format!("xtask-discover-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let own = dir.join("airport");
        let shared = dir.join("gripper");
        std::fs::create_dir_all(&own).unwrap();
        std::fs::create_dir_all(&shared).unwrap();
        for path in [
            own.join("domain-p03-a.pddl"),
            own.join("p03-a.pddl"),
            own.join("domain-p04-b.pddl"),
            own.join("p04-b.pddl"),
            shared.join("domain.pddl"),
            shared.join("prob03.pddl"),
            shared.join("prob04.pddl"),
        ] {
            std::fs::write(path, "").unwrap();
        }
        std::fs::write(shared.join("SOURCES.md"), "").unwrap();
        let found = discover("classical", &dir, None, None).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        let names: Vec<(String, String, String)> = found
            .iter()
            .map(|it| {
                (
                    it.domain_name.clone(),
                    it.problem_name.clone(),
                    file_name(&it.domain_path),
                )
            })
            .collect();
        let expected = [
            ("airport", "p03-a", "domain-p03-a.pddl"),
            ("airport", "p04-b", "domain-p04-b.pddl"),
            ("gripper", "prob03", "domain.pddl"),
            ("gripper", "prob04", "domain.pddl"),
        ];
        assert_eq!(
            names,
            expected
                .iter()
                .map(|(a, b, c)| (a.to_string(), b.to_string(), c.to_string()))
                .collect::<Vec<_>>()
        );
        assert!(found.iter().all(|it| it.set == "classical"));
    }
}
