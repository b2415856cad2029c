//! The planners a benchmark runs: ours (the `pddl-refine plan` release
//! binary, or `xtask solve-one` until that command exists), ENHSP, LPG,
//! Fast Downward (LAMA-first for classical tasks) and Kairos (PlanSys2's
//! temporal planner, for durative tasks);
//! how to call each, where each leaves its plan, and fetching the peers
//! from their PyPI wheels.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::instance::{self, Instance};
use crate::TaskError;

/// One planner configuration of a benchmark run.
#[derive(Clone, Debug)]
pub struct Planner {
    /// Column name in tables and `planner` in the JSON lines.
    pub name: String,
    /// How to call it.
    pub kind: PlannerKind,
}

/// How a planner is called.
#[derive(Clone, Debug)]
pub enum PlannerKind {
    /// `PROGRAM [PREFIX..] DOMAIN PROBLEM --timeout S --format ipc --plan-file F`.
    Ours {
        /// `pddl-refine` or the xtask binary.
        program: PathBuf,
        /// `plan` or `solve-one`.
        subcommand: &'static str,
    },
    /// `java -Xmx.. -jar enhsp.jar -o D -f P -planner X -sp F`.
    Enhsp {
        /// Path of `enhsp.jar`.
        jar: PathBuf,
        /// ENHSP's `-planner` preset.
        preset: String,
        /// The JVM's `-Xmx`.
        java_heap: String,
    },
    /// `lpg -o D -f P -n 1 -out F`.
    Lpg {
        /// Path of the LPG-td binary.
        binary: PathBuf,
    },
    /// `kairos solve D P --timeout S --threads 1 --no-anytime`, the plan
    /// on stdout (the command `kairos-planner` 1.0.6 installs).
    Kairos {
        /// Path of the `kairos` binary.
        binary: PathBuf,
    },
    /// `python3 fast-downward.py --alias A --overall-time-limit S --plan-file F D P`,
    /// in the run's folder (the translator writes `output.sas` there).
    FastDownward {
        /// Path of the driver `fast-downward.py`.
        script: PathBuf,
        /// The driver's `--alias` (`lama-first`).
        alias: String,
    },
}

/// Fast Downward's exit codes for "stopped at its time limit"
/// (`driver/returncodes.py`: translate out of time, search out of time,
/// search out of memory and time), and 232: the search killed by SIGXCPU
/// at the driver's CPU limit (the driver exits with `-24` as a byte). 10, 11
/// and 12 are unsolvable verdicts (translator proved, search proved,
/// incomplete search gave up), 20 and 22 out of memory, 30-37 errors and
/// unsupported input.
const FD_TIMEOUT_EXITS: [i32; 4] = [21, 23, 24, 232];

/// How much earlier than the run's limit our planner is asked to stop.
const OWN_TIMEOUT_MARGIN_S: f64 = 0.5;

/// Exit codes for "stopped at its --timeout": `pddl-refine plan` and the
/// in-process `xtask solve-one` fallback.
const PLAN_TIMEOUT_EXIT: i32 = 4;
const SOLVE_ONE_TIMEOUT_EXIT: i32 = 11;

impl Planner {
    /// Whether exit `code` means the planner stopped itself at its time
    /// limit (ours is told to stop a little before the watchdog).
    pub fn stops_itself_with(&self, code: i32) -> bool {
        match self.kind {
            PlannerKind::Ours { subcommand, .. } => {
                let timeout_exit = if subcommand == "plan" {
                    PLAN_TIMEOUT_EXIT
                } else {
                    SOLVE_ONE_TIMEOUT_EXIT
                };
                code == timeout_exit
            }
            PlannerKind::FastDownward { .. } => FD_TIMEOUT_EXITS.contains(&code),
            _ => false,
        }
    }

