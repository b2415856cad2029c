//! What every command must do with a mutant, judged through the binary.
//!
//! The input verdict is the checker's: `check` exit 1 means every other
//! command that reads the files exits 1 with the same errors (the set of
//! `error[code]` headers with their `file:line:col`), and `check` exit 0
//! means none of them refuses the input. Whatever the verdict, no command
//! panics, hangs or exits outside the README's table, and a plan that
//! `plan` prints is one `validate` accepts.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The README's exit codes; anything else is a failure of its own.
pub const EXIT_TABLE: [i32; 8] = [0, 1, 2, 3, 4, 5, 6, 7];

/// The exit codes of `plan` on an input `check` accepts: a plan, proved
/// unsolvable, timeout, memory limit, unsupported construct.
pub const PLAN_OUTCOMES: [i32; 5] = [0, 3, 4, 5, 6];

/// How the binary is run.
#[derive(Clone, Debug)]
pub struct Oracle {
    /// The `pddl-refine` binary.
    pub binary: PathBuf,
    /// `plan --timeout`, seconds.
    pub plan_timeout: f64,
    /// `plan --memory-limit`, MB: a mutant that duplicates a parameter
    /// list can ground into gigabytes, and the machine is shared.
    pub plan_memory_mb: u64,
    /// Wall-clock limit of every child; one killed there is a hang.
    pub wall_limit: Duration,
    /// `plan --format` values, one per mutant in turn (empty: the
    /// default format): `validate` must read back every format `plan`
    /// writes.
    pub plan_formats: Vec<String>,
}

/// How a child ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// It exited with this code.
    Exited(i32),
    /// A signal ended it.
    Signalled(i32),
    /// It was still running at the wall-clock limit and was killed.
    Hung,
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            End::Exited(code) => write!(f, "exit {code}"),
            End::Signalled(signal) => write!(f, "signal {signal}"),
            End::Hung => f.write_str("killed at the wall-clock limit"),
        }
    }
}

/// One command run on a mutant.
#[derive(Clone, Debug)]
pub struct Run {
    /// The arguments after the binary.
    pub args: Vec<String>,
    /// How it ended.
    pub end: End,
    /// How long it took.
    pub wall: Duration,
    /// What it printed (lossily decoded, at most [`KEEP_BYTES`]).
    pub stdout: String,
    /// What it printed on stderr.
    pub stderr: String,
}

impl Run {
    /// The exit code, if it exited.
    pub fn code(&self) -> Option<i32> {
        match self.end {
            End::Exited(code) => Some(code),
            _ => None,
        }
    }

    /// The error diagnostics it printed, as `error[code] file:line:col`
    /// (`error[code]` alone when unlocated, `error: message` for an error
    /// without a code).
    pub fn errors(&self) -> BTreeSet<String> {
        error_keys(&self.stderr)
    }
}

/// Output kept per stream: enough for any diagnostic list, and a bound on
/// memory when a mutant makes a command print its input back many times.
pub const KEEP_BYTES: usize = 1 << 20;

/// A property a mutant broke.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The class it is counted under in the summary (`panic`,
    /// `check=0, plan=1`, `invalid plan`, ...).
    pub kind: String,
    /// What was seen.
    pub detail: String,
}

/// Which of the summary's rows a failure kind counts under.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// Exit 101 or a panic message.
    Panic,
    /// Ended by a signal (a stack overflow aborts).
    Crash,
    /// Killed at the wall-clock limit.
    Hang,
    /// An exit code outside the README's table.
    ExitOutsideTable,
    /// `check` and another command judged the input differently.
    Disagreement,
    /// `validate` rejected a plan `plan` printed.
    InvalidPlan,
}

impl Failure {
    fn new(kind: impl Into<String>, detail: impl Into<String>) -> Failure {
        Failure {
            kind: kind.into(),
            detail: detail.into(),
        }
    }

