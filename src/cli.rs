//! Command-line flags. These are only parsed and checked here; `cmd` turns
//! them into library configurations.

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// PDDL tooling with an in-process numeric planner that refines its
/// knowledge from execution.
#[derive(Debug, Parser)]
#[command(
    name = "pddl-refine",
    version,
    about,
    propagate_version = true,
    after_help = FOREIGN_SPELLINGS
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and check a domain and its problems; exit 1 on errors.
    Check {
        /// The domain file.
        domain: PathBuf,
        /// Problem files checked against the domain.
        problems: Vec<PathBuf>,
        /// `json`: the diagnostics on stdout as one JSON object (file,
        /// line, column, code, message of each) instead of text on stderr.
        #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
        format: ReportFormat,
    },
    /// Print files in canonical layout.
    Fmt {
        /// Domain or problem files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print nothing; list the files that would change and exit 1 if any.
        #[arg(long, conflicts_with = "write")]
        check: bool,
        /// Rewrite the files in place (atomically).
        #[arg(long)]
        write: bool,
    },
    /// Run ADKRA over stored experience; write the refined domain and problem
    /// (beside the inputs as X.refined.pddl unless --out-dir or --in-place).
    Refine(crate::cmd::refine::Args),
    /// List each action's attributes, comparisons and bounds.
    Attributes(crate::cmd::attributes::Args),
    /// Import, export or count stored executions.
    Experience {
        #[command(subcommand)]
        action: crate::cmd::experience::Action,
    },
    /// Show KB versions and refinements with their statuses.
    History {
        /// The experience store.
        store: PathBuf,
    },
    /// Make a new KB version equal to an earlier one.
    Revert {
        /// The experience store.
        store: PathBuf,
        /// The KB version to go back to.
        #[arg(long, value_name = "VERSION")]
        to: i64,
    },
    /// Find a plan; prints it in the format ROSPlan's POPF interface reads.
    Plan(PlanArgs),
    /// Check a plan step by step against a domain and problem.
    Validate {
        /// The domain file.
        domain: PathBuf,
        /// The problem file.
        problem: PathBuf,
        /// The plan, and how its comparisons are judged.
        #[command(flatten)]
        plan: ValidatePlanArgs,
    },
    /// Run the paper's experiments (section 5.1): plan, execute, refine, repeat.
    Experiment(crate::cmd::experiment::ExperimentArgs),
    /// The simulated NAO: serve it over TCP, draw its success region.
    Nao {
        #[command(subcommand)]
        command: crate::cmd::nao::NaoCommand,
    },
    /// ROS 1 nodes: the simulated NAO as a ROSPlan action interface, ADKRA over ROSPlan.
    Ros {
        #[command(subcommand)]
        command: crate::cmd::ros::RosCommand,
    },
    /// Print a shell completion script on stdout.
    ///
    /// For bash: `pddl-refine completions bash > ~/.local/share/bash-completion/completions/pddl-refine`.
    Completions {
        /// The shell to complete in.
        #[arg(value_enum)]
        shell: ShellArg,
    },
}

/// The shells `completions` writes for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ShellArg {
    Bash,
    Zsh,
    Fish,
}

/// The other command lines the binary answers to; they are rewritten into
/// `plan` before clap sees them, so clap cannot list them itself.
const FOREIGN_SPELLINGS: &str = "\
Planner spellings (both run `plan`, for stacks written for these planners):
  pddl-refine -o DOMAIN -f PROBLEM [-sp FILE] [-planner sat-hadd|sat-hmrp|sat-hmrph|opt-hmax|opt-blind]
      ENHSP's command line
  pddl-refine -n DOMAIN PROBLEM, or the binary installed as popf: popf [-n] DOMAIN PROBLEM
      POPF's command line (ROSPlan's common/bin/popf)";

/// Parses a command line in any of its spellings. `plan`'s usage line
/// follows the spelling used, so `popf --help` shows how popf is called
/// rather than the `popf plan` it was rewritten into.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    let args: Vec<OsString> = args.into_iter().collect();
    let mut command = Cli::command();
    if let Some(usage) = foreign_usage(&args) {
        command = command.mut_subcommand("plan", |plan| plan.override_usage(usage));
    }
    let matches = command.get_matches_from(translate_foreign_spelling(args));
    Cli::from_arg_matches(&matches).unwrap_or_else(|err| err.exit())
}