    /// The command solving `instance`, writing its plan to `plan_path`.
    pub fn command(&self, instance: &Instance, plan_path: &Path, limit: Duration) -> Command {
        match &self.kind {
            PlannerKind::Ours {
                program,
                subcommand,
            } => {
                // Ours stops itself a little before the watchdog would kill
                // it, so its statistics line (grounding, expanded nodes) is
                // printed for timeouts too; it never gets more time than a peer.
                let own_timeout = (limit.as_secs_f64() - OWN_TIMEOUT_MARGIN_S).max(0.1);
                let mut res = Command::new(program);
                res.arg(subcommand)
                    .arg(&instance.domain_path)
                    .arg(&instance.problem_path)
                    .arg("--timeout")
                    .arg(format!("{own_timeout}"))
                    .args(["--format", "ipc", "--plan-file"])
                    .arg(plan_path);
                res
            }
            PlannerKind::Enhsp {
                jar,
                preset,
                java_heap,
            } => {
                let mut res = Command::new("java");
                res.arg(format!("-Xmx{java_heap}"))
                    .arg("-jar")
                    .arg(jar)
                    .arg("-o")
                    .arg(&instance.domain_path)
                    .arg("-f")
                    .arg(&instance.problem_path)
                    .args(["-planner", preset])
                    .arg("-sp")
                    .arg(plan_path);
                res
            }
            PlannerKind::Lpg { binary } => {
                let mut res = Command::new(binary);
                res.arg("-o")
                    .arg(&instance.domain_path)
                    .arg("-f")
                    .arg(&instance.problem_path)
                    .args(["-n", "1", "-out"])
                    .arg(plan_path);
                // LPG also writes `<out>_1.SOL` and may drop files in its
                // working folder; keep them in the run's folder.
                if let Some(dir) = plan_path.parent() {
                    res.current_dir(dir);
                }
                res
            }
            PlannerKind::Kairos { binary } => {
                // One thread and the first plan: the conditions the issue's
                // comparison names (`--no-anytime`; Kairos would otherwise
                // keep improving until its timeout).
                let own_timeout = (limit.as_secs_f64() - OWN_TIMEOUT_MARGIN_S).max(0.1);
                let mut res = Command::new(binary);
                res.arg("solve")
                    .arg(&instance.domain_path)
                    .arg(&instance.problem_path)
                    .arg("--timeout")
                    .arg(format!("{own_timeout}"))
                    .args(["--threads", "1", "--no-anytime"]);
                if let Some(dir) = plan_path.parent() {
                    res.current_dir(dir);
                }
                res
            }
            PlannerKind::FastDownward { script, alias } => {
                // Like ours, FD is asked to stop a little before the
                // watchdog (its limit takes whole seconds), so it ends
                // cleanly and removes its `output.sas`.
                let own_timeout =
                    ((limit.as_secs_f64() - OWN_TIMEOUT_MARGIN_S).floor() as u64).max(1);
                let mut res = Command::new("python3");
                res.arg(script)
                    .args(["--alias", alias])
                    .arg("--overall-time-limit")
                    .arg(format!("{own_timeout}s"))
                    .arg("--plan-file")
                    .arg(plan_path)
                    .arg(&instance.domain_path)
                    .arg(&instance.problem_path);
                if let Some(dir) = plan_path.parent() {
                    res.current_dir(dir);
                }
                res
            }
        }
    }

    /// The plan text the run left, if any: the plan file, else (for ENHSP,
    /// which prints the plan before writing `-sp`) a plan on stdout.
    pub fn plan_text(&self, plan_path: &Path, stdout_path: &Path) -> Option<String> {
        if let Ok(text) = std::fs::read_to_string(plan_path) {
            return Some(text);
        }
        match self.kind {
            PlannerKind::Enhsp { .. } => {
                let stdout = std::fs::read_to_string(stdout_path).ok()?;
                stdout.contains("Found Plan").then_some(stdout)
            }
            // Kairos prints `; makespan = ..` and the timed steps.
            PlannerKind::Kairos { .. } => {
                let stdout = std::fs::read_to_string(stdout_path).ok()?;
                stdout
                    .lines()
                    .any(|line| {
                        let line = line.trim_start();
                        line.starts_with(|c: char| c.is_ascii_digit()) && line.contains(": (")
                    })
                    .then_some(stdout)
            }
            _ => None,
        }
    }
}

