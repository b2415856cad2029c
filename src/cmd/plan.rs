//! `pddl-refine plan DOMAIN PROBLEM ...`: the drop-in planner.
//!
//! Stdout is what ROSPlan's POPF planner interface parses; everything a
//! human wants to read besides the plan goes to stderr, so a stack reading
//! stdout is never confused.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::ValueEnum;

use planner::{
    AStar, Config, Engine, Greedy, GroundError, HelpfulMode, HeuristicKind, Lazy, Portfolio,
    Status, TieBreaking, WeightedAStar,
};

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
    let (domain, problem) = match loaded.checked_pair(&args.domain, &args.problem)? {
        Ok(pair) => pair,
        Err(_) => {
            print_stdout(&no_plan_text(
                args.format,
                "input-error",
                "the input has errors",
            ))?;
            return Ok(ExitCode::from(exit::INPUT));
        }
    };
    let outcome = if args.anytime {
        let mut n_plans = 0;
        let mut on_better = |plan: &planner::Plan, cost: f64| {
            n_plans += 1;
            eprintln!(
                "; anytime: plan {n_plans} after {:.3} s, length {}, cost {cost}",
                started.elapsed().as_secs_f64(),
                plan.steps.len()
            );
            // An interrupted run keeps the best plan so far, but only one
            // the validator accepts (the final one is checked again).
            if let Some(path) = &args.plan_file {
                let checked = own_check(&domain, &problem, plan, config.epsilon, None).is_ok();
                if checked {
                    let _ =
                        write_atomic(path, plan_text(args.format, plan, cost, started).as_bytes());
                }
            }
        };
        planner::solve_anytime(&domain, &problem, &config, &mut on_better)
    } else {
        planner::solve(&domain, &problem, &config)
    };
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
    let (reason, status, code) = match outcome.status {
        Status::Solved { plan, cost } => {
            // What is left of `--timeout`, so the check keeps the limit a
            // stack gave the planner.
            let budget = config
                .timeout
                .map(|limit| limit.saturating_sub(started.elapsed()).max(MIN_CHECK_TIME));
            if let Err(rejection) = own_check(&domain, &problem, &plan, config.epsilon, budget) {
                eprintln!("{}", crate::render::error_line(&rejection));
                let reason = format!("internal error: {rejection}");
                print_stdout(&no_plan_text(args.format, "internal-error", &reason))?;
                return Ok(ExitCode::from(exit::INTERNAL));
            }
            let text = plan_text(args.format, &plan, cost.into_inner(), started);
            if let Some(path) = &args.plan_file {
                write_atomic(path, text.as_bytes()).map_err(|err| CliError::io(path, err))?;
            }
            eprintln!("; plan length {}, cost {}", plan.steps.len(), cost);
            print_stdout(&text)?;
            return Ok(ExitCode::SUCCESS);
        }
        Status::Unsolvable => (
            "proved unsolvable".to_owned(),
            "unsolvable",
            exit::UNSOLVABLE,
        ),
        Status::Timeout => ("timeout".to_owned(), "timeout", exit::TIMEOUT),
        Status::MemoryLimit => ("memory limit".to_owned(), "memory-limit", exit::MEMORY),
        Status::Cancelled => ("cancelled".to_owned(), "timeout", exit::TIMEOUT),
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
            let (status, code) = match error {
                GroundError::Unsupported { .. } => ("unsupported", exit::UNSUPPORTED),
                _ => ("input-error", exit::INPUT),
            };
            (error.to_string(), status, code)
        }
    };
    print_stdout(&no_plan_text(args.format, status, &reason))?;
    Ok(ExitCode::from(code))
}

/// `plan` in `format`; POPF's `; Time` line says how long since `started`.
fn plan_text(format: FormatArg, plan: &planner::Plan, cost: f64, started: Instant) -> String {
    match format {
        FormatArg::Popf => plan.to_popf(started.elapsed().as_secs_f64()),
        FormatArg::Enhsp => plan.to_enhsp(),
        FormatArg::Ipc => plan.to_ipc(),
        FormatArg::Json => format!("{}\n", driver::json::plan_solved(plan, cost)),
    }
}

/// The least time the validator gets to check a plan found just before
/// the time limit.
const MIN_CHECK_TIME: Duration = Duration::from_millis(500);