    /// The summary row this failure counts under.
    pub fn class(&self) -> Class {
        match self.kind.as_str() {
            "panic" => Class::Panic,
            "crash" => Class::Crash,
            "hang" => Class::Hang,
            "exit outside the table" => Class::ExitOutsideTable,
            it if it.starts_with("invalid plan") || it == "plan=0 without a plan file" => {
                Class::InvalidPlan
            }
            _ => Class::Disagreement,
        }
    }
}

/// Everything run on one mutant, and what it broke.
#[derive(Clone, Debug, Default)]
pub struct Judgement {
    /// The commands in the order they ran.
    pub runs: Vec<Run>,
    /// The broken properties; empty when the mutant passed.
    pub failures: Vec<Failure>,
}

impl Judgement {
    /// The kind of each broken property, in order.
    pub fn kinds(&self) -> Vec<&str> {
        self.failures.iter().map(|it| it.kind.as_str()).collect()
    }
}

impl Oracle {
    /// Runs every command on `domain.pddl` and `problem.pddl` in `dir`
    /// (relative names, so diagnostics of different commands name the same
    /// files) and judges them; mutant `index` gets the plan format of its
    /// turn. `plan.txt` and `empty-plan.txt` are written there.
    pub fn judge(&self, dir: &Path, index: u64) -> std::io::Result<Judgement> {
        const D: &str = "domain.pddl";
        const P: &str = "problem.pddl";
        std::fs::write(dir.join("empty-plan.txt"), b"")?;
        let timeout = self.plan_timeout.to_string();
        let memory = self.plan_memory_mb.to_string();
        let mut judgement = Judgement::default();
        let check = self.run(dir, &["check", D, P])?;
        let mut plan_args = vec![
            "plan",
            D,
            P,
            "--timeout",
            &timeout,
            "--memory-limit",
            &memory,
            "--plan-file",
            "plan.txt",
        ];
        let format = (!self.plan_formats.is_empty())
            .then(|| self.plan_formats[(index % self.plan_formats.len() as u64) as usize].as_str());
        if let Some(format) = format {
            plan_args.extend(["--format", format]);
        }
        let plan = self.run(dir, &plan_args)?;
        let attributes = self.run(dir, &["attributes", D, P])?;
        let validate_empty = self.run(dir, &["validate", D, P, "empty-plan.txt"])?;
        let planned = plan.code() == Some(0);
        let validate_plan = if planned && dir.join("plan.txt").is_file() {
            Some(self.run(dir, &["validate", D, P, "plan.txt"])?)
        } else {
            None
        };
        let mut all = vec![&check, &plan, &attributes, &validate_empty];
        all.extend(validate_plan.as_ref());
        for run in &all {
            judgement.failures.extend(safety(run));
        }
        if let Some(verdict @ (0 | 1)) = check.code() {
            let errors = check.errors();
            judgement
                .failures
                .extend(agreement(verdict, &errors, "plan", &plan, Reading::Always));
            judgement.failures.extend(agreement(
                verdict,
                &errors,
                "attributes",
                &attributes,
                Reading::Always,
            ));
            // `validate` exits 1 for an invalid plan as well; only its
            // diagnostics say that it refused the input.
            judgement.failures.extend(agreement(
                verdict,
                &errors,
                "validate",
                &validate_empty,
                Reading::WithDiagnostics,
            ));
            // Exit 7: the planner found a plan our validator rejects, and
            // `plan` caught it before printing; still a planner bug.
            if plan.code() == Some(7) {
                judgement.failures.push(Failure::new(
                    "invalid plan (caught by plan's own check, exit 7)",
                    first_lines(&format!("{}{}", plan.stdout, plan.stderr), 3),
                ));
            }
            if verdict == 0 && planned {
                match &validate_plan {
                    None => judgement.failures.push(Failure::new(
                        "plan=0 without a plan file",
                        "plan exited 0 but wrote no plan.txt",
                    )),
                    Some(run) if run.code() != Some(0) => judgement.failures.push(Failure::new(
                        match format {
                            Some(format) => format!("invalid plan (--format {format})"),
                            None => "invalid plan".to_string(),
                        },
                        format!(
                            "validate of the printed plan: {}: {}",
                            run.end,
                            first_lines(&format!("{}{}", run.stdout, run.stderr), 3)
                        ),
                    )),
                    Some(_) => {}
                }
            }
        } else if let Some(code) = check.code().filter(|it| EXIT_TABLE.contains(it)) {
            judgement.failures.push(Failure::new(
                format!("check={code}"),
                "check ends 0 (no error) or 1 (errors) on any input",
            ));
        }
        judgement.runs = all.into_iter().cloned().collect();
        Ok(judgement)
    }

