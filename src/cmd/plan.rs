//! `pddl-refine plan DOMAIN PROBLEM ...`: the drop-in planner.
//!
//! Stdout is what ROSPlan's POPF planner interface parses; everything a
//! human wants to read besides the plan goes to stderr, so a stack reading
//! stdout is never confused.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use planner::{Config, GroundError, HelpfulMode, HeuristicKind, SearchKind, Status, TieBreaking};

use crate::cli::{
    FormatArg, HelpfulArg, HeuristicArg, PlanArgs, PresetArg, SearchArg, TieBreakingArg,
};
use crate::cmd::{exit, print_stdout, CliError};
use crate::fsutil::write_atomic;
use crate::load::Loaded;

pub fn run(args: &PlanArgs) -> Result<ExitCode, CliError> {
    let started = Instant::now();
    let config = config_from_args(args)?;
    if let Some(path) = &args.plan_file {
        crate::fsutil::check_output_not_input(path, &[&args.domain, &args.problem])?;
    }
    let mut loaded = Loaded::default();
    let (_, domain) = loaded.domain(&args.domain)?;
    let (_, problem) = loaded.problem(&args.problem)?;
    if loaded.has_errors() {
        loaded.report();
        print_stdout("; No plan found\n; reason: the input has errors\n\n")?;
        return Ok(ExitCode::from(exit::INPUT));
    }
    loaded.report();
    let outcome = planner::solve(&domain, &problem, &config);
    let stats = &outcome.statistics;
    if stats.grounded {
        eprintln!(
            "; grounding {:.3} s, {} ground actions ({} instantiated), {} facts, {} fluents; search {:.3} s, {} expanded, {} generated, {} evaluated",
            stats.grounding_time.as_secs_f64(),
            stats.n_ops,
            stats.n_instantiated,
            stats.n_facts,
            stats.n_fluents,
            stats.search_time.as_secs_f64(),
            stats.expanded,
            stats.generated,
            stats.evaluated,
        );
    } else {
        // Counts of a grounding that did not finish would read as a task
        // with no actions.
        eprintln!(
            "; grounding stopped after {:.3} s, before any search",
            stats.grounding_time.as_secs_f64()
        );
    }
    let elapsed = started.elapsed().as_secs_f64();
    let (reason, code) = match outcome.status {
        Status::Solved { plan, cost } => {
            let text = match args.format {
                FormatArg::Popf => plan.to_popf(elapsed),
                FormatArg::Enhsp => plan.to_enhsp(),
                FormatArg::Ipc => plan.to_ipc(),
                FormatArg::Json => plan.to_json(),
            };
            if let Some(path) = &args.plan_file {
                write_atomic(path, text.as_bytes()).map_err(|err| CliError::io(path, err))?;
            }
            eprintln!("; plan length {}, cost {}", plan.steps.len(), cost);
            print_stdout(&text)?;
            return Ok(ExitCode::SUCCESS);
        }
        Status::Unsolvable => ("proved unsolvable".to_owned(), exit::UNSOLVABLE),
        Status::Timeout => ("timeout".to_owned(), exit::TIMEOUT),
        Status::MemoryLimit => ("memory limit".to_owned(), exit::MEMORY),
        Status::Cancelled => ("cancelled".to_owned(), exit::TIMEOUT),
        Status::Error(error) => {
            let diagnostic = pddl_parse::Diagnostic::error(
                pddl_parse::Code::CannotPlan,
                error.span(),
                error.to_string(),
            );
            loaded.diagnostics.push(diagnostic);
            loaded.report();
            // A construct outside the planner's fragment is not the input's
            // fault; an undefined name or a double assignment is.
            let code = match error {
                GroundError::Unsupported { .. } => exit::UNSUPPORTED,
                _ => exit::INPUT,
            };
            (error.to_string(), code)
        }
    };
    print_stdout(&format!("; No plan found\n; reason: {reason}\n\n"))?;
    Ok(ExitCode::from(code))
}

