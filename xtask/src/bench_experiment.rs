//! `cargo xtask bench experiment`: the paper's procedure
//! (`pddl-refine experiment --scenario all`) over a range of seeds, noise-free
//! and with the simulated NAO sensor noise, one child process per seed
//! (`--jobs` at a time); each child's `report.json` is read back and the
//! issue's targets are checked per seed, so a result that holds at one
//! lucky seed only shows as such.
//!
//! Output: a progress line per seed on stderr, the tables on stdout and in
//! `target/bench/experiment-<timestamp>.md`; each seed's output folder under
//! `target/bench/experiment-<timestamp>/seed-<S>/`.

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};

use serde::Deserialize;

use crate::{table, TaskError};

/// Flags of `bench experiment`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Seeds: a range `1-10`, a list `1,4,9` or both `1-5,9`.
    #[arg(long, default_value = "1-10")]
    seeds: String,
    /// `off`, `nao` or `both` (as `pddl-refine experiment --noise`).
    #[arg(long, default_value = "both")]
    noise: String,
    /// Scenarios (as `pddl-refine experiment --scenario`: `all`, or a
    /// comma-separated list such as `distance,angle`).
    #[arg(long, default_value = "all")]
    scenario: String,
    /// Episodes per scenario.
    #[arg(long, default_value_t = 100)]
    episodes: usize,
    /// Extra flags for every `pddl-refine experiment` run (e.g.
    /// `--extra=--learner=version-space`), repeatable.
    #[arg(long, allow_hyphen_values = true)]
    extra: Vec<String>,
    /// Our binary (default: target/release/pddl-refine, rebuilt first).
    #[arg(long)]
    ours: Option<PathBuf>,
    /// Seeds run at a time.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

/// One scenario row of a child's `report.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct ScenarioRow {
    /// `distance`, `angle`, `collective`, `group`.
    pub name: String,
    /// Failures of the pass without ADKRA.
    pub failures_without: usize,
    /// Failures of the learning pass.
    pub failures_learning: usize,
    /// Failures of the repeat pass.
    pub failures_repeat: usize,
    /// Table 1 precision (`None`: no failure observation).
    pub precision: Option<f64>,
    /// Table 1 TPR.
    pub tpr: Option<f64>,
    /// Repeat-pass episodes the refined knowledge had no plan for.
    #[serde(default)]
    pub repeat_refused: Option<usize>,
    /// Episodes the true robot cannot do at all.
    #[serde(default)]
    pub truly_impossible: Option<usize>,
    /// Repeat-pass refusals of episodes the true robot can do.
    #[serde(default)]
    pub over_cautious: Option<usize>,
    /// Episodes the true robot can do.
    #[serde(default)]
    pub truly_feasible: Option<usize>,
    /// The pooled table's counts (absent from older reports: 0).
    #[serde(flatten)]
    pub counts: PoolCounts,
}

/// The counts of one row that add up over seeds.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct PoolCounts {
    /// Episodes per pass.
    #[serde(default)]
    pub episodes: usize,
    /// Table 1 counts of the learning pass.
    #[serde(default)]
    pub tp: u64,
    #[serde(default)]
    pub fp: u64,
    #[serde(default, rename = "fn")]
    pub fn_: u64,
    /// Probes taken, and the ones that failed.
    #[serde(default)]
    pub probes: usize,
    #[serde(default)]
    pub probe_failures: usize,
    /// Walks repeated because of the reading on arrival, per pass.
    #[serde(default)]
    pub reapproaches_learning: usize,
    #[serde(default)]
    pub reapproaches_repeat: usize,
}

#[derive(Debug, Deserialize)]
struct Report {
    scenarios: Vec<ScenarioRow>,
    #[serde(default)]
    noisy_scenarios: Vec<ScenarioRow>,
}

/// One seed's results: noise-free rows and noisy rows (either may be empty).
#[derive(Debug, Clone)]
pub struct SeedResult {
    /// The seed.
    pub seed: u64,
    /// Noise-free rows.
    pub exact: Vec<ScenarioRow>,
    /// Rows with the simulated NAO sensor noise.
    pub noisy: Vec<ScenarioRow>,
}

/// Parses `1-10`, `1,4,9`, `1-5,9`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, TaskError> {
    let bad = || TaskError(format!("bad --seeds `{text}`: expected e.g. 1-10 or 1,4,9"));
    let mut res = Vec::new();
    for item in text.split(',').map(str::trim).filter(|it| !it.is_empty()) {
        match item.split_once('-') {
            Some((low, high)) => {
                let low: u64 = low.trim().parse().map_err(|_| bad())?;
                let high: u64 = high.trim().parse().map_err(|_| bad())?;
                if high < low {
                    return Err(bad());
                }
                res.extend(low..=high);
            }
            None => res.push(item.parse().map_err(|_| bad())?),
        }
    }
    if res.is_empty() {
        return Err(bad());
    }
    res.dedup();
    Ok(res)
}