    /// One child under the wall-clock limit. Not xtask's `run_limited`:
    /// that one measures peak memory through `wait4` (unsafe, allowed in
    /// xtask alone), which a verdict does not need, and this crate must
    /// not depend on xtask; polling `try_wait` costs at most 20 ms a run.
    fn run(&self, dir: &Path, args: &[&str]) -> std::io::Result<Run> {
        let mut command = Command::new(&self.binary);
        command
            .args(args)
            .current_dir(dir)
            .env("NO_COLOR", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        let start = Instant::now();
        let mut child = command.spawn().map_err(|err| {
            std::io::Error::new(
                err.kind(),
                format!("cannot run `{}`: {err}", self.binary.display()),
            )
        })?;
        // Both pipes are drained while the child runs, so a chatty child
        // never blocks on a full pipe and looks hung.
        let drain = |stream: Option<Box<dyn Read + Send>>| {
            std::thread::spawn(move || {
                let mut kept = Vec::new();
                if let Some(mut stream) = stream {
                    let mut buf = [0u8; 8192];
                    while let Ok(n @ 1..) = stream.read(&mut buf) {
                        let room = KEEP_BYTES.saturating_sub(kept.len());
                        kept.extend_from_slice(&buf[..n.min(room)]);
                    }
                }
                String::from_utf8_lossy(&kept).into_owned()
            })
        };
        let stdout = drain(child.stdout.take().map(|it| Box::new(it) as _));
        let stderr = drain(child.stderr.take().map(|it| Box::new(it) as _));
        let mut pause = Duration::from_millis(1);
        let end = loop {
            if let Some(status) = child.try_wait()? {
                use std::os::unix::process::ExitStatusExt;
                break match (status.code(), status.signal()) {
                    (Some(code), _) => End::Exited(code),
                    (None, Some(signal)) => End::Signalled(signal),
                    (None, None) => End::Exited(-1),
                };
            }
            if start.elapsed() >= self.wall_limit {
                let _ = child.kill();
                let _ = child.wait();
                break End::Hung;
            }
            std::thread::sleep(pause);
            pause = (pause * 2).min(Duration::from_millis(20));
        };
        let wall = start.elapsed();
        Ok(Run {
            args: args.iter().map(|it| it.to_string()).collect(),
            end,
            wall,
            stdout: stdout.join().unwrap_or_default(),
            stderr: stderr.join().unwrap_or_default(),
        })
    }
}

/// Whether an exit 1 of a command is a refusal of its input.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    /// Exit 1 always is (`plan`, `attributes`).
    Always,
    /// Only with error diagnostics (`validate`, where exit 1 is also an
    /// invalid plan).
    WithDiagnostics,
}

fn safety(run: &Run) -> Vec<Failure> {
    let name = &run.args[0];
    let mut res = Vec::new();
    let panicked =
        run.stderr.contains("panicked at") || run.stderr.contains("overflowed its stack");
    if run.code() == Some(101) || panicked {
        res.push(Failure::new(
            "panic",
            format!("{name}: {}: {}", run.end, first_lines(&run.stderr, 3)),
        ));
    }
    match run.end {
        End::Signalled(signal) if !panicked => res.push(Failure::new(
            "crash",
            format!("{name}: signal {signal}: {}", first_lines(&run.stderr, 3)),
        )),
        End::Hung => res.push(Failure::new(
            "hang",
            format!(
                "{name}: still running after {:.1} s",
                run.wall.as_secs_f64()
            ),
        )),
        End::Exited(code) if code != 101 && !EXIT_TABLE.contains(&code) => res.push(Failure::new(
            "exit outside the table",
            format!("{name}: exit {code}"),
        )),
        _ => {}
    }
    res
}

