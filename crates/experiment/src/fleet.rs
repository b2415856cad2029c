//! A fleet learning together: N robots, each with its own ADKRA engine and
//! its own store connections, share one experience store (a SQLite file or
//! a PostgreSQL database); the procedure's tasks are dealt round-robin
//! (task `i` to robot `i mod N`), each pass in turn.
//!
//! **How the engines share.** The store's executions, in id order, are one
//! log, and every engine is a replica of one engine over it. Before its
//! robot plans, an engine reads the executions stored since it last looked
//! ([`ExperienceStore::executions_after`]) and takes them in as the robot
//! that ran them did ([`CatchUp`]: ADKRA in the learning pass, history only
//! in the pass without). That robot already committed the step's writes
//! (its refinement and KB version); the replica, in the state that robot
//! was in, decides the same step, so its copy of the writes is dropped, not
//! stored twice, and it checks that it agrees: its KB version and bounds
//! must be the store's newest ([`AdkraLearner`]). So every execution any
//! robot records is training data for all, refinements are serialized in
//! the log's order, and every robot plans on the newest KB version. A fleet
//! of N pays for a fault about once, where N robots alone pay N times
//! ([`run_kitchen_alone`]).
//!
//! **Polling, not LISTEN/NOTIFY.** An engine needs the news only before it
//! plans, and one indexed query per plan is nothing beside planning; it
//! works the same on a SQLite file, which has no notifications; and a
//! notification lost with a dropped connection cannot leave a robot
//! planning on a stale version, since the poll reads the log itself.
//!
//! **Steps are serialized.** A replica can agree only if each step was
//! decided on the whole log before it, so the robots take turns: one task
//! at a time, each engine caught up before its robot plans.

use std::path::Path;

use adkra::store::{redact, ExperienceStore};
use serde_json::{json, Value};

use crate::adkra_learner::AdkraLearner;
use crate::figure::Series;
use crate::kitchen::KitchenScenario;
use crate::kitchen_run::{kitchen_bound_functions, KitchenConfig, KitchenSetup};
use crate::learner::{CatchUp, Learner};
use crate::procedure::{run_passes, InProcess, Pass, RobotFactory, RobotSettings, TaskRunner};
use crate::report::{self, PassResult, ScenarioResult};
use crate::{run_procedure, ExperimentError, Procedure};
use adkra::ExploreBudget;
use nao_exec::exec::TaskReport;
use pddl_parse::Problem;

/// How a pass's executions are taken in by the robots that did not run them.
fn catch_up_of(pass: Pass) -> CatchUp {
    match pass {
        Pass::Without => CatchUp::Record,
        Pass::Learning => CatchUp::Observe,
        Pass::Repeat => CatchUp::Skip,
    }
}

/// The robot of the fleet that runs task `index`.
pub fn robot_of(index: usize, robots: usize) -> usize {
    index % robots.max(1)
}

