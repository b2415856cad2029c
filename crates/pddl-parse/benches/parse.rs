//! Parse speed over the shared benchmark corpus, beside the `pddl` crate.
//!
//! `cargo bench -p pddl-parse --bench parse` prints MB/s per file for our
//! parser (parse only, and parse plus check) and for `pddl` 0.2 parsing the
//! same text, then totals. Files `pddl` rejects are marked. Plain
//! `std::time`, best of a few runs; no statistics, no assertions.
use pddl_parse::{check_domain, check_problem, parse_file, Domain, FileId, PddlFile};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const RUNS: usize = 5;

fn benchmark_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("PDDL_BENCHMARKS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/numeric"),
        PathBuf::from,
    );
    dir.is_dir().then_some(dir)
}

fn pddl_files(dir: &Path) -> Vec<PathBuf> {
    let mut res = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&folder) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|it| it == "pddl") {
                res.push(path);
            }
        }
    }
    res.sort();
    res
}

fn best_of(mut run: impl FnMut()) -> Duration {
    (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn mb_per_s(bytes: usize, time: Duration) -> f64 {
    bytes as f64 / 1e6 / time.as_secs_f64().max(1e-9)
}

fn main() {
    let Some(dir) = benchmark_dir() else {
        eprintln!("benchmark folder not found; set PDDL_BENCHMARKS");
        return;
    };
    let files = pddl_files(&dir);
    let texts: Vec<(String, String)> = files
        .iter()
        .filter_map(|path| {
            let text = std::fs::read_to_string(path).ok()?;
            let name = path
                .strip_prefix(&dir)
                .unwrap_or(path)
                .display()
                .to_string();
            Some((name, text))
        })
        .collect();
    println!(
        "{:<40} {:>8} {:>10} {:>12} {:>10} {:>7}",
        "file", "KB", "ours MB/s", "+check MB/s", "pddl MB/s", "ratio"
    );
    let (mut total_bytes, mut total_ours, mut total_checked) =
        (0usize, Duration::ZERO, Duration::ZERO);
    let (mut both_bytes, mut both_ours, mut both_pddl) = (0usize, Duration::ZERO, Duration::ZERO);
    let (mut n_rejected, mut n_slower) = (0usize, 0usize);
    let mut domain: Option<Domain> = None;
    for (name, text) in &texts {
        let parse = parse_file(text, FileId(0));
        if parse.has_errors() {
            println!("{name}: our parser reports errors");
        }
        if let Some(PddlFile::Domain(parsed)) = &parse.tree {
            domain = Some(parsed.clone());
        }
        let ours = best_of(|| {
            std::hint::black_box(parse_file(text, FileId(0)));
        });
        let checked = best_of(|| {
            let parse = parse_file(text, FileId(0));
            let diagnostics = match (&parse.tree, &domain) {
                (Some(PddlFile::Domain(it)), _) => check_domain(it),
                (Some(PddlFile::Problem(it)), Some(domain)) => check_problem(domain, it),
                _ => Vec::new(),
            };
            std::hint::black_box(diagnostics);
        });
        let accepted = <pddl::PddlFile as pddl::Parser>::from_str(text).is_ok();
        let theirs = best_of(|| {
            let _ = std::hint::black_box(<pddl::PddlFile as pddl::Parser>::from_str(text));
        });
        total_bytes += text.len();
        total_ours += ours;
        total_checked += checked;
        let (theirs_text, ratio_text) = if accepted {
            both_bytes += text.len();
            both_ours += ours;
            both_pddl += theirs;
            if ours > theirs {
                n_slower += 1;
            }
            (
                format!("{:.1}", mb_per_s(text.len(), theirs)),
                format!(
                    "{:.2}x",
                    theirs.as_secs_f64() / ours.as_secs_f64().max(1e-9)
                ),
            )
        } else {
            n_rejected += 1;
            ("rejected".to_owned(), "-".to_owned())
        };
        println!(
            "{name:<40} {:>8.1} {:>10.1} {:>12.1} {theirs_text:>10} {ratio_text:>7}",
            text.len() as f64 / 1e3,
            mb_per_s(text.len(), ours),
            mb_per_s(text.len(), checked),
        );
    }
    println!();
    println!(
        "all {} files, {:.2} MB: parse {:.3} s ({:.1} MB/s), parse+check {:.3} s ({:.1} MB/s)",
        texts.len(),
        total_bytes as f64 / 1e6,
        total_ours.as_secs_f64(),
        mb_per_s(total_bytes, total_ours),
        total_checked.as_secs_f64(),
        mb_per_s(total_bytes, total_checked),
    );
    println!(
        "files both parse: {} ({:.2} MB): ours {:.1} MB/s, pddl {:.1} MB/s, ratio {:.2}x; pddl rejects {n_rejected}; ours slower on {n_slower}",
        texts.len() - n_rejected,
        both_bytes as f64 / 1e6,
        mb_per_s(both_bytes, both_ours),
        mb_per_s(both_bytes, both_pddl),
        both_pddl.as_secs_f64() / both_ours.as_secs_f64().max(1e-9),
    );
}