/// `plan`'s usage line in the spelling of `args`, or `None` for ours.
fn foreign_usage(args: &[OsString]) -> Option<String> {
    let program = std::path::Path::new(args.first()?);
    let said_plan = args.get(1).is_some_and(|it| it == "plan");
    let rewritten = translate_foreign_spelling(args.iter().cloned());
    if said_plan || rewritten.get(1).is_none_or(|it| it != "plan") {
        return None;
    }
    let name = program.file_name()?.to_string_lossy();
    let is_enhsp = args
        .iter()
        .skip(1)
        .any(|it| it == "-o" || it == "-f" || it == "-planner");
    Some(if is_enhsp {
        format!(
            "{name} -o DOMAIN -f PROBLEM [-sp FILE] [-planner sat-hadd|sat-hmrp|sat-hmrph|opt-hmax|opt-blind] [OPTIONS]"
        )
    } else if program.file_stem().is_some_and(|it| it == "popf") {
        format!("{name} [-n] DOMAIN PROBLEM [OPTIONS]")
    } else {
        format!("{name} -n DOMAIN PROBLEM [OPTIONS]")
    })
}

/// The plan `validate` checks and the comparison rule it judges by (one
/// flattened field, so `validate`'s dispatch still sees `domain, problem, plan`).
#[derive(Debug, Args)]
pub struct ValidatePlanArgs {
    /// The plan (POPF, ENHSP, IPC/VAL or Metric-FF format, detected).
    pub plan: PathBuf,
    /// Judge numeric comparisons with VAL's absolute slack EPS instead of
    /// exactly (`--tolerance 1e-4` reproduces VAL's verdicts: `(< a b)` then
    /// holds at `a = b`). 0 or absent: exact comparisons, as unified-planning's
    /// validator judges (float rounding is still forgiven).
    #[arg(long, value_name = "EPS", value_parser = parse_tolerance, allow_hyphen_values = true)]
    pub tolerance: Option<f64>,
    /// The separation temporal plans must keep between interfering
    /// happenings (VAL's epsilon); happenings closer than half of it count
    /// as simultaneous.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.001, value_parser = parse_epsilon)]
    pub epsilon: f64,
    /// Judge as PDDL 2.1 and unified-planning's validator do: an
    /// `increase`, `decrease` or `scale-*` of a fluent with no value fails
    /// the step. Without it, such an update starts from 0 (VAL's reading)
    /// and the verdict names the fluents it happened to.
    #[arg(long)]
    pub strict: bool,
    /// `json`: the verdict (and any input diagnostics) on stdout as one
    /// JSON object.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// How `check` and `validate` write what they found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    Text,
    Json,
}

/// `--tolerance`: a finite number >= 0 (0 means exact).
fn parse_tolerance(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => {
            Err("expected a finite number >= 0 (VAL's slack, e.g. 1e-4; 0 means exact)".to_string())
        }
    }
}