fn config_from_args(args: &PlanArgs) -> Result<Config, CliError> {
    let mut config = Config::default();
    if let Some(preset) = args.preset {
        // ENHSP's names: `sat-*` is greedy best-first with helpful actions,
        // `opt-*` is A* with an admissible heuristic.
        let (search, heuristic) = match preset {
            PresetArg::SatHadd => (SearchKind::Gbfs, HeuristicKind::Hadd),
            PresetArg::SatHmrp | PresetArg::SatHmrph => (SearchKind::Gbfs, HeuristicKind::Hmrp),
            PresetArg::OptHmax => (SearchKind::Astar, HeuristicKind::Hmax),
            PresetArg::OptBlind => (SearchKind::Astar, HeuristicKind::Blind),
        };
        config.search = search;
        config.heuristic = heuristic;
        if preset == PresetArg::SatHmrp {
            config.helpful = HelpfulMode::Off;
        }
    }
    if let Some(search) = args.search {
        config.search = match search {
            SearchArg::Auto => SearchKind::Auto,
            SearchArg::Gbfs => SearchKind::Gbfs,
            SearchArg::LazyGbfs => SearchKind::LazyGbfs,
            SearchArg::Wastar => SearchKind::Wastar,
            SearchArg::Astar => SearchKind::Astar,
        };
    }
    if let Some(heuristic) = args.heuristic {
        // The default portfolio picks its own heuristics; a heuristic
        // asked for alone means one greedy search with it.
        if args.search.is_none() && args.preset.is_none() {
            config.search = SearchKind::Gbfs;
        }
        config.heuristic = match heuristic {
            HeuristicArg::Blind => HeuristicKind::Blind,
            HeuristicArg::Hmax => HeuristicKind::Hmax,
            HeuristicArg::Hadd => HeuristicKind::Hadd,
            HeuristicArg::Hmrp => HeuristicKind::Hmrp,
        };
    }
    if let Some(helpful) = args.helpful {
        // The portfolio sets helpful actions per phase, so asking for a
        // mode means one greedy search with it.
        if args.search.is_none() && args.preset.is_none() {
            config.search = SearchKind::Gbfs;
        }
        config.helpful = match helpful {
            HelpfulArg::Off => HelpfulMode::Off,
            HelpfulArg::Prune => HelpfulMode::Prune,
            HelpfulArg::DualQueue => HelpfulMode::DualQueue,
        };
    }
    if let Some(tie_breaking) = args.tie_breaking {
        config.tie_breaking = match tie_breaking {
            TieBreakingArg::Lifo => TieBreaking::Lifo,
            TieBreakingArg::Fifo => TieBreaking::Fifo,
        };
    }
    if !(args.weight.is_finite() && args.weight >= 1.0) {
        return Err(CliError::usage(format!(
            "--weight must be a number >= 1, found {}",
            args.weight
        )));
    }
    config.weight = args.weight;
    if let Some(seconds) = args.timeout {
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(CliError::usage(format!(
                "--timeout must be a positive number of seconds, found {seconds}"
            )));
        }
        // Beyond what a `Duration` holds is no limit at all.
        config.timeout = Duration::try_from_secs_f64(seconds).ok();
    }
    if let Some(megabytes) = args.memory_limit {
        if !(megabytes.is_finite() && megabytes > 0.0) {
            return Err(CliError::usage(format!(
                "--memory-limit must be a positive number of megabytes, found {megabytes}"
            )));
        }
        // The cast saturates: a limit beyond the address space is none.
        config.memory_limit = Some((megabytes * 1024.0 * 1024.0) as usize);
        config.memory_probe = Some(crate::memory::in_use);
    }
    if !(args.epsilon.is_finite() && args.epsilon > 0.0 && args.epsilon < 1.0) {
        return Err(CliError::usage(format!(
            "--epsilon must be a positive number of seconds below 1, found {}",
            args.epsilon
        )));
    }
    config.epsilon = args.epsilon;
    Ok(config)
}