/// The input verdict of `other` against `check`'s (`verdict`, `errors`).
fn agreement(
    verdict: i32,
    errors: &BTreeSet<String>,
    name: &str,
    other: &Run,
    reading: Reading,
) -> Option<Failure> {
    let code = other.code()?;
    if !EXIT_TABLE.contains(&code) {
        return None;
    }
    let other_errors = other.errors();
    let refused = code == 1 && (reading == Reading::Always || !other_errors.is_empty());
    if verdict == 1 {
        if code != 1 {
            return Some(Failure::new(
                format!("check=1, {name}={code}"),
                format!("check: {}; {name}: {}", join(errors), said(other)),
            ));
        }
        if &other_errors != errors {
            let only_check: Vec<&String> = errors.difference(&other_errors).collect();
            let only_other: Vec<&String> = other_errors.difference(errors).collect();
            return Some(Failure::new(
                format!("check=1, {name}=1, other errors"),
                format!(
                    "only check: {}; only {name}: {}{}",
                    join(only_check),
                    join(only_other),
                    if other_errors.is_empty() {
                        format!(
                            " ({})",
                            first_lines(&format!("{}{}", other.stdout, other.stderr), 2)
                        )
                    } else {
                        String::new()
                    }
                ),
            ));
        }
        return None;
    }
    // `check` accepted the input.
    let allowed: &[i32] = match name {
        "plan" => &PLAN_OUTCOMES,
        _ => &[0, 1],
    };
    if refused || !allowed.contains(&code) {
        return Some(Failure::new(
            format!("check=0, {name}={code}"),
            format!("{name}: {}", said(other)),
        ));
    }
    None
}

/// What a run said, shortly: the headers of its error diagnostics, else
/// its first lines.
fn said(run: &Run) -> String {
    let headers: Vec<String> = run
        .stderr
        .lines()
        .filter(|it| it.starts_with("error"))
        .take(3)
        .map(|it| it.chars().take(200).collect())
        .collect();
    if headers.is_empty() {
        first_lines(&format!("{}{}", run.stdout, run.stderr), 2)
    } else {
        headers.join(" | ")
    }
}

/// `error[code] file:line:col` per error diagnostic of a rendered stream.
pub fn error_keys(stderr: &str) -> BTreeSet<String> {
    let mut res = BTreeSet::new();
    let mut lines = stderr.lines().peekable();
    while let Some(line) = lines.next() {
        if let Some(rest) = line.strip_prefix("error[") {
            let code = rest.split(']').next().unwrap_or_default();
            let mut location = None;
            // The primary location is the first `-->` before the next
            // diagnostic's header.
            while let Some(next) = lines.peek() {
                if next.starts_with("error") || next.starts_with("warning") {
                    break;
                }
                let next = lines.next().unwrap_or_default().trim_start();
                if let Some(at) = next.strip_prefix("--> ") {
                    location.get_or_insert_with(|| at.trim().to_string());
                }
            }
            res.insert(match location {
                Some(at) => format!("error[{code}] {at}"),
                None => format!("error[{code}]"),
            });
        } else if let Some(message) = line.strip_prefix("error: ") {
            res.insert(format!("error: {}", message.trim()));
        }
    }
    res
}