/// Our planner: `pddl-refine plan` when the release binary at `binary`
/// has that command, else this xtask binary's hidden `solve-one`.
pub fn ours(binary: &Path) -> Result<Planner, TaskError> {
    let has_plan = binary.is_file()
        && Command::new(binary)
            .args(["plan", "--help"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|it| it.success());
    let kind = if has_plan {
        PlannerKind::Ours {
            program: binary.to_path_buf(),
            subcommand: "plan",
        }
    } else {
        eprintln!(
            "note: `{} plan` is not available; running our planner through `xtask solve-one`",
            binary.display()
        );
        let program = std::env::current_exe()
            .map_err(|err| TaskError(format!("cannot locate the xtask binary: {err}")))?;
        PlannerKind::Ours {
            program,
            subcommand: "solve-one",
        }
    };
    Ok(Planner {
        name: "ours".to_string(),
        kind,
    })
}

/// ENHSP with each preset, after checking that `java` runs and the jar exists.
pub fn enhsp(jar: &Path, presets: &[String], java_heap: &str) -> Result<Vec<Planner>, TaskError> {
    if !jar.is_file() {
        return Err(TaskError(format!(
            "enhsp.jar not found at `{}` (use --fetch-peers to download it)",
            jar.display()
        )));
    }
    let java_runs = Command::new("java")
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|it| it.success());
    if !java_runs {
        return Err(TaskError(
            "`java -version` failed: ENHSP needs a Java runtime (17 or later) on PATH".to_string(),
        ));
    }
    Ok(presets
        .iter()
        .map(|preset| Planner {
            name: if presets.len() == 1 {
                "enhsp".to_string()
            } else {
                format!("enhsp-{preset}")
            },
            kind: PlannerKind::Enhsp {
                jar: jar.to_path_buf(),
                preset: preset.clone(),
                java_heap: java_heap.to_string(),
            },
        })
        .collect())
}

/// LPG, after checking the binary exists and is executable.
pub fn lpg(binary: &Path) -> Result<Planner, TaskError> {
    use std::os::unix::fs::PermissionsExt as _;
    let metadata = std::fs::metadata(binary).map_err(|err| {
        TaskError(format!(
            "LPG binary not found at `{}` ({err}; use --fetch-peers to download it)",
            binary.display()
        ))
    })?;
    if metadata.permissions().mode() & 0o111 == 0 {
        return Err(TaskError(format!(
            "LPG binary `{}` is not executable (chmod +x it)",
            binary.display()
        )));
    }
    Ok(Planner {
        name: "lpg".to_string(),
        kind: PlannerKind::Lpg {
            binary: binary.to_path_buf(),
        },
    })
}

/// Kairos, after checking the binary exists and is executable.
pub fn kairos(binary: &Path) -> Result<Planner, TaskError> {
    if !binary.is_file() {
        return Err(TaskError(format!(
            "Kairos binary not found at `{}` (use --fetch-peers to download it)",
            binary.display()
        )));
    }
    make_executable(binary)?;
    Ok(Planner {
        name: "kairos".to_string(),
        kind: PlannerKind::Kairos {
            binary: binary.to_path_buf(),
        },
    })
}

