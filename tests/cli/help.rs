//! What a newcomer reads first: the help of each spelling, shell
//! completion, where `refine` writes by default.

use crate::{run, run_in, scratch};
use std::process::Command;

/// Runs the binary under another name, as ROSPlan runs `common/bin/popf`.
fn run_as(name: &str, args: &[&str]) -> crate::Run {
    let dir = scratch(&format!("installed-as-{name}"));
    let link = dir.join(name);
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_pddl-refine"), &link).unwrap();
    let output = Command::new(&link)
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs");
    crate::Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

fn usage_line(text: &str) -> &str {
    text.lines()
        .find(|it| it.starts_with("Usage:"))
        .unwrap_or_else(|| panic!("no usage line in {text}"))
}

#[test]
fn popf_help_shows_how_popf_is_called() {
    for args in [&["--help"][..], &["-n", "--help"], &["-h"]] {
        let res = run_as("popf", args);
        assert_eq!(res.code, 0, "{args:?}: {}", res.stderr);
        assert_eq!(
            usage_line(&res.stdout),
            "Usage: popf [-n] DOMAIN PROBLEM [OPTIONS]",
            "{args:?}"
        );
    }
    // Without its two files, the error shows the same usage.
    let res = run_as("popf", &["-n"]);
    assert_eq!(res.code, 2, "{}", res.stderr);
    assert_eq!(
        usage_line(&res.stderr),
        "Usage: popf [-n] DOMAIN PROBLEM [OPTIONS]"
    );
}

#[test]
fn the_enhsp_and_popf_spellings_under_our_name_show_their_usage() {
    let res = run(&["-o", "d.pddl", "-f", "p.pddl", "--help"]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    assert_eq!(
        usage_line(&res.stdout),
        "Usage: pddl-refine -o DOMAIN -f PROBLEM [-sp FILE] [-planner sat-hadd|sat-hmrp|sat-hmrph|opt-hmax|opt-blind] [OPTIONS]"
    );
    let res = run(&["-n", "--help"]);
    assert_eq!(
        usage_line(&res.stdout),
        "Usage: pddl-refine -n DOMAIN PROBLEM [OPTIONS]"
    );
    // Our own spelling keeps its own usage.
    let res = run(&["plan", "--help"]);
    assert!(
        usage_line(&res.stdout).starts_with("Usage: pddl-refine plan "),
        "{}",
        res.stdout
    );
}

#[test]
fn top_level_help_lists_the_enhsp_and_popf_spellings() {
    let res = run(&["--help"]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    for expected in [
        "pddl-refine -o DOMAIN -f PROBLEM [-sp FILE] [-planner ",
        "pddl-refine -n DOMAIN PROBLEM",
        "popf [-n] DOMAIN PROBLEM",
        "completions",
    ] {
        assert!(res.stdout.contains(expected), "{expected}: {}", res.stdout);
    }
}

#[test]
fn refine_help_says_where_the_refined_files_go_by_default() {
    let res = run(&["refine", "--help"]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let text = res.stdout.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        text.contains("beside each input as <name>.refined.pddl"),
        "{}",
        res.stdout
    );
    let readme = std::fs::read_to_string(crate::root().join("README.md")).unwrap();
    assert!(
        readme.contains("beside the inputs as `DOMAIN-STEM.refined.pddl`"),
        "README.md does not say where refine writes"
    );
}

#[test]
fn completions_for_each_shell_name_the_subcommands() {
    for shell in ["bash", "zsh", "fish"] {
        let res = run(&["completions", shell]);
        assert_eq!(res.code, 0, "{shell}: {}", res.stderr);
        for subcommand in ["check", "plan", "refine", "experiment", "completions"] {
            assert!(
                res.stdout.contains(subcommand),
                "{shell} completion lacks {subcommand}"
            );
        }
        // Flags of a subcommand are completed too.
        assert!(res.stdout.contains("out-dir"), "{shell}");
    }
    let res = run(&["completions", "tcsh"]);
    assert_eq!(res.code, 2, "{}", res.stderr);
}

#[test]
fn a_bash_completion_script_loads_and_completes_a_subcommand() {
    let Ok(probe) = Command::new("bash").arg("--version").output() else {
        eprintln!("notice: bash is absent; skipping");
        return;
    };
    assert!(probe.status.success());
    let dir = scratch("completions-bash");
    let script = run_in(&dir, &["completions", "bash"]).stdout;
    std::fs::write(dir.join("pddl-refine.bash"), script).unwrap();
    let output = Command::new("bash")
        .arg("-c")
        .arg(
            "source ./pddl-refine.bash \
             && f=$(complete -p pddl-refine | sed -E 's/.*-F ([^ ]+).*/\\1/') \
             && COMP_WORDS=(pddl-refine ref) COMP_CWORD=1 \
             && \"$f\" pddl-refine ref pddl-refine && printf '%s\\n' \"${COMPREPLY[@]}\"",
        )
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        stdout.trim(),
        "refine",
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
}