/// Runs one kitchen scenario with a fleet of `robots` sharing the store at
/// `store` (a path or a `postgres://` URL), which must be empty: a fleet
/// run never adds to, or overwrites, a store that holds anything.
pub fn run_kitchen_fleet(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    robots: usize,
    store: &Path,
    adkra_config: &adkra::Config,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    if robots == 0 {
        return Err(ExperimentError::Model(
            "a fleet needs at least one robot".into(),
        ));
    }
    let setup = KitchenSetup::new(scenario, config)?;
    let first = setup
        .problems
        .first()
        .ok_or_else(|| ExperimentError::Model("no episodes".into()))?
        .clone();
    // Two connections per robot, as two processes of one robot would have:
    // the executor's for its executions, the engine's for its steps.
    let engine_stores = (0..robots)
        .map(|_| open_empty(store))
        .collect::<Result<Vec<_>, _>>()?;
    let mut recorders = (0..robots)
        .map(|_| open_empty(store))
        .collect::<Result<Vec<_>, _>>()?;
    let snapshot = engine_stores[0]
        .snapshot()
        .map_err(|error| store_error(store, &error))?;
    let mut factories: Vec<Box<RobotFactory<'_>>> = (0..robots)
        .map(|_| {
            let setup = &setup;
            Box::new(move |pass: Pass, index: usize| setup.robot(config, pass, index))
                as Box<RobotFactory<'_>>
        })
        .collect();
    let mut members = Vec::with_capacity(robots);
    for (robot_idx, ((engine_store, recorder), factory)) in engine_stores
        .into_iter()
        .zip(recorders.iter_mut())
        .zip(factories.iter_mut())
        .enumerate()
    {
        let learner = AdkraLearner::over_snapshot(
            setup.domain.clone(),
            first.clone(),
            adkra_config.clone(),
            engine_store,
            snapshot.clone(),
            robot_idx == 0,
        )?;
        members.push(InProcess::new(
            RobotSettings {
                domain: setup.domain.clone(),
                bound_functions: kitchen_bound_functions(),
                planner: config.planner.clone(),
                noise_margins: setup.noise_margins.clone(),
                sensor_noise: setup.sensor_noise.clone(),
                explore_budget: config.explore_budget,
                reapproaches: config.reapproaches,
            },
            Box::new(learner),
            &mut **factory,
            Some(recorder),
        )?);
    }
    let mut runner = FleetRunner {
        members,
        budget: ExploreBudget::new(config.explore_budget),
        pass: None,
        trajectory: Vec::new(),
    };
    let mut result = run_passes(scenario.name(), &setup.problems, &mut runner, on_episode)?;
    result.bound_trajectory = runner.trajectory;
    let mut probes: Vec<report::ProbeRecord> = runner
        .members
        .iter_mut()
        .flat_map(|member| std::mem::take(&mut member.probes))
        .collect();
    probes.sort_by_key(|probe| (pass_order(&probe.pass), probe.episode));
    result.probes = probes;
    result.intervals = runner.members[0].learner.intervals();
    setup.finish(&mut result, config);
    Ok(result)
}

fn pass_order(name: &str) -> usize {
    Pass::ALL
        .iter()
        .position(|pass| pass.name() == name)
        .unwrap_or(Pass::ALL.len())
}

/// The baseline a fleet is measured against: the same tasks dealt to
/// `robots` robots as in [`run_kitchen_fleet`], but each learning alone
/// (its own engine, no store shared), so each pays for every fault itself.
/// The passes are merged in task order, as the fleet's are.
pub fn run_kitchen_alone(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    robots: usize,
    adkra_config: &adkra::Config,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    if robots == 0 {
        return Err(ExperimentError::Model(
            "a fleet needs at least one robot".into(),
        ));
    }
    let setup = KitchenSetup::new(scenario, config)?;
    let mut parts = Vec::with_capacity(robots);
    for robot_idx in 0..robots {
        let episodes: Vec<usize> = (0..setup.problems.len())
            .filter(|index| robot_of(*index, robots) == robot_idx)
            .collect();
        if episodes.is_empty() {
            continue;
        }
        let problems: Vec<Problem> = episodes
            .iter()
            .map(|index| setup.problems[*index].clone())
            .collect();
        let mut robot = |pass: Pass, local: usize| setup.robot(config, pass, episodes[local]);
        let procedure = Procedure {
            name: scenario.name().to_owned(),
            domain: setup.domain.clone(),
            problems,
            bound_functions: kitchen_bound_functions(),
            robot: &mut robot,
            planner: config.planner.clone(),
            noise_margins: setup.noise_margins.clone(),
            sensor_noise: setup.sensor_noise.clone(),
            explore_budget: config.explore_budget,
            reapproaches: config.reapproaches,
        };
        let mut make_learner = |domain: &pddl_parse::Domain,
                                problem: &Problem|
         -> Result<Box<dyn Learner>, ExperimentError> {
            Ok(Box::new(AdkraLearner::new(
                domain.clone(),
                problem.clone(),
                adkra_config.clone(),
                None,
            )?))
        };
        let mut local_progress = |pass: Pass, local: usize| on_episode(pass, episodes[local]);
        let result = run_procedure(procedure, &mut make_learner, None, &mut local_progress)?;
        parts.push((episodes, result));
    }
    let mut res = ScenarioResult::new(scenario.name(), setup.problems.len());
    res.without = interleave(&parts, |it| &it.without);
    res.learning = interleave(&parts, |it| &it.learning);
    res.repeat = interleave(&parts, |it| &it.repeat);
    for (_, part) in &parts {
        res.observations.extend(part.observations.iter().cloned());
    }
    Ok(res)
}