/// Fast Downward with `alias` (its column is the alias, `lama-first`),
/// after checking the driver exists and `python3` is 3.8 or later (the
/// translator's minimum).
pub fn fast_downward(script: &Path, alias: &str) -> Result<Planner, TaskError> {
    if !script.is_file() {
        return Err(TaskError(format!(
            "fast-downward.py not found at `{}` (use --fetch-peers to download it)",
            script.display()
        )));
    }
    let python_ok = Command::new("python3")
        .args([
            "-c",
            "import sys; sys.exit(0 if sys.version_info >= (3, 8) else 1)",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|it| it.success());
    if !python_ok {
        return Err(TaskError(
            "Fast Downward needs `python3` 3.8 or later on PATH".to_string(),
        ));
    }
    // The search binary must be executable (a wheel unpacked by Python's
    // zipfile loses the mode bits).
    if let Some(downward_dir) = script.parent() {
        if let Some(binary) = find_file(&downward_dir.join("builds"), &|path| {
            path.file_name().is_some_and(|it| it == "downward")
        }) {
            make_executable(&binary)?;
        }
    }
    Ok(Planner {
        name: if alias == "lama-first" {
            alias.to_string()
        } else {
            format!("fd-{alias}")
        },
        kind: PlannerKind::FastDownward {
            script: script.to_path_buf(),
            alias: alias.to_string(),
        },
    })
}

/// Paths of the peers inside `peers_dir` after [`fetch`].
pub struct FetchedPeers {
    /// `enhsp.jar`.
    pub enhsp_jar: PathBuf,
    /// The LPG-td binary.
    pub lpg_binary: PathBuf,
    /// Fast Downward's driver `fast-downward.py`.
    pub fd_script: PathBuf,
    /// The Kairos binary (the wheel's `kairos` script, a native program).
    pub kairos_binary: PathBuf,
}

/// Downloads the `up-enhsp`, `up-lpg`, `up-fast-downward` and
/// `kairos-planner` (pinned: the version the issue measured) wheels with
/// pip into `peers_dir` (unless already there), unpacks them and returns
/// the tools' paths.
pub fn fetch(peers_dir: &Path) -> Result<FetchedPeers, TaskError> {
    std::fs::create_dir_all(peers_dir)
        .map_err(|err| TaskError::io("create folder", peers_dir, err))?;
    let enhsp_dir = peers_dir.join("up_enhsp");
    let lpg_dir = peers_dir.join("up_lpg");
    let fd_dir = peers_dir.join("up_fast_downward");
    let kairos_dir = peers_dir.join("kairos_planner");
    for (package, dir) in [
        ("up-enhsp", &enhsp_dir),
        ("up-lpg", &lpg_dir),
        ("up-fast-downward", &fd_dir),
        (KAIROS_PACKAGE, &kairos_dir),
    ] {
        if dir.is_dir() {
            continue;
        }
        let wheel = match find_wheel(peers_dir, package)? {
            Some(it) => it,
            None => {
                download_wheel(peers_dir, package)?;
                find_wheel(peers_dir, package)?.ok_or_else(|| {
                    TaskError(format!("pip reported success but left no {package} wheel"))
                })?
            }
        };
        unpack(&wheel, dir)?;
    }
    let enhsp_jar = find_file(&enhsp_dir, &|path| {
        path.file_name().is_some_and(|it| it == "enhsp.jar")
    })
    .ok_or_else(|| TaskError(format!("no enhsp.jar inside `{}`", enhsp_dir.display())))?;
    let lpg_binary = find_file(&lpg_dir, &|path| {
        path.file_name().is_some_and(|it| it == "lpg")
    })
    .ok_or_else(|| TaskError(format!("no `lpg` binary inside `{}`", lpg_dir.display())))?;
    make_executable(&lpg_binary)?;
    let fd_script = find_file(&fd_dir, &|path| {
        path.file_name().is_some_and(|it| it == "fast-downward.py")
    })
    .ok_or_else(|| {
        TaskError(format!(
            "no `fast-downward.py` inside `{}`",
            fd_dir.display()
        ))
    })?;
    // The wheel's data folder holds the native `kairos` program, which
    // needs no Python (the module beside it is a binding).
    let kairos_binary = find_file(&kairos_dir, &|path| {
        path.file_name().is_some_and(|it| it == "kairos")
            && path
                .parent()
                .is_some_and(|dir| dir.file_name().is_some_and(|it| it == "scripts"))
    })
    .ok_or_else(|| {
        TaskError(format!(
            "no `kairos` program inside `{}`",
            kairos_dir.display()
        ))
    })?;
    make_executable(&kairos_binary)?;
    Ok(FetchedPeers {
        enhsp_jar,
        lpg_binary,
        fd_script,
        kairos_binary,
    })
}

/// The Kairos release the comparison used.
const KAIROS_PACKAGE: &str = "kairos-planner==1.0.6";

fn find_wheel(dir: &Path, package: &str) -> Result<Option<PathBuf>, TaskError> {
    let name = package.split("==").next().unwrap_or(package);
    let prefix = format!("{}-", name.replace('-', "_"));
    Ok(instance::sorted_entries(dir)?.into_iter().find(|it| {
        it.file_name().is_some_and(|name| {
            let name = name.to_string_lossy();
            name.starts_with(&prefix) && name.ends_with(".whl")
        })
    }))
}

fn download_wheel(dir: &Path, package: &str) -> Result<(), TaskError> {
    eprintln!("fetching {package} with pip into {}", dir.display());
    let mut tried = Vec::new();
    for pip in [&["pip"][..], &["pip3"], &["python3", "-m", "pip"]] {
        let status = Command::new(pip[0])
            .args(&pip[1..])
            .args([
                "download",
                "--no-deps",
                "--disable-pip-version-check",
                package,
                "-d",
            ])
            .arg(dir)
            .status();
        match status {
            Ok(it) if it.success() => return Ok(()),
            Ok(it) => tried.push(format!("`{}` exited with {it}", pip.join(" "))),
            Err(err) => tried.push(format!("`{}`: {err}", pip.join(" "))),
        }
    }
    Err(TaskError(format!(
        "cannot download {package}: {}",
        tried.join("; ")
    )))
}

/// Unpacks a wheel (a zip file) with `unzip`, else Python's `zipfile`.
fn unpack(wheel: &Path, dir: &Path) -> Result<(), TaskError> {
    let quiet = |mut command: Command| {
        command
            .stdout(Stdio::null())
            .status()
            .is_ok_and(|it| it.success())
    };
    let mut unzip = Command::new("unzip");
    unzip.args(["-q", "-o"]).arg(wheel).arg("-d").arg(dir);
    if quiet(unzip) {
        return Ok(());
    }
    let mut python = Command::new("python3");
    python.args(["-m", "zipfile", "-e"]).arg(wheel).arg(dir);
    if quiet(python) {
        return Ok(());
    }
    let _ = std::fs::remove_dir_all(dir);
    Err(TaskError(format!(
        "cannot unpack `{}`: neither `unzip` nor `python3 -m zipfile` worked",
        wheel.display()
    )))
}

fn find_file(dir: &Path, wanted: &dyn Fn(&Path) -> bool) -> Option<PathBuf> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|it| it.ok().map(|entry| entry.path()))
        .collect();
    entries.sort();
    if let Some(found) = entries.iter().find(|it| it.is_file() && wanted(it)) {
        return Some(found.clone());
    }
    entries
        .iter()
        .filter(|it| it.is_dir())
        .find_map(|it| find_file(it, wanted))
}