/// `--epsilon` of `validate`: a finite number of seconds >= 0.
fn parse_epsilon(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => Err("expected a finite number of seconds >= 0 (VAL's default is 0.001)".to_string()),
    }
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: PathBuf,
    /// Search engine (default: auto, a portfolio of searches interleaved in time slices:
    /// GBFS+hmrp, GBFS+hlp where actions consume bounded resources, GBFS+hadd with novelty,
    /// GBFS+hmrp dual queue with novelty, weighted A*, unpruned GBFS+hadd; or what `--preset`
    /// says). Past its first second, which search of the portfolio
    /// answers depends on the clock: pick one engine for plans reproducible bit for bit.
    #[arg(long, value_enum)]
    pub search: Option<SearchArg>,
    /// Heuristic (default: hmrp, or what `--preset` says).
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicArg>,
    /// Weight of h in weighted A* (only with --search wastar) [default: 2].
    #[arg(long)]
    pub weight: Option<f64>,
    /// Use of helpful actions in gbfs, lazy-gbfs (which never prunes: prune and dual-queue both
    /// put helpful successors in a preferred list) and wastar; not with astar or auto. Given
    /// alone it means one greedy search, like --heuristic [default: prune].
    #[arg(long, value_enum)]
    pub helpful: Option<HelpfulArg>,
    /// Greedy search (gbfs) with hadd or hmrp: alternate between open lists ordered by the
    /// propagation's goal cost and by the relaxed plan cost. Given alone it means one greedy
    /// search.
    #[arg(long)]
    pub alternation: bool,
    /// Greedy search (gbfs): add an open list ordered by width-1 novelty, popped in turn with
    /// the others. Given alone it means one greedy search.
    #[arg(long)]
    pub novelty: bool,
    /// Order among open nodes with equal keys, in every engine [default: lifo].
    #[arg(long, value_enum)]
    pub tie_breaking: Option<TieBreakingArg>,
    /// Stop after this many seconds.
    #[arg(long)]
    pub timeout: Option<f64>,
    /// Stop when search data exceeds this many megabytes.
    #[arg(long, value_name = "MB")]
    pub memory_limit: Option<f64>,
    /// Also write the plan to this file (atomically), in `--format`.
    #[arg(long)]
    pub plan_file: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Popf)]
    pub format: FormatArg,
    /// ENHSP's configuration names, for stacks written for ENHSP.
    #[arg(long, value_enum)]
    pub preset: Option<PresetArg>,
    /// Separation of interfering happenings in temporal plans (VAL's
    /// epsilon), in seconds.
    #[arg(long, default_value_t = 0.001)]
    pub epsilon: f64,
    /// After the first plan, keep searching for cheaper ones (lower makespan for durative
    /// tasks, lower cost otherwise) until --timeout, as LAMA and Kairos do. Each better plan
    /// is reported on stderr (and written to --plan-file); stdout gets the best plan only,
    /// one block, as ROSPlan reads it.
    #[arg(long)]
    pub anytime: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SearchArg {
    Auto,
    Gbfs,
    LazyGbfs,
    Wastar,
    Astar,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum HeuristicArg {
    Blind,
    Hmax,
    Hadd,
    Hmrp,
    /// Operator counting (a linear program over action counts); helpful
    /// actions and dead ends from hmrp.
    Hlp,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum HelpfulArg {
    /// Not computed: every successor is expanded.
    Off,
    /// Helpful successors first, the others only when none is left (complete).
    Prune,
    /// Two open lists, helpful and all, popped in turn.
    DualQueue,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TieBreakingArg {
    /// Newest first (depth-first flavour).
    Lifo,
    /// Oldest first.
    Fifo,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    Popf,
    Enhsp,
    Ipc,
    Json,
}

/// ENHSP's `-planner` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PresetArg {
    SatHadd,
    SatHmrp,
    SatHmrph,
    OptHmax,
    OptBlind,
}

/// Rewrites the command lines of the planners we replace into ours: ENHSP's
/// (`-o D -f P ...`) and POPF's (`popf [-n] D P`, or `pddl-refine -n D P`).
pub fn translate_foreign_spelling(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    translate_popf_spelling(translate_enhsp_spelling(args))
}

/// POPF's flags that only tune its own search; our planner's defaults stand
/// in for them. ROSPlan's launch files and tests call `popf -n DOMAIN PROBLEM`.
const POPF_SEARCH_FLAGS: [&str; 1] = ["-n"];

/// Rewrites POPF's spelling into `plan D P`: when the binary is installed as
/// `popf` (ROSPlan's `common/bin/popf`), every call plans; under our own name
/// only a call that starts with a POPF flag does, so `pddl-refine -n D P`
/// works and every other command is left alone.
pub fn translate_popf_spelling(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let args: Vec<OsString> = args.into_iter().collect();
    let Some(program) = args.first() else {
        return args;
    };
    let installed_as_popf = std::path::Path::new(program)
        .file_stem()
        .is_some_and(|it| it == "popf");
    let starts_with_popf_flag = args
        .get(1)
        .is_some_and(|it| POPF_SEARCH_FLAGS.iter().any(|flag| it == flag));
    let already_ours = args.get(1).is_some_and(|it| it == "plan");
    if already_ours || !(installed_as_popf || starts_with_popf_flag) {
        return args;
    }
    let mut res = vec![program.clone(), OsString::from("plan")];
    res.extend(
        args.iter()
            .skip(1)
            .filter(|it| !POPF_SEARCH_FLAGS.iter().any(|flag| it == flag))
            .cloned(),
    );
    res
}

/// Rewrites ENHSP's single-dash spelling (`-o D -f P -sp F -planner X`) into
/// `plan D P --plan-file F --preset X`, so a stack configured for ENHSP can
/// swap binaries without changing its command line.
pub fn translate_enhsp_spelling(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let args: Vec<OsString> = args.into_iter().collect();
    let is_enhsp = args
        .iter()
        .skip(1)
        .any(|it| it == "-o" || it == "-f" || it == "-planner");
    if !is_enhsp {
        return args;
    }
    let mut domain = None;
    let mut problem = None;
    let mut rest = Vec::new();
    let mut iter = args.iter().skip(1);
    while let Some(arg) = iter.next() {
        let flag = arg.to_string_lossy();
        match flag.as_ref() {
            "-o" => domain = iter.next().cloned(),
            "-f" => problem = iter.next().cloned(),
            "-sp" => {
                rest.push(OsString::from("--plan-file"));
                rest.extend(iter.next().cloned());
            }
            "-planner" => {
                rest.push(OsString::from("--preset"));
                rest.extend(iter.next().cloned());
            }
            _ => rest.push(arg.clone()),
        }
    }
    let mut res = vec![args[0].clone(), OsString::from("plan")];
    res.extend(domain);
    res.extend(problem);
    res.extend(rest);
    res
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn command_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn enhsp_spelling_becomes_plan_command() {
        let args = [
            "pddl-refine",
            "-o",
            "d.pddl",
            "-f",
            "p.pddl",
            "-planner",
            "sat-hmrp",
            "-sp",
            "out",
        ]
        .map(OsString::from);
        let res: Vec<String> = translate_enhsp_spelling(args)
            .into_iter()
            .map(|it| it.into_string().unwrap())
            .collect();
        assert_eq!(
            res,
            [
                "pddl-refine",
                "plan",
                "d.pddl",
                "p.pddl",
                "--preset",
                "sat-hmrp",
                "--plan-file",
                "out"
            ]
        );
    }

    fn translated(args: &[&str]) -> Vec<String> {
        translate_foreign_spelling(args.iter().map(OsString::from))
            .into_iter()
            .map(|it| it.into_string().unwrap())
            .collect()
    }

    #[test]
    fn popf_spelling_becomes_plan_command() {
        assert_eq!(
            translated(&["/ws/common/bin/popf", "-n", "d.pddl", "p.pddl"]),
            ["/ws/common/bin/popf", "plan", "d.pddl", "p.pddl"]
        );
        assert_eq!(
            translated(&["popf", "d.pddl", "p.pddl"]),
            ["popf", "plan", "d.pddl", "p.pddl"]
        );
        assert_eq!(
            translated(&["pddl-refine", "-n", "d.pddl", "p.pddl"]),
            ["pddl-refine", "plan", "d.pddl", "p.pddl"]
        );
    }

    #[test]
    fn popf_spelling_keeps_our_own_flags_and_commands() {
        assert_eq!(
            translated(&["popf", "plan", "d", "p", "--timeout", "3"]),
            ["popf", "plan", "d", "p", "--timeout", "3"]
        );
        assert_eq!(
            translated(&["popf", "-n", "d", "p", "--format", "ipc"]),
            ["popf", "plan", "d", "p", "--format", "ipc"]
        );
        assert_eq!(
            translated(&["pddl-refine", "fmt", "-n"]),
            ["pddl-refine", "fmt", "-n"]
        );
    }

    #[test]
    fn ordinary_commands_are_left_alone() {
        let args = ["pddl-refine", "check", "-"].map(OsString::from);
        assert_eq!(translate_enhsp_spelling(args.clone()), args.to_vec());
    }
}
