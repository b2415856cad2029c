//! A fuzzing campaign: mutants drawn from seed pairs, judged in parallel,
//! the failing ones written out as repro folders, and a summary.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::mutate::{self, Kind};
use crate::oracle::{Class, Judgement, Oracle};
use crate::rng::Rng;
use crate::seeds::SeedPair;

/// What to run.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// The files mutants are made from (sorted, so a seed means the same
    /// mutants wherever the same benchmark files are).
    pub seeds: Vec<SeedPair>,
    /// The campaign's seed.
    pub seed: u64,
    /// The mutant numbers to run (`0..N`, or one to reproduce it).
    pub indices: Vec<u64>,
    /// Mutants judged at a time.
    pub jobs: usize,
    /// How the binary is run and judged.
    pub oracle: Oracle,
    /// Scratch space; each mutant gets a folder there while it runs.
    pub work_dir: PathBuf,
    /// Where failing mutants are written, one folder each.
    pub out_dir: Option<PathBuf>,
    /// Write every mutant there, not only the failing ones (to see what
    /// the fuzzer makes and what the commands say to it).
    pub keep_all: bool,
    /// The command line that makes the same mutants (`cargo xtask fuzz
    /// --seed S ...`); each repro folder says it with its `--only I`.
    pub again: String,
}

/// One mutant: which files it came from and what was done to them.
#[derive(Clone, Debug)]
pub struct Mutant {
    /// Its number in the campaign.
    pub index: u64,
    /// The pair it was made from.
    pub pair: SeedPair,
    /// The mutations, in order, each with the file it changed.
    pub steps: Vec<String>,
    /// The domain's text after the mutations.
    pub domain: Vec<u8>,
    /// The problem's text after the mutations.
    pub problem: Vec<u8>,
}

/// A mutant and its judgement.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The mutant.
    pub mutant: Mutant,
    /// What the commands did and which properties broke.
    pub judgement: Judgement,
    /// The repro folder, when it failed (or `keep_all`) and an output
    /// folder was given.
    pub folder: Option<PathBuf>,
}

/// The seed pairs grouped by set and domain, so every set and every
/// domain is drawn equally often however many problems each has (the
/// classical set has 147 domain folders, the temporal one 9).
struct Groups<'a> {
    sets: Vec<Vec<Vec<&'a SeedPair>>>,
}

impl<'a> Groups<'a> {
    fn new(seeds: &'a [SeedPair]) -> Groups<'a> {
        let mut map: BTreeMap<&str, BTreeMap<&str, Vec<&SeedPair>>> = BTreeMap::new();
        for pair in seeds {
            map.entry(&pair.set)
                .or_default()
                .entry(&pair.domain_name)
                .or_default()
                .push(pair);
        }
        Groups {
            sets: map
                .into_values()
                .map(|domains| domains.into_values().collect())
                .collect(),
        }
    }

    fn draw(&self, rng: &mut Rng) -> &'a SeedPair {
        let set = rng.pick(&self.sets);
        let domain = rng.pick(set);
        domain[rng.below(domain.len())]
    }
}

/// Mutant `index` of the campaign `seed` over `seeds`; the same arguments
/// give the same mutant.
pub fn make_mutant(seeds: &[SeedPair], seed: u64, index: u64) -> io::Result<Mutant> {
    let groups = Groups::new(seeds);
    make_from(&groups, seed, index)
}

fn make_from(groups: &Groups<'_>, seed: u64, index: u64) -> io::Result<Mutant> {
    let mut rng = Rng::for_mutant(seed, index);
    let pair = groups.draw(&mut rng).clone();
    let mut domain = std::fs::read(&pair.domain_path)?;
    let mut problem = std::fs::read(&pair.problem_path)?;
    // Mostly one mutation, so a failure has one cause; sometimes more, as
    // real edits pile up.
    let count = 1 + usize::from(rng.chance(1, 4)) + usize::from(rng.chance(1, 20));
    let mut steps = Vec::new();
    for _ in 0..count {
        let (name, text) = if rng.chance(1, 2) {
            ("domain.pddl", &mut domain)
        } else {
            ("problem.pddl", &mut problem)
        };
        // A kind that finds nothing to change (no number in a classical
        // file) gives way to another.
        for _ in 0..20 {
            let kind = *rng.pick(&Kind::ALL);
            if let Some((new, what)) = mutate::apply(kind, text, &mut rng) {
                *text = new;
                steps.push(format!("{name}: {what}"));
                break;
            }
        }
    }
    Ok(Mutant {
        index,
        pair,
        steps,
        domain,
        problem,
    })
}