/// The first few keys, then how many more: a truncated domain makes
/// every name of the problem unknown.
fn join<'a>(items: impl IntoIterator<Item = &'a String>) -> String {
    const SHOWN: usize = 4;
    let items: Vec<&str> = items.into_iter().map(String::as_str).collect();
    match items.len() {
        0 => "(none)".to_string(),
        n if n <= SHOWN => items.join(", "),
        n => format!("{} and {} more", items[..SHOWN].join(", "), n - SHOWN),
    }
}

/// The first `n` non-empty lines, joined with ` | `, each at most 200
/// characters (a diagnostic may quote a 400-digit literal).
pub fn first_lines(text: &str, n: usize) -> String {
    let lines: Vec<String> = text
        .lines()
        .map(str::trim)
        .filter(|it| !it.is_empty())
        .take(n)
        .map(|it| it.chars().take(200).collect())
        .collect();
    if lines.is_empty() {
        "(nothing printed)".to_string()
    } else {
        lines.join(" | ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_keys_pair_each_header_with_its_primary_location() {
        let stderr = "\
error[unknown-predicate]: unknown predicate `p`
 --> problem.pddl:8:42
  |
8 |  (p o1)
  |   ^ not declared
  ::: domain.pddl:10:17
warning[unused]: x
 --> domain.pddl:1:1
error[cannot-plan]: no location
error: cannot read `x.pddl`
2 file(s) checked: 2 error(s), 1 warning(s)
";
        let keys: Vec<String> = error_keys(stderr).into_iter().collect();
        assert_eq!(
            keys,
            [
                "error: cannot read `x.pddl`",
                "error[cannot-plan]",
                "error[unknown-predicate] problem.pddl:8:42",
            ]
        );
    }

    fn run(args: &[&str], code: i32, stderr: &str) -> Run {
        Run {
            args: args.iter().map(|it| it.to_string()).collect(),
            end: End::Exited(code),
            wall: Duration::ZERO,
            stdout: String::new(),
            stderr: stderr.to_string(),
        }
    }

    #[test]
    fn validate_refusing_a_plan_is_not_refusing_the_input() {
        let none = BTreeSet::new();
        let goal = run(&["validate"], 1, "goal does not hold");
        assert_eq!(
            agreement(0, &none, "validate", &goal, Reading::WithDiagnostics),
            None
        );
        let refused = run(&["validate"], 1, "error[x]: y\n --> d.pddl:1:2\n");
        assert_eq!(
            agreement(0, &none, "validate", &refused, Reading::WithDiagnostics).map(|it| it.kind),
            Some("check=0, validate=1".to_string())
        );
    }

    #[test]
    fn the_same_errors_agree_and_others_do_not() {
        let stderr = "error[x]: y\n --> d.pddl:1:2\n";
        let errors = error_keys(stderr);
        let plan = run(&["plan"], 1, stderr);
        assert_eq!(agreement(1, &errors, "plan", &plan, Reading::Always), None);
        let other = run(&["plan"], 1, "error[cannot-plan]: z\n --> p.pddl:3:4\n");
        assert_eq!(
            agreement(1, &errors, "plan", &other, Reading::Always).map(|it| it.kind),
            Some("check=1, plan=1, other errors".to_string())
        );
        let planned = run(&["plan"], 0, "");
        assert_eq!(
            agreement(1, &errors, "plan", &planned, Reading::Always).map(|it| it.kind),
            Some("check=1, plan=0".to_string())
        );
    }

    #[test]
    fn panics_hangs_and_odd_exits_are_failures() {
        let kinds = |run: Run| {
            safety(&run)
                .into_iter()
                .map(|it| it.kind)
                .collect::<Vec<_>>()
        };
        assert_eq!(
            kinds(run(&["plan"], 101, "thread 'main' panicked at x")),
            ["panic"]
        );
        assert_eq!(kinds(run(&["plan"], 8, "")), ["exit outside the table"]);
        let mut hung = run(&["plan"], 0, "");
        hung.end = End::Hung;
        assert_eq!(kinds(hung), ["hang"]);
        assert!(kinds(run(&["plan"], 4, "")).is_empty());
    }
}