/// Runs the sweep.
pub fn run(args: Args) -> Result<(), TaskError> {
    let seeds = parse_seeds(&args.seeds)?;
    if !["off", "nao", "both"].contains(&args.noise.as_str()) {
        return Err(TaskError(format!(
            "bad --noise `{}`: expected off, nao or both",
            args.noise
        )));
    }
    let root = crate::workspace_root();
    let ours = crate::ours_binary(args.ours.clone())?;
    if !ours.is_file() {
        return Err(TaskError(format!("`{}` not found", ours.display())));
    }
    let stamp = crate::timestamp();
    let out_dir = root.join(format!("target/bench/experiment-{stamp}"));
    std::fs::create_dir_all(&out_dir).map_err(|err| TaskError::io("create", &out_dir, err))?;

    let queue = Arc::new(Mutex::new(seeds.iter().copied().collect::<VecDeque<_>>()));
    let results = Arc::new(Mutex::new(Vec::new()));
    let started = std::time::Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.max(1) {
            let queue = Arc::clone(&queue);
            let results = Arc::clone(&results);
            let (ours, out_dir, args) = (&ours, &out_dir, &args);
            scope.spawn(move || {
                // The lock is released before the seed runs (a guard in
                // the `while let` scrutinee would live through the body).
                let next = || queue.lock().ok().and_then(|mut it| it.pop_front());
                while let Some(seed) = next() {
                    let res = run_seed(ours, out_dir, seed, args);
                    match &res {
                        Ok(_) => eprintln!(
                            "seed {seed} done ({:.0} s so far)",
                            started.elapsed().as_secs_f64()
                        ),
                        Err(err) => eprintln!("seed {seed}: {err}"),
                    }
                    if let Ok(mut all) = results.lock() {
                        all.push(res);
                    }
                }
            });
        }
    });
    let mut collected = Vec::new();
    let finished = Arc::try_unwrap(results)
        .ok()
        .and_then(|it| it.into_inner().ok())
        .unwrap_or_default();
    for res in finished {
        collected.push(res?);
    }
    collected.sort_by_key(|it| it.seed);

    let mut text = format!(
        "# `pddl-refine experiment --scenario {} --episodes {}{}` over seeds {}\n\n",
        args.scenario,
        args.episodes,
        args.extra
            .iter()
            .map(|it| format!(" {it}"))
            .collect::<String>(),
        args.seeds
    );
    text.push_str(&render(&collected));
    let _ = writeln!(
        text,
        "\n{} seeds in {:.0} s; outputs in `{}`",
        collected.len(),
        started.elapsed().as_secs_f64(),
        out_dir.display()
    );
    let md_path = root.join(format!("target/bench/experiment-{stamp}.md"));
    std::fs::write(&md_path, &text).map_err(|err| TaskError::io("write", &md_path, err))?;
    println!("{text}");
    Ok(())
}