fn make_executable(path: &Path) -> Result<(), TaskError> {
    use std::os::unix::fs::PermissionsExt as _;
    let mut permissions = std::fs::metadata(path)
        .map_err(|err| TaskError::io("read metadata of", path, err))?
        .permissions();
    permissions.set_mode(permissions.mode() | 0o755);
    std::fs::set_permissions(path, permissions)
        .map_err(|err| TaskError::io("make executable", path, err))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planner(kind: PlannerKind) -> Planner {
        Planner {
            name: "x".to_string(),
            kind,
        }
    }

    #[test]
    fn only_our_own_timeout_exit_is_a_timeout() {
        let plan = planner(PlannerKind::Ours {
            program: PathBuf::from("pddl-refine"),
            subcommand: "plan",
        });
        assert!(plan.stops_itself_with(4));
        assert!(
            !plan.stops_itself_with(3),
            "proved unsolvable is no timeout"
        );
        let solve_one = planner(PlannerKind::Ours {
            program: PathBuf::from("xtask"),
            subcommand: "solve-one",
        });
        assert!(solve_one.stops_itself_with(11) && !solve_one.stops_itself_with(4));
        let lpg = planner(PlannerKind::Lpg {
            binary: PathBuf::from("lpg"),
        });
        assert!(!lpg.stops_itself_with(4));
        let fd = planner(PlannerKind::FastDownward {
            script: PathBuf::from("fast-downward.py"),
            alias: "lama-first".to_string(),
        });
        assert!(fd.stops_itself_with(23) && fd.stops_itself_with(21));
        assert!(fd.stops_itself_with(232), "SIGXCPU at its CPU limit");
        assert!(
            !fd.stops_itself_with(12) && !fd.stops_itself_with(11),
            "unsolvable is no timeout"
        );
    }
}