/// The planner's plan judged by the independent validator under the same
/// semantics, before anything is printed (`driver::plan_check`): a
/// rejection is an error; a plan the validator cannot judge, or not within
/// `budget`, is printed with a warning saying so; one that relied on VAL's
/// reading of an update of an unset fluent gets a note.
fn own_check(
    domain: &pddl_parse::Domain,
    problem: &pddl_parse::Problem,
    plan: &planner::Plan,
    epsilon: f64,
    budget: Option<Duration>,
) -> Result<(), String> {
    use driver::plan_check::PlanCheck;
    match driver::plan_check::check_plan(domain, problem, plan, epsilon, budget) {
        PlanCheck::Valid { note } => {
            if let Some(note) = note {
                eprintln!("; note: the plan is {note}");
            }
            Ok(())
        }
        PlanCheck::CannotJudge(why) => {
            eprintln!("; warning: {why}");
            Ok(())
        }
        PlanCheck::OutOfTime => {
            eprintln!("; warning: the validator did not finish checking the plan within the time limit; it is printed unchecked");
            Ok(())
        }
        // A validator that panicked judged nothing, and is a bug like a
        // rejection: the plan is withheld, as the Python module withholds it.
        PlanCheck::ValidatorFailed => Err("the validator failed while checking the plan found; it is not printed. This is a bug: please report it with the domain and problem".to_owned()),
        PlanCheck::Rejected(report) => Err(format!(
            "the plan found fails validation ({report}); it is not printed. This is a bug in the planner: please report it with the domain and problem"
        )),
    }
}

/// What stdout says when there is no plan: POPF's two comment lines, or
/// for `--format json` one object (`driver::json::plan_not_solved`), so a
/// JSON reader gets JSON whatever happened.
fn no_plan_text(format: FormatArg, status: &str, reason: &str) -> String {
    match format {
        FormatArg::Json => format!("{}\n", driver::json::plan_not_solved(status, reason)),
        _ => format!("; No plan found\n; reason: {reason}\n\n"),
    }
}

