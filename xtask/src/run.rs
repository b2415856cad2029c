//! Running one planner on one instance in a child process: wall time and
//! peak memory (RSS) from `wait4`, and a hard kill at the time limit.
//!
//! The child gets its own process group so the kill also reaches anything
//! it started (a wrapper script, a JVM's helpers). Output goes to files in
//! the run's folder rather than pipes, so a chatty planner (ENHSP prints
//! every improvement of `h`) can never block on a full pipe.

use std::fs::File;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How a child ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChildEnd {
    /// It exited with this code.
    Exited(i32),
    /// A signal it did not handle ended it (a crash, or the OOM killer).
    Signalled(i32),
    /// We killed it at the time limit.
    TimedOut,
}

/// What was measured about one child.
#[derive(Clone, Copy, Debug)]
pub struct ChildRun {
    /// From just before spawning to the moment it was reaped.
    pub wall: Duration,
    /// `ru_maxrss` of the child, in KiB (Linux reports KiB).
    pub peak_rss_kib: u64,
    /// User plus system CPU time of the child: beside `wall`, it shows how
    /// much of the machine a run got when others competed for it.
    pub cpu: Duration,
    /// How it ended.
    pub end: ChildEnd,
}

/// Runs `command` with stdin closed and stdout/stderr written to
/// `stdout_path`/`stderr_path`, killing its process group at `limit`.
pub fn run_limited(
    mut command: Command,
    limit: Duration,
    stdout_path: &Path,
    stderr_path: &Path,
) -> std::io::Result<ChildRun> {
    command
        .stdin(Stdio::null())
        .stdout(File::create(stdout_path)?)
        .stderr(File::create(stderr_path)?)
        .process_group(0);
    let start = Instant::now();
    let child = command.spawn()?;
    let pid = child.id() as i32;
    // The watchdog kills at the deadline unless told first that the child
    // was reaped. The std `Child` is never waited on: `wait4` reaps it.
    let (reaped_tx, reaped_rx) = mpsc::channel::<()>();
    let watchdog = std::thread::spawn(move || match reaped_rx.recv_timeout(limit) {
        Err(mpsc::RecvTimeoutError::Timeout) => {
            sys::kill_group(pid);
            true
        }
        _ => false,
    });
    let waited = sys::wait4(pid);
    let wall = start.elapsed();
    let _ = reaped_tx.send(());
    let killed = watchdog.join().unwrap_or(false);
    drop(child);
    let (status, peak_rss_kib, cpu) = waited?;
    let end = if killed {
        ChildEnd::TimedOut
    } else if let Some(signal) = status.signal {
        ChildEnd::Signalled(signal)
    } else {
        ChildEnd::Exited(status.code.unwrap_or(-1))
    };
    Ok(ChildRun {
        wall,
        peak_rss_kib,
        cpu,
        end,
    })
}

/// The last non-empty line of the file that says something (for failure
/// reasons), at most `max_chars` characters.
pub fn last_meaningful_line(path: &Path, max_chars: usize) -> Option<String> {
    let text = std::fs::read(path).ok()?;
    let text = String::from_utf8_lossy(&text);
    let line = text
        .lines()
        .rev()
        .map(str::trim)
        .find(|it| !it.is_empty())?;
    Some(line.chars().take(max_chars).collect())
}

/// The only `unsafe` of the crate: `wait4` and `kill` from libc.
#[allow(unsafe_code)]
mod sys {
    use std::time::Duration;

    /// Exit status of a reaped child.
    pub struct Status {
        pub code: Option<i32>,
        pub signal: Option<i32>,
    }

    /// Blocks until `pid` ends; returns its status, `ru_maxrss` (KiB) and
    /// its user plus system CPU time.
    pub fn wait4(pid: i32) -> std::io::Result<(Status, u64, Duration)> {
        loop {
            let mut status: libc::c_int = 0;
            // SAFETY: `rusage` is plain old data, so all-zero is a valid
            // value; `wait4` only writes through the two pointers, which
            // point to live locals.
            let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
            let res = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
            if res == pid {
                let peak = u64::try_from(usage.ru_maxrss).unwrap_or(0);
                let cpu = timeval(usage.ru_utime) + timeval(usage.ru_stime);
                let res = if libc::WIFEXITED(status) {
                    Status {
                        code: Some(libc::WEXITSTATUS(status)),
                        signal: None,
                    }
                } else if libc::WIFSIGNALED(status) {
                    Status {
                        code: None,
                        signal: Some(libc::WTERMSIG(status)),
                    }
                } else {
                    Status {
                        code: None,
                        signal: None,
                    }
                };
                return Ok((res, peak, cpu));
            }
            let err = std::io::Error::last_os_error();
            if err.kind() != std::io::ErrorKind::Interrupted {
                return Err(err);
            }
        }
    }

    fn timeval(value: libc::timeval) -> Duration {
        let seconds = u64::try_from(value.tv_sec).unwrap_or(0);
        let micros = u32::try_from(value.tv_usec).unwrap_or(0);
        Duration::from_secs(seconds) + Duration::from_micros(u64::from(micros))
    }

    /// SIGKILL to the process group led by `pid` (and to `pid` itself, in
    /// case it left the group).
    pub fn kill_group(pid: i32) {
        // SAFETY: `kill` has no memory effects; a stale id only fails.
        unsafe {
            libc::kill(-pid, libc::SIGKILL);
            libc::kill(pid, libc::SIGKILL);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-run-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn exit_code_and_output_are_kept() {
        let dir = scratch("exit");
        let mut command = Command::new("sh");
        command.args(["-c", "echo planned; echo oops >&2; exit 3"]);
        let run = run_limited(
            command,
            Duration::from_secs(30),
            &dir.join("out"),
            &dir.join("err"),
        )
        .unwrap();
        assert_eq!(run.end, ChildEnd::Exited(3));
        assert!(run.peak_rss_kib > 0);
        assert_eq!(
            last_meaningful_line(&dir.join("out"), 80).as_deref(),
            Some("planned")
        );
        assert_eq!(
            last_meaningful_line(&dir.join("err"), 80).as_deref(),
            Some("oops")
        );
    }

    #[test]
    fn a_child_past_its_limit_is_killed() {
        let dir = scratch("kill");
        let mut command = Command::new("sleep");
        command.arg("30");
        let run = run_limited(
            command,
            Duration::from_millis(100),
            &dir.join("out"),
            &dir.join("err"),
        )
        .unwrap();
        assert_eq!(run.end, ChildEnd::TimedOut);
        // A sleeping child uses next to no CPU, whatever the wall time.
        assert!(run.cpu < Duration::from_millis(50), "{:?}", run.cpu);
    }

    #[test]
    fn a_busy_child_is_charged_cpu_time() {
        let dir = scratch("busy");
        let mut command = Command::new("sh");
        command.args(["-c", "i=0; while [ $i -lt 200000 ]; do i=$((i+1)); done"]);
        let run = run_limited(
            command,
            Duration::from_secs(60),
            &dir.join("out"),
            &dir.join("err"),
        )
        .unwrap();
        assert_eq!(run.end, ChildEnd::Exited(0));
        assert!(run.cpu > Duration::ZERO && run.cpu <= run.wall + Duration::from_millis(20));
    }

    #[test]
    fn a_missing_program_is_an_error_not_a_panic() {
        let dir = scratch("missing");
        let command = Command::new("/nonexistent/planner");
        let res = run_limited(
            command,
            Duration::from_secs(1),
            &dir.join("out"),
            &dir.join("err"),
        );
        assert!(res.is_err());
    }
}