fn run_seed(ours: &Path, out_dir: &Path, seed: u64, args: &Args) -> Result<SeedResult, TaskError> {
    let dir = out_dir.join(format!("seed-{seed}"));
    let output = Command::new(ours)
        .arg("experiment")
        .args(["--scenario", &args.scenario])
        .args(["--episodes", &args.episodes.to_string()])
        .args(["--seed", &seed.to_string()])
        .args(["--noise", &args.noise])
        .arg("--out")
        .arg(&dir)
        .args(&args.extra)
        .output()
        .map_err(|err| TaskError::io("run", ours, err))?;
    if !output.status.success() {
        return Err(TaskError(format!(
            "seed {seed}: `{}` exited with {}: {}",
            ours.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    let report_path = dir.join("report.json");
    let report_text = std::fs::read_to_string(&report_path)
        .map_err(|err| TaskError::io("read", &report_path, err))?;
    let report: Report = serde_json::from_str(&report_text)
        .map_err(|err| TaskError(format!("{}: {err}", report_path.display())))?;
    // With one noise setting its rows are `scenarios`; with `both`,
    // `scenarios` is noise-free and `noisy_scenarios` noisy.
    let (exact, noisy) = match args.noise.as_str() {
        "nao" => (Vec::new(), report.scenarios),
        "off" => (report.scenarios, Vec::new()),
        _ => (report.scenarios, report.noisy_scenarios),
    };
    Ok(SeedResult { seed, exact, noisy })
}

/// The bars for one noise setting.
#[derive(Debug, Clone, Copy)]
struct Bars {
    repeat: usize,
    precision: f64,
    tpr: Option<f64>,
    /// Over-caution: refused episodes the true robot can do, as a share
    /// of those it can do (issue 25).
    over_caution: f64,
}

const EXACT_BARS: Bars = Bars {
    repeat: 0,
    precision: 0.98,
    tpr: Some(0.98),
    over_caution: 0.0,
};
const NOISY_BARS: Bars = Bars {
    repeat: 3,
    precision: 0.90,
    tpr: Some(0.90),
    over_caution: 0.05,
};

/// Whether a row's over-caution meets the bar; unknown truth counts as met
/// (older reports do not say).
fn caution_met(row: &ScenarioRow, bar: f64) -> bool {
    match (row.over_cautious, row.truly_feasible) {
        (Some(over), Some(feasible)) if feasible > 0 => over as f64 <= bar * feasible as f64,
        _ => true,
    }
}

/// Whether a rate meets a bar; no failure observation at all (nothing to
/// detect) counts as met, since nothing was blamed wrongly.
fn rate_met(value: Option<f64>, bar: f64) -> bool {
    value.is_none_or(|it| it >= bar)
}

fn percent(value: Option<f64>) -> String {
    value.map_or_else(|| "-".to_string(), |it| format!("{:.0}", 100.0 * it))
}

fn percent_1(value: Option<f64>) -> String {
    value.map_or_else(|| "-".to_string(), |it| format!("{:.1}%", 100.0 * it))
}

/// Both tables (noise-free, noisy) as markdown.
pub fn render(results: &[SeedResult]) -> String {
    let mut res = String::new();
    for (label, bars, pick) in [
        (
            "noise-free",
            EXACT_BARS,
            (|it: &SeedResult| &it.exact) as fn(&SeedResult) -> &Vec<ScenarioRow>,
        ),
        (
            "simulated NAO sensor noise",
            NOISY_BARS,
            |it: &SeedResult| &it.noisy,
        ),
    ] {
        if results.iter().all(|it| pick(it).is_empty()) {
            continue;
        }
        let _ = writeln!(res, "## {label}\n");
        let tpr_note = bars
            .tpr
            .map_or(String::new(), |it| format!(", TPR >= {:.0}%", 100.0 * it));
        let _ = writeln!(
            res,
            "Cells: failures without/learning/repeat, precision %, TPR %, repeat refusals (truly impossible) c over-cautious (refusals of episodes the true robot can do). \
             Targets: repeat failures <= {}, precision >= {:.0}%{tpr_note}, over-caution <= {:.0}% of feasible.\n",
            bars.repeat,
            100.0 * bars.precision,
            100.0 * bars.over_caution
        );
        res.push_str(&pooled_table(results, bars, pick));
        res.push('\n');
        res.push_str(&seed_table(results, bars, pick));
        res.push('\n');
    }
    res
}

/// Every seed's episodes of a scenario as one run: the bars are
/// rates, which one seed's 100 episodes measure too coarsely.
fn pooled_table(
    results: &[SeedResult],
    bars: Bars,
    pick: fn(&SeedResult) -> &Vec<ScenarioRow>,
) -> String {
    let header: Vec<String> = [
        "pooled",
        "seeds",
        "over-caution",
        "repeat F/100",
        "with probe F",
        "precision",
        "TPR",
        "learning F/100",
        "probes (failed)",
        "re-approaches/100 learning, repeat",
        "bars",
    ]
    .into_iter()
    .map(str::to_owned)
    .collect();
    let mut names: Vec<&str> = Vec::new();
    for row in results.iter().flat_map(|it| pick(it).iter()) {
        if !names.contains(&row.name.as_str()) {
            names.push(&row.name);
        }
    }
    let rows = names
        .iter()
        .map(|name| {
            let of_name: Vec<&ScenarioRow> = results
                .iter()
                .flat_map(|it| pick(it).iter())
                .filter(|row| row.name == *name)
                .collect();
            pooled_row(name, &of_name, bars)
        })
        .collect::<Vec<_>>();
    format!(
        "Pooled over the seeds: over-caution = refused feasible / feasible; failures and re-approaches per 100 tasks of the pass; precision and TPR from the summed learning-pass counts. Bars: over-caution <= {:.0}%, repeat failures with probe failures <= {} per 100, precision and TPR >= {:.0}%.\n\n{}",
        100.0 * bars.over_caution,
        bars.repeat,
        100.0 * bars.precision,
        table::markdown(&header, &rows)
    )
}

fn pooled_row(name: &str, rows: &[&ScenarioRow], bars: Bars) -> Vec<String> {
    let sum = |field: fn(&ScenarioRow) -> usize| rows.iter().map(|it| field(it)).sum::<usize>();
    let tasks = sum(|it| it.counts.episodes).max(1) as f64;
    let per_100 = |count: usize| 100.0 * count as f64 / tasks;
    let refused = sum(|it| it.over_cautious.unwrap_or(0));
    let feasible = sum(|it| it.truly_feasible.unwrap_or(0));
    let caution = (feasible > 0).then(|| refused as f64 / feasible as f64);
    let repeat = sum(|it| it.failures_repeat);
    let probe_failures = sum(|it| it.counts.probe_failures);
    let (tp, fp, fn_) = rows.iter().fold((0, 0, 0), |(tp, fp, fn_), it| {
        (tp + it.counts.tp, fp + it.counts.fp, fn_ + it.counts.fn_)
    });
    let rate = |num: u64, den: u64| (den > 0).then(|| num as f64 / den as f64);
    let precision = rate(tp, tp + fp);
    let tpr = rate(tp, tp + fn_);
    let met = caution.is_some_and(|it| it <= bars.over_caution + 1e-9)
        && per_100(repeat + probe_failures) <= bars.repeat as f64 + 1e-9
        && rate_met(precision, bars.precision)
        && bars.tpr.is_none_or(|bar| rate_met(tpr, bar));
    vec![
        name.to_owned(),
        rows.len().to_string(),
        caution.map_or("?".into(), |it| {
            format!("{:.2}% ({refused}/{feasible})", 100.0 * it)
        }),
        format!("{:.2}", per_100(repeat)),
        format!("{:.2}", per_100(repeat + probe_failures)),
        percent_1(precision),
        percent_1(tpr),
        format!("{:.2}", per_100(sum(|it| it.failures_learning))),
        format!("{} ({probe_failures})", sum(|it| it.counts.probes)),
        format!(
            "{:.1}, {:.1}",
            per_100(sum(|it| it.counts.reapproaches_learning)),
            per_100(sum(|it| it.counts.reapproaches_repeat))
        ),
        if met { "met" } else { "**NOT MET**" }.to_owned(),
    ]
}

fn seed_table(
    results: &[SeedResult],
    bars: Bars,
    pick: fn(&SeedResult) -> &Vec<ScenarioRow>,
) -> String {
    let names: Vec<String> = results
        .iter()
        .flat_map(|it| pick(it).iter().map(|row| row.name.clone()))
        .fold(Vec::new(), |mut acc, name| {
            if !acc.contains(&name) {
                acc.push(name);
            }
            acc
        });
    let mut header = vec!["seed".to_string()];
    header.extend(names.iter().cloned());
    header.push("all targets".to_string());
    let mut rows = Vec::new();
    let repeat_met = |row: &ScenarioRow| row.failures_repeat <= bars.repeat;
    let precision_met = |row: &ScenarioRow| rate_met(row.precision, bars.precision);
    let tpr_met = |row: &ScenarioRow| bars.tpr.is_none_or(|bar| rate_met(row.tpr, bar));
    let cautious_met = |row: &ScenarioRow| caution_met(row, bars.over_caution);
    let every = |row: &ScenarioRow| {
        repeat_met(row) && precision_met(row) && tpr_met(row) && cautious_met(row)
    };
    for result in results {
        let scenario_rows = pick(result);
        let mut cells = vec![result.seed.to_string()];
        for name in &names {
            let cell = scenario_rows
                .iter()
                .find(|it| &it.name == name)
                .map_or_else(
                    || "-".to_string(),
                    |row| {
                        let ok = every(row);
                        format!(
                            "{}/{}/{} P{} T{} r{}({}) c{}{}",
                            row.failures_without,
                            row.failures_learning,
                            row.failures_repeat,
                            percent(row.precision),
                            percent(row.tpr),
                            row.repeat_refused.map_or("?".into(), |it| it.to_string()),
                            row.truly_impossible.map_or("?".into(), |it| it.to_string()),
                            row.over_cautious.map_or("?".into(), |it| it.to_string()),
                            if ok { "" } else { " **x**" }
                        )
                    },
                );
            cells.push(cell);
        }
        let all = scenario_rows.len() == names.len() && scenario_rows.iter().all(every);
        cells.push(if all { "met" } else { "NOT MET" }.to_string());
        rows.push(cells);
    }
    // How many seeds meet each target in every scenario.
    let n_seeds = results.len();
    let count = |met: &dyn Fn(&ScenarioRow) -> bool| {
        results
            .iter()
            .filter(|it| !pick(it).is_empty() && pick(it).iter().all(met))
            .count()
    };
    let mut summary = vec![
        (
            format!("repeat failures <= {}", bars.repeat),
            count(&repeat_met),
        ),
        (
            format!("precision >= {:.0}%", 100.0 * bars.precision),
            count(&precision_met),
        ),
    ];
    if let Some(bar) = bars.tpr {
        summary.push((format!("TPR >= {:.0}%", 100.0 * bar), count(&tpr_met)));
    }
    summary.push((
        format!("over-caution <= {:.0}%", 100.0 * bars.over_caution),
        count(&cautious_met),
    ));
    summary.push(("all".to_string(), count(&every)));
    let mut summary_cells = vec!["**seeds met**".to_string()];
    for name in &names {
        let rows_of = |it: &SeedResult| pick(it).iter().find(|row| &row.name == name).cloned();
        let met = results
            .iter()
            .filter_map(rows_of)
            .filter(|row| every(row))
            .count();
        summary_cells.push(format!("{met}/{n_seeds}"));
    }
    summary_cells.push(
        summary
            .iter()
            .map(|(name, met)| format!("{name}: {met}/{n_seeds}"))
            .collect::<Vec<_>>()
            .join("; "),
    );
    rows.push(summary_cells);
    table::markdown(&header, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, repeat: usize, precision: Option<f64>) -> ScenarioRow {
        ScenarioRow {
            name: name.into(),
            failures_without: 40,
            failures_learning: 3,
            failures_repeat: repeat,
            precision,
            tpr: precision,
            repeat_refused: Some(5),
            truly_impossible: Some(5),
            over_cautious: Some(0),
            truly_feasible: Some(95),
            counts: PoolCounts {
                episodes: 100,
                tp: 3,
                fp: 0,
                fn_: 0,
                probes: 1,
                probe_failures: 1,
                reapproaches_learning: 2,
                reapproaches_repeat: 1,
            },
        }
    }

    #[test]
    fn the_pooled_table_sums_the_seeds_before_dividing() {
        let mut feasible = row("distance", 2, Some(1.0));
        feasible.over_cautious = Some(4);
        feasible.truly_feasible = Some(50);
        let results = vec![
            SeedResult {
                seed: 1,
                exact: Vec::new(),
                noisy: vec![row("distance", 3, Some(1.0))],
            },
            SeedResult {
                seed: 2,
                exact: Vec::new(),
                noisy: vec![feasible],
            },
        ];
        let text = render(&results);
        // 4 refused of 145 feasible; (3 + 2) repeat failures and 2 probe
        // failures in 200 tasks.
        assert!(
            text.contains(
                "| distance | 2 | 2.76% (4/145) | 2.50 | 3.50 | 100.0% | 100.0% | 3.00 | 2 (2) | 2.0, 1.0 | **NOT MET** |"
            ),
            "{text}"
        );
    }

    #[test]
    fn seeds_parse_as_ranges_and_lists() {
        assert_eq!(parse_seeds("1-3,7").ok(), Some(vec![1, 2, 3, 7]));
        assert_eq!(parse_seeds("4").ok(), Some(vec![4]));
        assert!(parse_seeds("3-1").is_err());
        assert!(parse_seeds("x").is_err());
    }

    #[test]
    fn the_summary_counts_seeds_meeting_each_target() {
        let results = vec![
            SeedResult {
                seed: 1,
                exact: vec![row("distance", 0, Some(1.0)), row("angle", 0, None)],
                noisy: vec![row("distance", 3, Some(0.95))],
            },
            SeedResult {
                seed: 2,
                exact: vec![row("distance", 1, Some(1.0)), row("angle", 0, Some(0.5))],
                noisy: vec![row("distance", 4, Some(0.95))],
            },
        ];
        let text = render(&results);
        assert!(
            text.contains("| **seeds met** | 1/2 | 1/2 | repeat failures <= 0: 1/2; precision >= 98%: 1/2; TPR >= 98%: 1/2; over-caution <= 0%: 2/2; all: 1/2 |"),
            "{text}"
        );
        assert!(
            text.contains(
                "| 2 | 40/3/1 P100 T100 r5(5) c0 **x** | 40/3/0 P50 T50 r5(5) c0 **x** | NOT MET |"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "repeat failures <= 3: 1/2; precision >= 90%: 2/2; TPR >= 90%: 2/2; over-caution <= 5%: 2/2; all: 1/2"
            ),
            "{text}"
        );
    }
}
