//! The benchmark folders' layout: which domain file goes with which
//! problem. `cargo xtask bench planner` pairs its instances with
//! [`pairs_in_folder`] too, so the fuzzer mutates exactly the tasks the
//! benchmark runs.

use std::io;
use std::path::{Path, PathBuf};

/// The benchmark sets the fuzzer draws from, under `shared/benchmarks`.
pub const SETS: [&str; 3] = ["numeric", "classical", "temporal"];

/// One domain and problem file that belong together.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SeedPair {
    /// The benchmark set (`numeric`).
    pub set: String,
    /// The domain folder's name.
    pub domain_name: String,
    /// The problem file's stem.
    pub problem_name: String,
    /// The domain file.
    pub domain_path: PathBuf,
    /// The problem file.
    pub problem_path: PathBuf,
}

impl SeedPair {
    /// `set/domain/problem`.
    pub fn label(&self) -> String {
        format!("{}/{}/{}", self.set, self.domain_name, self.problem_name)
    }
}

/// The `(domain, problem)` files of one domain folder, sorted by problem.
/// A problem's domain is `domain-<problem file name>` beside it when that
/// exists (classical IPC folders where each problem has its own), else
/// `domain.pddl` beside it; files whose name starts with `domain` are
/// never problems, and a problem with neither domain file is left out.
pub fn pairs_in_folder(domain_dir: &Path) -> io::Result<Vec<(PathBuf, PathBuf)>> {
    let shared_domain = domain_dir.join("domain.pddl");
    let res = sorted_entries(domain_dir)?
        .into_iter()
        .filter(|it| {
            it.is_file()
                && it.extension().is_some_and(|ext| ext == "pddl")
                && !file_name(it).to_ascii_lowercase().starts_with("domain")
        })
        .filter_map(|problem_path| {
            let own_domain = domain_dir.join(format!("domain-{}", file_name(&problem_path)));
            if own_domain.is_file() {
                Some((own_domain, problem_path))
            } else if shared_domain.is_file() {
                Some((shared_domain.clone(), problem_path))
            } else {
                None
            }
        })
        .collect();
    Ok(res)
}

/// Every pair of `<benchmarks>/<set>/<domain>/` for each of `sets` that
/// exists, sorted by set (in the order given), domain and problem; pairs
/// where either file is larger than `max_bytes` are left out (a test's
/// budget cannot afford planning for the largest tasks).
pub fn discover(
    benchmarks: &Path,
    sets: &[&str],
    max_bytes: Option<u64>,
) -> io::Result<Vec<SeedPair>> {
    let small = |path: &Path| {
        max_bytes.is_none_or(|max| std::fs::metadata(path).is_ok_and(|it| it.len() <= max))
    };
    let mut res = Vec::new();
    for set in sets {
        let set_dir = benchmarks.join(set);
        if !set_dir.is_dir() {
            continue;
        }
        for domain_dir in sorted_entries(&set_dir)? {
            if !domain_dir.is_dir() {
                continue;
            }
            for (domain_path, problem_path) in pairs_in_folder(&domain_dir)? {
                if !small(&domain_path) || !small(&problem_path) {
                    continue;
                }
                res.push(SeedPair {
                    set: set.to_string(),
                    domain_name: file_name(&domain_dir),
                    problem_name: problem_path
                        .file_stem()
                        .map(|it| it.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                    domain_path,
                    problem_path,
                });
            }
        }
    }
    Ok(res)
}

/// The entries of `dir`, sorted by name.
pub fn sorted_entries(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut res: Vec<PathBuf> = std::fs::read_dir(dir)?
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
