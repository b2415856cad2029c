//! `cargo xtask bench parse`: `pddl-parse` (parse, then check) beside the
//! `pddl` crate 0.2.0 on every `.pddl` file of the benchmark folder and of
//! `corpus/`, in the same run.
//!
//! Each measurement repeats the parse until at least `--min-ms` have
//! passed (and at least three times) and reports the time of one
//! iteration. A problem is checked against the `domain.pddl` of its
//! folder, which is parsed outside the timed loop. The whole-folder time
//! is measured separately: every benchmark file parsed and checked once,
//! back to back, the best of several passes.

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use pddl_parse::{ast, FileId};

use crate::instance;
use crate::table::markdown;
use crate::TaskError;

/// Flags of `bench parse`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The benchmark folder (default: <workspace>/../shared/benchmarks/numeric).
    #[arg(long)]
    benchmarks: Option<PathBuf>,
    /// Minimum measuring time per file and parser, milliseconds.
    #[arg(long, default_value_t = 50)]
    min_ms: u64,
}

/// One file to measure.
struct Sample {
    /// Shown in the table: path relative to the folder it was found in.
    label: String,
    text: String,
    kind: Kind,
    /// The domain a problem is checked against.
    domain: Option<ast::Domain>,
    /// Whether it belongs to the shared benchmark folder (for the total).
    in_benchmarks: bool,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Domain,
    Problem,
}

