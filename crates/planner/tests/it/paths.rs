//! Where the corpus and the shared benchmarks are. Only `std`, so the
//! planner's own unit tests include this file too (`#[path]`).

use std::path::PathBuf;

/// `<workspace>/../shared/benchmarks/numeric` (or one level further up,
/// for git worktrees kept in a sibling folder), if present.
pub fn benchmark_dir() -> Option<PathBuf> {
    let candidates = [
        "../shared/benchmarks/numeric",
        "../../shared/benchmarks/numeric",
    ];
    let found = candidates
        .iter()
        .map(|it| workspace_root().join(it))
        .find(|it| it.is_dir());
    if found.is_none() {
        eprintln!("skipping: ../shared/benchmarks/numeric is absent");
    }
    found
}

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The corpus's problems (`p*.pddl`) grouped under their domain folder,
/// both sorted; `None` (with a notice) when `corpus/` is absent.
pub fn corpus_problems() -> Option<Vec<(PathBuf, Vec<PathBuf>)>> {
    let dir = workspace_root().join("corpus");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        eprintln!("skipping: {} is absent", dir.display());
        return None;
    };
    let mut domains: Vec<PathBuf> = entries
        .filter_map(|it| it.ok())
        .map(|it| it.path())
        .filter(|it| it.join("domain.pddl").is_file())
        .collect();
    domains.sort();
    let res = domains
        .into_iter()
        .map(|domain_dir| {
            let mut problems: Vec<PathBuf> = std::fs::read_dir(&domain_dir)
                .expect("readable")
                .filter_map(|it| it.ok())
                .map(|it| it.path())
                .filter(|it| {
                    let name = it.file_name().and_then(|n| n.to_str()).unwrap_or("");
                    name.starts_with('p') && name.ends_with(".pddl")
                })
                .collect();
            problems.sort();
            (domain_dir, problems)
        })
        .collect();
    Some(res)
}

/// `<workspace>/../shared/benchmarks/<folder>` if present, else a notice.
pub fn shared_benchmarks(folder: &str) -> Option<PathBuf> {
    let found = ["../shared/benchmarks", "../../shared/benchmarks"]
        .iter()
        .map(|it| workspace_root().join(it).join(folder))
        .find(|it| it.is_dir());
    if found.is_none() {
        eprintln!("skipping: ../shared/benchmarks/{folder} is absent");
    }
    found
}