/// One pass of robots that each ran some of the tasks, in task order.
fn interleave(
    parts: &[(Vec<usize>, ScenarioResult)],
    pass: impl Fn(&ScenarioResult) -> &PassResult,
) -> PassResult {
    let n_tasks = parts.iter().map(|(episodes, _)| episodes.len()).sum();
    let mut failed = vec![false; n_tasks];
    let mut refused = vec![false; n_tasks];
    let mut res = PassResult::default();
    for (episodes, part) in parts {
        let part = pass(part);
        res.failures += part.failures;
        res.unsolvable += part.unsolvable;
        res.achieved += part.achieved;
        res.stopped += part.stopped;
        for (local, index) in episodes.iter().enumerate() {
            failed[*index] = part.failed.get(local).copied().unwrap_or(false);
            refused[*index] = part.refused.get(local).copied().unwrap_or(false);
        }
    }
    res.failed = failed;
    res.refused = refused;
    res
}

/// The store a fleet starts on: open, and holding nothing yet.
fn open_empty(location: &Path) -> Result<ExperienceStore, ExperimentError> {
    let store = ExperienceStore::open(location).map_err(|error| store_error(location, &error))?;
    let stats = store
        .stats()
        .map_err(|error| store_error(location, &error))?;
    let n_executions: u64 = stats
        .per_action
        .iter()
        .map(|it| it.succeeded + it.failed + it.failed_unknown)
        .sum();
    if n_executions > 0 || stats.n_kb_versions > 0 || stats.n_refinements > 0 {
        return Err(ExperimentError::Model(format!(
            "{}: the store already holds {n_executions} executions and {} KB versions; a fleet run starts on an empty store and never adds to one (give a new file or database)",
            redact(&location.display().to_string()),
            stats.n_kb_versions
        )));
    }
    Ok(store)
}

fn store_error(location: &Path, error: &adkra::store::StoreError) -> ExperimentError {
    ExperimentError::Model(format!(
        "{}: {error}",
        redact(&location.display().to_string())
    ))
}

/// The fleet's tasks, each run by its robot after that robot's engine has
/// caught up with the store.
struct FleetRunner<'a, 's> {
    members: Vec<InProcess<'a, 's>>,
    /// One risk budget for the fleet, as it has one knowledge: N robots do
    /// not get N times the exploration one robot would.
    budget: ExploreBudget,
    /// The pass of the last task run.
    pass: Option<Pass>,
    /// The fleet's bound values after each learning-pass task.
    trajectory: Vec<std::collections::BTreeMap<String, f64>>,
}

impl FleetRunner<'_, '_> {
    /// Every engine takes in the rest of `pass` (at a pass's end, so the
    /// next pass starts on the whole of it, as one robot's would).
    fn catch_up_all(&mut self, pass: Pass) -> Result<(), ExperimentError> {
        for member in &mut self.members {
            member.learner.catch_up(catch_up_of(pass))?;
        }
        Ok(())
    }
}

impl TaskRunner for FleetRunner<'_, '_> {
    fn run_task(
        &mut self,
        pass: Pass,
        index: usize,
        problem: &Problem,
    ) -> Result<TaskReport, ExperimentError> {
        if self.pass != Some(pass) {
            if let Some(previous) = self.pass {
                self.catch_up_all(previous)?;
            }
            self.pass = Some(pass);
        }
        let n_members = self.members.len();
        let member = &mut self.members[robot_of(index, n_members)];
        member.learner.catch_up(catch_up_of(pass))?;
        std::mem::swap(&mut member.budget, &mut self.budget);
        let report = member.run_task(pass, index, problem);
        std::mem::swap(&mut member.budget, &mut self.budget);
        let report = report?;
        if pass == Pass::Learning {
            if let Some(values) = member.trajectory.last() {
                self.trajectory.push(values.clone());
            }
        }
        Ok(report)
    }

    /// The fleet's knowledge: every engine caught up, and all of them
    /// agreeing (replicas of one engine end on one knowledge).
    fn refined(&mut self) -> Result<(pddl_parse::Domain, pddl_parse::Problem), ExperimentError> {
        if let Some(pass) = self.pass {
            self.catch_up_all(pass)?;
        }
        let mut texts = self.members.iter().map(|member| {
            (
                pddl_parse::print_domain(member.learner.domain()),
                pddl_parse::print_problem(member.learner.problem()),
            )
        });
        if let Some(first) = texts.next() {
            if let Some(robot_idx) = texts.position(|it| it != first) {
                return Err(ExperimentError::Model(format!(
                    "fleet: robot {} ended on other knowledge than robot 1",
                    robot_idx + 2
                )));
            }
        }
        let member = &self.members[0];
        Ok((
            member.learner.domain().clone(),
            member.learner.problem().clone(),
        ))
    }
}