/// One table row.
struct Measured {
    ours: Duration,
    ours_errors: usize,
    peer: Option<Duration>,
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), TaskError> {
    let min_time = Duration::from_millis(args.min_ms.max(1));
    let mut samples = Vec::new();
    match crate::benchmarks_dir(args.benchmarks.clone()) {
        Ok(dir) => collect(&dir, &dir, true, &mut samples)?,
        Err(err) => eprintln!("note: {err}; measuring corpus/ only"),
    }
    let corpus = crate::workspace_root().join("corpus");
    if corpus.is_dir() {
        collect(
            &corpus,
            corpus.parent().unwrap_or(&corpus),
            false,
            &mut samples,
        )?;
    }
    if samples.is_empty() {
        return Err(TaskError("no .pddl files to parse".to_string()));
    }
    eprintln!(
        "{} files, at least {} ms per file and parser",
        samples.len(),
        min_time.as_millis()
    );

    let header: Vec<String> = [
        "file",
        "KiB",
        "ours MB/s",
        "ours errors",
        "pddl 0.2.0 MB/s",
        "ours/pddl speed",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    let (mut bytes_all, mut ours_all) = (0usize, Duration::ZERO);
    let (mut bytes_both, mut ours_both, mut peer_both) = (0usize, Duration::ZERO, Duration::ZERO);
    let (mut n_rejected, mut n_slower) = (0usize, 0usize);
    for sample in &samples {
        let measured = measure(sample, min_time);
        let bytes = sample.text.len();
        bytes_all += bytes;
        ours_all += measured.ours;
        let ours_speed = mb_per_s(bytes, measured.ours);
        let (peer_cell, ratio_cell) = match measured.peer {
            Some(peer) => {
                bytes_both += bytes;
                ours_both += measured.ours;
                peer_both += peer;
                let peer_speed = mb_per_s(bytes, peer);
                if ours_speed < peer_speed {
                    n_slower += 1;
                }
                (
                    format!("{peer_speed:.1}"),
                    format!("{:.2}", ours_speed / peer_speed),
                )
            }
            None => {
                n_rejected += 1;
                ("rejected".to_string(), "-".to_string())
            }
        };
        rows.push(vec![
            sample.label.clone(),
            format!("{:.1}", bytes as f64 / 1024.0),
            format!("{ours_speed:.1}"),
            measured.ours_errors.to_string(),
            peer_cell,
            ratio_cell,
        ]);
    }
    rows.push(vec![
        "**total**".to_string(),
        format!("{:.1}", bytes_all as f64 / 1024.0),
        format!("{:.1}", mb_per_s(bytes_all, ours_all)),
        rows.iter()
            .map(|it| it[3].parse::<usize>().unwrap_or(0))
            .sum::<usize>()
            .to_string(),
        format!("{} rejected", n_rejected),
        "-".to_string(),
    ]);
    rows.push(vec![
        "**files both parse**".to_string(),
        format!("{:.1}", bytes_both as f64 / 1024.0),
        format!("{:.1}", mb_per_s(bytes_both, ours_both)),
        "-".to_string(),
        format!("{:.1}", mb_per_s(bytes_both, peer_both)),
        if peer_both.is_zero() {
            "-".to_string()
        } else {
            format!("{:.2}", peer_both.as_secs_f64() / ours_both.as_secs_f64())
        },
    ]);

    let (folder_bytes, folder_files, folder_time) = whole_folder(&samples);
    let mut res = String::from("## Parse benchmark (parse + check)\n\n");
    res.push_str(&markdown(&header, &rows));
    let _ = writeln!(
        res,
        "\n{n_rejected} of {} files rejected by `pddl` 0.2.0; ours slower on {n_slower} of the files both parse.",
        samples.len()
    );
    if folder_files > 0 {
        let _ = writeln!(
            res,
            "Whole benchmark folder: {folder_files} files, {:.2} MB parsed and checked in {:.4} s (best of 5 passes, {:.1} MB/s).",
            folder_bytes as f64 / 1e6,
            folder_time.as_secs_f64(),
            mb_per_s(folder_bytes, folder_time)
        );
    }
    println!("{res}");
    let out_dir = crate::workspace_root().join("target/bench");
    let path = out_dir.join(format!("parse-{}.md", crate::timestamp()));
    std::fs::create_dir_all(&out_dir).map_err(|err| TaskError::io("create", &out_dir, err))?;
    std::fs::write(&path, &res).map_err(|err| TaskError::io("write", &path, err))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Every `.pddl` under `dir`, recursively, sorted; labels relative to `base`.
fn collect(
    dir: &Path,
    base: &Path,
    in_benchmarks: bool,
    out: &mut Vec<Sample>,
) -> Result<(), TaskError> {
    let entries = instance::sorted_entries(dir)?;
    // The folder's domain first, so its problems can be checked against it.
    let domain_path = dir.join("domain.pddl");
    let folder_domain = if domain_path.is_file() {
        let text = instance::read(&domain_path)?;
        Some(pddl_parse::parse_domain(&text, FileId(0)).tree)
    } else {
        None
    };
    for path in &entries {
        if path.is_dir() {
            collect(path, base, in_benchmarks, out)?;
            continue;
        }
        if path.extension().is_none_or(|it| it != "pddl") {
            continue;
        }
        let text = instance::read(path)?;
        let kind = match pddl_parse::parse_file(&text, FileId(0)).tree {
            Some(ast::PddlFile::Domain(_)) => Kind::Domain,
            Some(ast::PddlFile::Problem(_)) => Kind::Problem,
            None => {
                eprintln!(
                    "note: `{}` is neither a domain nor a problem; skipped",
                    path.display()
                );
                continue;
            }
        };
        out.push(Sample {
            label: path
                .strip_prefix(base)
                .unwrap_or(path)
                .display()
                .to_string(),
            text,
            kind,
            domain: if kind == Kind::Problem {
                folder_domain.clone()
            } else {
                None
            },
            in_benchmarks,
        });
    }
    Ok(())
}

fn measure(sample: &Sample, min_time: Duration) -> Measured {
    let ours_errors = ours_once(sample);
    let ours = per_iteration(min_time, || {
        black_box(ours_once(black_box(sample)));
    });
    let peer = peer_once(sample).then(|| {
        per_iteration(min_time, || {
            black_box(peer_once(black_box(sample)));
        })
    });
    Measured {
        ours,
        ours_errors,
        peer,
    }
}

/// Parses and checks with `pddl-parse`; returns the number of errors.
fn ours_once(sample: &Sample) -> usize {
    match sample.kind {
        Kind::Domain => {
            let parse = pddl_parse::parse_domain(&sample.text, FileId(0));
            let checked = pddl_parse::check_domain(&parse.tree);
            count_errors(&parse.diagnostics) + count_errors(&checked)
        }
        Kind::Problem => {
            let parse = pddl_parse::parse_problem(&sample.text, FileId(1));
            let checked = match &sample.domain {
                Some(domain) => pddl_parse::check_problem(domain, &parse.tree),
                None => Vec::new(),
            };
            count_errors(&parse.diagnostics) + count_errors(&checked)
        }
    }
}

fn count_errors(diagnostics: &[pddl_parse::Diagnostic]) -> usize {
    diagnostics.iter().filter(|it| it.is_error()).count()
}

/// Parses with the `pddl` crate; `false` when it rejects the file.
fn peer_once(sample: &Sample) -> bool {
    use pddl::Parser as _;
    match sample.kind {
        Kind::Domain => pddl::Domain::from_str(&sample.text).is_ok(),
        Kind::Problem => pddl::Problem::from_str(&sample.text).is_ok(),
    }
}

/// Time of one call of `work`, repeated for at least `min_time` and three
/// calls.
fn per_iteration(min_time: Duration, mut work: impl FnMut()) -> Duration {
    let start = Instant::now();
    let mut n_iterations = 0u32;
    while n_iterations < 3 || start.elapsed() < min_time {
        work();
        n_iterations += 1;
    }
    start.elapsed() / n_iterations
}

/// Every benchmark file parsed and checked once, back to back; the best of
/// five passes. Returns (bytes, files, time).
fn whole_folder(samples: &[Sample]) -> (usize, usize, Duration) {
    let folder: Vec<&Sample> = samples.iter().filter(|it| it.in_benchmarks).collect();
    let bytes = folder.iter().map(|it| it.text.len()).sum();
    let best = (0..5)
        .map(|_| {
            let start = Instant::now();
            for sample in &folder {
                black_box(ours_once(black_box(sample)));
            }
            start.elapsed()
        })
        .min()
        .unwrap_or_default();
    (bytes, folder.len(), best)
}

fn mb_per_s(bytes: usize, time: Duration) -> f64 {
    if time.is_zero() {
        return f64::INFINITY;
    }
    bytes as f64 / 1e6 / time.as_secs_f64()
}