fn config_from_args(args: &PlanArgs) -> Result<Config, CliError> {
    let mut config = Config {
        engine: engine_from_args(args)?,
        ..Config::default()
    };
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

/// The engine the flags ask for. Each engine takes only its own options,
/// so a flag it would not read is refused rather than ignored.
fn engine_from_args(args: &PlanArgs) -> Result<Engine, CliError> {
    // ENHSP's names: `sat-*` is greedy best-first with helpful actions,
    // `opt-*` is A* with an admissible heuristic.
    let preset = args.preset.map(|preset| match preset {
        PresetArg::SatHadd => (SearchArg::Gbfs, HeuristicKind::Hadd, HelpfulMode::Prune),
        PresetArg::SatHmrp => (SearchArg::Gbfs, HeuristicKind::Hmrp, HelpfulMode::Off),
        PresetArg::SatHmrph => (SearchArg::Gbfs, HeuristicKind::Hmrp, HelpfulMode::Prune),
        PresetArg::OptHmax => (SearchArg::Astar, HeuristicKind::Hmax, HelpfulMode::Prune),
        PresetArg::OptBlind => (SearchArg::Astar, HeuristicKind::Blind, HelpfulMode::Prune),
    });
    // The default portfolio picks its own heuristics and helpful modes, so
    // asking for one of those alone means one greedy search with it.
    let wants_greedy =
        args.heuristic.is_some() || args.helpful.is_some() || args.alternation || args.novelty;
    let search = match (args.search, preset) {
        (Some(search), _) => search,
        (None, Some((search, _, _))) => search,
        (None, None) if wants_greedy => SearchArg::Gbfs,
        (None, None) => SearchArg::Auto,
    };
    let heuristic = match (args.heuristic, preset) {
        (Some(heuristic), _) => match heuristic {
            HeuristicArg::Blind => HeuristicKind::Blind,
            HeuristicArg::Hmax => HeuristicKind::Hmax,
            HeuristicArg::Hadd => HeuristicKind::Hadd,
            HeuristicArg::Hmrp => HeuristicKind::Hmrp,
            HeuristicArg::Hlp => HeuristicKind::Hlp,
        },
        (None, Some((_, heuristic, _))) => heuristic,
        (None, None) => HeuristicKind::Hmrp,
    };
    let helpful = match (args.helpful, preset) {
        (Some(helpful), _) => match helpful {
            HelpfulArg::Off => HelpfulMode::Off,
            HelpfulArg::Prune => HelpfulMode::Prune,
            HelpfulArg::DualQueue => HelpfulMode::DualQueue,
        },
        (None, Some((_, _, helpful))) => helpful,
        (None, None) => HelpfulMode::Prune,
    };
    let tie_breaking = match args.tie_breaking {
        Some(TieBreakingArg::Fifo) => TieBreaking::Fifo,
        Some(TieBreakingArg::Lifo) | None => TieBreaking::Lifo,
    };
    if let Some(weight) = args.weight {
        if !(weight.is_finite() && weight >= 1.0) {
            return Err(CliError::usage(format!(
                "--weight must be a number >= 1, found {weight}"
            )));
        }
    }
    let given = [
        ("--heuristic", args.heuristic.is_some()),
        ("--preset", args.preset.is_some()),
        ("--helpful", args.helpful.is_some()),
        ("--weight", args.weight.is_some()),
        ("--alternation", args.alternation),
        ("--novelty", args.novelty),
    ];
    let (engine, uses): (Engine, &[&str]) = match search {
        SearchArg::Auto => (Engine::Auto(Portfolio { tie_breaking }), &[]),
        SearchArg::Gbfs => (
            Engine::Greedy(Greedy {
                heuristic,
                helpful,
                alternation: args.alternation,
                novelty: args.novelty,
                tie_breaking,
            }),
            &[
                "--heuristic",
                "--preset",
                "--helpful",
                "--alternation",
                "--novelty",
            ],
        ),
        SearchArg::LazyGbfs => (
            // Lazy search has a preferred list but never prunes: `prune`
            // and `dual-queue` both mean that list.
            Engine::Lazy(Lazy {
                heuristic,
                preferred: helpful != HelpfulMode::Off,
                tie_breaking,
            }),
            &["--heuristic", "--preset", "--helpful"],
        ),
        SearchArg::Wastar => (
            Engine::WeightedAStar(WeightedAStar {
                w: args.weight.unwrap_or(2.0),
                heuristic,
                helpful,
                tie_breaking,
            }),
            &["--heuristic", "--preset", "--helpful", "--weight"],
        ),
        SearchArg::Astar => (
            Engine::AStar(AStar {
                heuristic,
                tie_breaking,
            }),
            &["--heuristic", "--preset"],
        ),
    };
    if let Some((flag, _)) = given
        .iter()
        .find(|(flag, given)| *given && !uses.contains(flag))
    {
        let origin = match (args.search, args.preset) {
            (Some(_), _) => String::new(),
            (None, Some(preset)) => match preset.to_possible_value() {
                Some(value) => format!(" (what '--preset {}' runs)", value.get_name()),
                None => String::new(),
            },
            (None, None) => " (the default)".to_owned(),
        };
        return Err(CliError::usage(format!(
            "the argument '{flag}' cannot be used with '--search {}'{origin}; {}",
            engine.name(),
            users(flag)
        )));
    }
    heuristic_reads_flags(args, heuristic)?;
    Ok(engine)
}

/// Refuses the engine flags that `--heuristic` gives nothing to act on:
/// blind computes no helpful actions, and only hadd and hmrp give two
/// values to alternate between. Runs after the engine's own check, so a
/// flag given here is one the engine reads.
fn heuristic_reads_flags(args: &PlanArgs, heuristic: HeuristicKind) -> Result<(), CliError> {
    let Some(chosen) = args.heuristic.and_then(|it| it.to_possible_value()) else {
        return Ok(());
    };
    let refused = if heuristic == HeuristicKind::Blind
        && args.helpful.is_some_and(|it| it != HelpfulArg::Off)
    {
        Some(("--helpful", "blind computes no helpful actions"))
    } else if args.alternation && !matches!(heuristic, HeuristicKind::Hadd | HeuristicKind::Hmrp) {
        Some((
            "--alternation",
            "only hadd and hmrp give two values to alternate between",
        ))
    } else {
        None
    };
    match refused {
        Some((flag, why)) => Err(CliError::usage(format!(
            "the argument '{flag}' cannot be used with '--heuristic {}'; {why}",
            chosen.get_name()
        ))),
        None => Ok(()),
    }
}

/// Which engines read `flag`, for the message refusing it.
fn users(flag: &str) -> &'static str {
    match flag {
        "--weight" => "only wastar uses it",
        "--alternation" | "--novelty" => "only gbfs uses it",
        "--helpful" => "gbfs, lazy-gbfs and wastar use it",
        _ => "gbfs, lazy-gbfs, wastar and astar use it",
    }
}
