//! VAL as a second judge of every valid plan: the IPC's validator, built
//! from the source ROSPlan's snapshot carries (`scripts/ros/setup.sh`).
//! Our validator decides `solved`; VAL's verdict stands beside it, so a plan
//! only one of them accepts is visible in the table.

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::instance::Instance;
use crate::run::{self, ChildEnd};

/// What VAL said of a plan our validator accepted.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ValVerdict {
    /// `Plan valid`.
    Accepted,
    /// VAL judged the plan and rejected it; its first reason.
    Rejected(String),
    /// VAL's parser refused the domain or problem (its grammar is narrower
    /// than PDDL's: it wants a `:precondition`, numeric effects inside
    /// `and`, ...): no verdict on the plan.
    Unreadable,
    /// VAL did not finish within its limit, or could not be run.
    Unjudged(String),
}

/// VAL's limit per plan: it replays plans slowly on large tasks.
const VAL_LIMIT: Duration = Duration::from_secs(120);

/// VAL's `validate`: the path given, or the one `scripts/ros/setup.sh`
/// recorded in its environment file.
pub fn locate(given: Option<PathBuf>) -> Option<PathBuf> {
    if given.is_some() {
        return given;
    }
    let cache = std::env::var_os("PDDL_REFINE_CACHE")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("XDG_CACHE_HOME").map(|it| PathBuf::from(it).join("pddl-refine"))
        })
        .or_else(|| {
            std::env::var_os("HOME").map(|it| PathBuf::from(it).join(".cache/pddl-refine"))
        })?;
    let text = std::fs::read_to_string(cache.join("ros.env")).ok()?;
    let path = text
        .lines()
        .find_map(|line| line.strip_prefix("PDDL_REFINE_VAL="))
        .map(PathBuf::from)?;
    path.is_file().then_some(path)
}

/// Runs VAL on `plan` (written in the IPC format, which VAL reads for
/// sequential and temporal plans alike) in `dir`.
pub fn judge(
    val: &Path,
    instance: &Instance,
    plan: &planner::Plan,
    epsilon: f64,
    dir: &Path,
) -> ValVerdict {
    let plan_path = dir.join("plan.val.txt");
    if let Err(err) = std::fs::write(&plan_path, plan.to_ipc()) {
        return ValVerdict::Unjudged(format!("cannot write {}: {err}", plan_path.display()));
    }
    let mut command = std::process::Command::new(val);
    command
        .arg("-t")
        .arg(epsilon.to_string())
        .arg(&instance.domain_path)
        .arg(&instance.problem_path)
        .arg(&plan_path);
    let stdout_path = dir.join("val.stdout.txt");
    let stderr_path = dir.join("val.stderr.txt");
    let child = match run::run_limited(command, VAL_LIMIT, &stdout_path, &stderr_path) {
        Ok(it) => it,
        Err(err) => return ValVerdict::Unjudged(format!("cannot run VAL: {err}")),
    };
    if matches!(child.end, ChildEnd::TimedOut) {
        return ValVerdict::Unjudged(format!("VAL ran past {} s", VAL_LIMIT.as_secs()));
    }
    let read = |path: &Path| {
        String::from_utf8_lossy(&std::fs::read(path).unwrap_or_default()).into_owned()
    };
    verdict(&format!("{}{}", read(&stdout_path), read(&stderr_path)))
}

/// VAL's verdict from what it printed.
pub fn verdict(output: &str) -> ValVerdict {
    if output.contains("Plan valid") {
        return ValVerdict::Accepted;
    }
    if output.contains("Problem in domain definition")
        || output.contains("Problem in problem definition")
        || output.contains("Errors: ") && !output.contains("Errors: 0,")
    {
        return ValVerdict::Unreadable;
    }
    let reason = output
        .lines()
        .map(str::trim)
        .find(|line| {
            [
                "Plan failed",
                "Bad plan",
                "unsatisfied",
                "Goal not satisfied",
                "Plan invalid",
            ]
            .iter()
            .any(|it| line.contains(it))
        })
        .or_else(|| output.lines().map(str::trim).rfind(|it| !it.is_empty()))
        .unwrap_or("no verdict printed");
    ValVerdict::Rejected(reason.chars().take(200).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_are_read_from_vals_own_words() {
        assert_eq!(
            verdict("Plan executed successfully\nPlan valid\n"),
            ValVerdict::Accepted
        );
        assert_eq!(
            verdict("Errors: 3, warnings: 0\nProblem in domain definition!\n"),
            ValVerdict::Unreadable
        );
        assert_eq!(
            verdict("Plan failed because of unsatisfied precondition in:\n(fly p c0 c1)\n"),
            ValVerdict::Rejected("Plan failed because of unsatisfied precondition in:".to_string())
        );
        assert_eq!(
            verdict("Goal not satisfied\nPlan invalid\n"),
            ValVerdict::Rejected("Goal not satisfied".to_string())
        );
    }
}