/// A scenario run three ways: one robot doing every task, a fleet sharing
/// one store, and the fleet's robots each alone.
#[derive(Debug, Clone)]
pub struct FleetComparison {
    /// Robots in the fleet.
    pub robots: usize,
    /// One robot, every task.
    pub single: ScenarioResult,
    /// The fleet, one shared store.
    pub fleet: ScenarioResult,
    /// The same robots, each learning alone.
    pub alone: ScenarioResult,
}

/// Failures of `pass` per robot of a fleet of `robots` (task `i` ran on
/// robot `i mod robots`).
pub fn failures_per_robot(pass: &PassResult, robots: usize) -> Vec<usize> {
    let mut res = vec![0; robots.max(1)];
    for (index, failed) in pass.failed.iter().enumerate() {
        res[robot_of(index, robots)] += usize::from(*failed);
    }
    res
}

impl FleetComparison {
    /// `report.json`'s record of the comparison: failures per pass, for one
    /// robot, the fleet (and per robot), the robots alone.
    pub fn to_json(&self) -> Value {
        let pass = |name: &str, select: fn(&ScenarioResult) -> &PassResult| {
            json!({
                "pass": name,
                "single": select(&self.single).failures,
                "fleet": select(&self.fleet).failures,
                "fleet_per_robot": failures_per_robot(select(&self.fleet), self.robots),
                "alone": select(&self.alone).failures,
                "alone_per_robot": failures_per_robot(select(&self.alone), self.robots),
            })
        };
        json!({
            "scenario": self.fleet.name,
            "robots": self.robots,
            "episodes": self.fleet.episodes,
            "failures": [
                pass(Pass::Without.name(), |it| &it.without),
                pass(Pass::Learning.name(), |it| &it.learning),
                pass(Pass::Repeat.name(), |it| &it.repeat),
            ],
        })
    }

    /// The learning curve: failures per [`report::FIGURE_BLOCK`] tasks of
    /// the learning pass, one robot beside the fleet and the robots alone.
    pub fn learning_curves(&self) -> Vec<Series> {
        let curve = |name: String, pass: &PassResult| -> Series {
            let mut end = 0;
            let points = pass
                .failed
                .chunks(report::FIGURE_BLOCK)
                .map(|block| {
                    end += block.len();
                    (end as f64, block.iter().filter(|it| **it).count() as f64)
                })
                .collect();
            (name, points)
        };
        vec![
            curve("one robot".to_owned(), &self.single.learning),
            curve(
                format!("fleet of {} (one store)", self.robots),
                &self.fleet.learning,
            ),
            curve(
                format!("{} robots, each alone", self.robots),
                &self.alone.learning,
            ),
        ]
    }
}

/// The printed comparison: one row per scenario, failures in the learning
/// and repeat passes for one robot, the fleet (and per robot), the robots
/// alone.
pub fn fleet_table(comparisons: &[FleetComparison]) -> String {
    use std::fmt::Write as _;
    let mut res = String::new();
    let Some(first) = comparisons.first() else {
        return res;
    };
    let _ = writeln!(
        res,
        "{:<12} {:>7} {:>7} {:>7}  {:<18} {:>7} {:>7} {:>7}",
        "scenario",
        "single",
        "fleet",
        "alone",
        format!("fleet per robot"),
        "single",
        "fleet",
        "alone"
    );
    let _ = writeln!(
        res,
        "{:<12} {:^23}  {:<18} {:^23}",
        "",
        "learning-pass failures",
        format!("(robots 1..{})", first.robots),
        "repeat-pass failures"
    );
    for it in comparisons {
        let per_robot: Vec<String> = failures_per_robot(&it.fleet.learning, it.robots)
            .iter()
            .map(ToString::to_string)
            .collect();
        let _ = writeln!(
            res,
            "{:<12} {:>7} {:>7} {:>7}  {:<18} {:>7} {:>7} {:>7}",
            it.fleet.name,
            it.single.learning.failures,
            it.fleet.learning.failures,
            it.alone.learning.failures,
            per_robot.join(" "),
            it.single.repeat.failures,
            it.fleet.repeat.failures,
            it.alone.repeat.failures,
        );
    }
    res
}