impl Campaign {
    /// Runs every mutant, `jobs` at a time, calling `progress` after each
    /// (from the worker threads), and sums up. Results are in mutant order
    /// whatever the number of jobs.
    pub fn run(&self, progress: &(dyn Fn(&Outcome) + Sync)) -> io::Result<Summary> {
        if self.seeds.is_empty() {
            return Err(io::Error::other("no seed files to mutate"));
        }
        std::fs::create_dir_all(&self.work_dir)?;
        if let Some(out) = &self.out_dir {
            std::fs::create_dir_all(out)?;
        }
        let groups = Groups::new(&self.seeds);
        let next = AtomicUsize::new(0);
        let outcomes: Mutex<Vec<Outcome>> = Mutex::new(Vec::new());
        let error: Mutex<Option<io::Error>> = Mutex::new(None);
        std::thread::scope(|scope| {
            for _ in 0..self.jobs.max(1) {
                scope.spawn(|| loop {
                    let at = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = self.indices.get(at) else {
                        break;
                    };
                    if lock(&error).is_some() {
                        break;
                    }
                    match self.one(&groups, index) {
                        Ok(outcome) => {
                            progress(&outcome);
                            lock(&outcomes).push(outcome);
                        }
                        Err(err) => {
                            lock(&error).get_or_insert(err);
                            break;
                        }
                    }
                });
            }
        });
        if let Some(err) = lock(&error).take() {
            return Err(err);
        }
        let mut outcomes = std::mem::take(&mut *lock(&outcomes));
        outcomes.sort_by_key(|it| it.mutant.index);
        Ok(Summary::of(outcomes))
    }

    fn one(&self, groups: &Groups<'_>, index: u64) -> io::Result<Outcome> {
        let mutant = make_from(groups, self.seed, index)?;
        let dir = self.work_dir.join(format!("{index:06}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join("domain.pddl"), &mutant.domain)?;
        std::fs::write(dir.join("problem.pddl"), &mutant.problem)?;
        let judgement = self.oracle.judge(&dir, index)?;
        let folder = match &self.out_dir {
            Some(out) if self.keep_all || !judgement.failures.is_empty() => {
                let folder = out.join(format!("{index:06}"));
                write_repro(&folder, &dir, &mutant, &judgement, &self.again)?;
                Some(folder)
            }
            _ => None,
        };
        std::fs::remove_dir_all(&dir)?;
        Ok(Outcome {
            mutant,
            judgement,
            folder,
        })
    }
}

/// Judges `folder/domain.pddl` and `folder/problem.pddl` (a repro folder
/// of an earlier run, or `../shared/input-defects/NN`) once per plan
/// format, in a copy under `work_dir` so the folder itself is left as it
/// is; the failures of all the formats together.
pub fn judge_folder(oracle: &Oracle, folder: &Path, work_dir: &Path) -> io::Result<Judgement> {
    let mut res = Judgement::default();
    for turn in 0..oracle.plan_formats.len().max(1) as u64 {
        let _ = std::fs::remove_dir_all(work_dir);
        std::fs::create_dir_all(work_dir)?;
        for name in ["domain.pddl", "problem.pddl"] {
            std::fs::copy(folder.join(name), work_dir.join(name))?;
        }
        let judgement = oracle.judge(work_dir, turn)?;
        for failure in judgement.failures {
            if !res.failures.contains(&failure) {
                res.failures.push(failure);
            }
        }
        res.runs.extend(judgement.runs);
    }
    let _ = std::fs::remove_dir_all(work_dir);
    Ok(res)
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    // A worker that panicked has already failed the run; its data is
    // still whole (every push is one call).
    mutex.lock().unwrap_or_else(|it| it.into_inner())
}

/// A folder as in `../shared/input-defects`: the two files, the plan, and
/// `what.txt` with the commands and what they did.
fn write_repro(
    folder: &Path,
    work: &Path,
    mutant: &Mutant,
    judgement: &Judgement,
    again: &str,
) -> io::Result<()> {
    let _ = std::fs::remove_dir_all(folder);
    std::fs::create_dir_all(folder)?;
    for name in ["domain.pddl", "problem.pddl", "plan.txt", "empty-plan.txt"] {
        if work.join(name).is_file() {
            std::fs::copy(work.join(name), folder.join(name))?;
        }
    }
    let mut what = String::new();
    let _ = writeln!(
        what,
        "mutant {} (again: {again} --only {})",
        mutant.index, mutant.index
    );
    let _ = writeln!(
        what,
        "from {} ({} and {})",
        mutant.pair.label(),
        mutant.pair.domain_path.display(),
        mutant.pair.problem_path.display()
    );
    for step in &mutant.steps {
        let _ = writeln!(what, "mutation: {step}");
    }
    let _ = writeln!(what, "\nfailures:");
    for failure in &judgement.failures {
        let _ = writeln!(what, "- {}: {}", failure.kind, failure.detail);
    }
    let _ = writeln!(
        what,
        "\ncommands (run in this folder with the binary as pddl-refine):"
    );
    for run in &judgement.runs {
        let _ = writeln!(
            what,
            "\n$ pddl-refine {}\n{} after {:.2} s",
            run.args.join(" "),
            run.end,
            run.wall.as_secs_f64()
        );
        for (name, text) in [("stdout", &run.stdout), ("stderr", &run.stderr)] {
            if text.trim().is_empty() {
                continue;
            }
            let _ = writeln!(what, "--- {name}:");
            let lines: Vec<&str> = text.lines().collect();
            for line in lines.iter().take(40) {
                // A NUL the mutant put in a file comes back in quoted
                // source lines; spelled out, what.txt stays a text file.
                let line: String = line.chars().take(300).collect();
                let _ = writeln!(what, "{}", line.replace('\0', "\\0"));
            }
            if lines.len() > 40 {
                let _ = writeln!(what, "... ({} more lines)", lines.len() - 40);
            }
        }
    }
    std::fs::write(folder.join("what.txt"), what)
}

/// Counts over a campaign.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Every mutant's outcome, in mutant order.
    pub outcomes: Vec<Outcome>,
    /// Commands run.
    pub runs: usize,
    /// Mutants `check` accepted (exit 0) and refused (exit 1).
    pub check_verdicts: (usize, usize),
    /// Mutants `plan` printed a plan for.
    pub planned: usize,
    /// Failures per kind (a kind counts once per mutant and command).
    pub kinds: BTreeMap<(Class, String), usize>,
}

impl Summary {
    fn of(outcomes: Vec<Outcome>) -> Summary {
        let mut res = Summary::default();
        for outcome in &outcomes {
            let runs = &outcome.judgement.runs;
            res.runs += runs.len();
            match runs.first().and_then(|it| it.code()) {
                Some(0) => res.check_verdicts.0 += 1,
                Some(1) => res.check_verdicts.1 += 1,
                _ => {}
            }
            if runs.get(1).and_then(|it| it.code()) == Some(0) {
                res.planned += 1;
            }
            for failure in &outcome.judgement.failures {
                *res.kinds
                    .entry((failure.class(), failure.kind.clone()))
                    .or_default() += 1;
            }
        }
        res.outcomes = outcomes;
        res
    }

    /// The mutants that broke something.
    pub fn failing(&self) -> impl Iterator<Item = &Outcome> {
        self.outcomes
            .iter()
            .filter(|it| !it.judgement.failures.is_empty())
    }

    /// Failures in `class`.
    pub fn count(&self, class: Class) -> usize {
        self.kinds
            .iter()
            .filter(|((it, _), _)| *it == class)
            .map(|(_, count)| count)
            .sum()
    }

    /// The summary as a Markdown table, then the failing mutants.
    pub fn render(&self) -> String {
        let mut res = String::from("| what | count |\n|---|---|\n");
        let mut row = |what: &str, count: usize| {
            let _ = writeln!(res, "| {what} | {count} |");
        };
        row("mutants", self.outcomes.len());
        row("runs", self.runs);
        row("check accepted (exit 0)", self.check_verdicts.0);
        row("check refused (exit 1)", self.check_verdicts.1);
        row("plans printed", self.planned);
        row("panics (runs)", self.count(Class::Panic));
        row("crashes (signal; runs)", self.count(Class::Crash));
        row("hangs (runs)", self.count(Class::Hang));
        row(
            "exits outside the table (runs)",
            self.count(Class::ExitOutsideTable),
        );
        row(
            "disagreements with check (mutant x command)",
            self.count(Class::Disagreement),
        );
        for ((class, kind), count) in &self.kinds {
            if *class == Class::Disagreement {
                row(&format!("- {kind}"), *count);
            }
        }
        row("invalid plans", self.count(Class::InvalidPlan));
        for ((class, kind), count) in &self.kinds {
            if *class == Class::InvalidPlan && kind != "invalid plan" {
                row(&format!("- {kind}"), *count);
            }
        }
        row("failing mutants", self.failing().count());
        let mut failing = self.failing().peekable();
        if failing.peek().is_some() {
            res.push_str("\nfailing mutants:\n");
        }
        for outcome in failing {
            let kinds = outcome.judgement.kinds();
            let _ = writeln!(
                res,
                "- {} {} [{}]{}: {}",
                outcome.mutant.index,
                outcome.mutant.pair.label(),
                kinds.join("; "),
                outcome
                    .folder
                    .as_ref()
                    .map(|it| format!(" {}", it.display()))
                    .unwrap_or_default(),
                outcome.mutant.steps.join("; ")
            );
        }
        res
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(set: &str, domain: &str, problem: &str) -> SeedPair {
        SeedPair {
            set: set.into(),
            domain_name: domain.into(),
            problem_name: problem.into(),
            domain_path: PathBuf::from(format!("{domain}/domain.pddl")),
            problem_path: PathBuf::from(format!("{domain}/{problem}.pddl")),
        }
    }

    #[test]
    fn every_set_is_drawn_whatever_its_size() {
        let mut seeds: Vec<SeedPair> = (0..50)
            .map(|it| pair("classical", &format!("d{it}"), "p01"))
            .collect();
        seeds.push(pair("temporal", "t", "p01"));
        let groups = Groups::new(&seeds);
        let mut rng = Rng::new(9);
        let temporal = (0..1000)
            .filter(|_| groups.draw(&mut rng).set == "temporal")
            .count();
        assert!((400..600).contains(&temporal), "{temporal}");
    }
}
