//! One kitchen scenario's run: its settings ([`KitchenConfig`]), its
//! episodes under the faulty KB and under the truth ([`KitchenSetup`]), and
//! the robot each episode runs on.

use std::collections::BTreeSet;

use adkra::store::ExperienceStore;
use nao_exec::backend::{ArmModel, KitchenWorld, NaoBackend, TrueModelBackend};
use nao_exec::exec::Backend;
use nao_exec::sim::scene::SceneConfig;
use nao_exec::sim::sensors::SensorConfig;
use nao_exec::sim::NaoSim;
use pddl_parse::{Domain, Problem};

use crate::kitchen::{self, KitchenScenario};
use crate::report::ScenarioResult;
use crate::{run_procedure, solvable, ExperimentError, LearnerFactory, Pass, Procedure};

/// Which robot the kitchen scenarios run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KitchenRobot {
    /// The kinematic simulator: IK decides, the camera senses.
    Sim,
    /// The true-model backend on `truth-domain.pddl`.
    TrueModel,
}

/// Settings of a kitchen run.
#[derive(Debug, Clone)]
pub struct KitchenConfig {
    /// Episodes per scenario.
    pub episodes: usize,
    /// Seed of the problems and of the sensor noise.
    pub seed: u64,
    /// Simulated NAO sensor noise (camera, encoder, placement) on or off.
    pub noise: bool,
    /// The robot.
    pub robot: KitchenRobot,
    /// Planner settings.
    pub planner: planner::Config,
    /// With noise: the learner's noise margins in standard deviations of
    /// the readings' noise ([`kitchen::DEFAULT_MARGIN_SD`]).
    pub margin_sd: f64,
    /// Exploration's risk budget, expected probe failures per 100 tasks
    /// (0: never; [`kitchen::DEFAULT_EXPLORE_BUDGET`]).
    pub explore_budget: f64,
    /// How many times a walk is repeated when the robot, looking at the cup
    /// as it arrives, reads a place the knowledge in force forbids gripping
    /// from (0: the paper's robot, which does not look before it grips;
    /// [`kitchen::DEFAULT_REAPPROACHES`]).
    pub reapproaches: usize,
}

impl Default for KitchenConfig {
    fn default() -> KitchenConfig {
        KitchenConfig {
            episodes: 100,
            seed: 1,
            noise: false,
            robot: KitchenRobot::Sim,
            planner: planner::Config::default(),
            margin_sd: kitchen::DEFAULT_MARGIN_SD,
            explore_budget: 0.0,
            reapproaches: 0,
        }
    }
}

/// The kitchen's bounds: the distance and angle rules.
pub fn kitchen_bound_functions() -> BTreeSet<String> {
    ["mindis", "maxdis", "minhwangle", "maxhwangle"]
        .into_iter()
        .map(String::from)
        .collect()
}

/// One kitchen scenario's inputs: its episodes, under the faulty KB and
/// under the truth, and what its learner is told about the robot's noise.
pub struct KitchenSetup {
    /// The scenario.
    pub scenario: KitchenScenario,
    /// The faulty KB's domain.
    pub domain: Domain,
    /// The episodes.
    pub episodes: Vec<kitchen::KitchenEpisode>,
    /// Their problems under the faulty KB.
    pub problems: Vec<Problem>,
    /// The learner's noise margins
    /// ([`Learner::set_noise_margins`](crate::Learner::set_noise_margins)).
    pub noise_margins: Vec<(String, f64)>,
    /// The readings' sensing noise
    /// ([`Learner::set_sensor_noise`](crate::Learner::set_sensor_noise)).
    pub sensor_noise: Vec<(String, f64)>,
    truth_domain: Domain,
    truths: Vec<Problem>,
}

impl KitchenSetup {
    /// The scenario's episodes for `config`.
    pub fn new(
        scenario: KitchenScenario,
        config: &KitchenConfig,
    ) -> Result<KitchenSetup, ExperimentError> {
        let model = |error: String| ExperimentError::Model(error);
        let episodes = scenario.episodes(config.episodes, config.seed);
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).map_err(model)?;
        let truth_domain = kitchen::parse_domain_text(kitchen::TRUTH_DOMAIN).map_err(model)?;
        let problems = episodes
            .iter()
            .map(|it| kitchen::parse_problem_text(&it.kb_problem_text).map_err(model))
            .collect::<Result<Vec<_>, _>>()?;
        let truths = episodes
            .iter()
            .map(|it| kitchen::parse_problem_text(&it.truth_problem_text).map_err(model))
            .collect::<Result<Vec<_>, _>>()?;
        let noisy_sim = config.noise && config.robot == KitchenRobot::Sim;
        Ok(KitchenSetup {
            scenario,
            domain,
            episodes,
            problems,
            noise_margins: if noisy_sim {
                kitchen::nao_noise_margins(config.margin_sd)
            } else {
                Vec::new()
            },
            sensor_noise: if noisy_sim {
                kitchen::nao_sensor_noise()
            } else {
                Vec::new()
            },
            truth_domain,
            truths,
        })
    }

    /// The simulated NAO of episode `index` of `pass`, as [`run_kitchen`]
    /// makes it.
    pub fn simulated_robot(
        &self,
        config: &KitchenConfig,
        pass: Pass,
        index: usize,
    ) -> Result<NaoBackend<NaoSim>, ExperimentError> {
        let robot = simulated_nao(
            &self.domain,
            &self.problems[index],
            config.noise,
            pass.noise_seed(config.seed, index),
        )?;
        // Looking on arrival draws on the noise stream, so a run that never
        // re-approaches does not look: its readings stay those of the
        // robot without the check.
        Ok(if config.reapproaches > 0 {
            robot.sensing_on_arrival()
        } else {
            robot
        })
    }

    /// The robot of episode `index` of `pass`: the simulated NAO or the
    /// true-model backend, as `config` says.
    pub(crate) fn robot(
        &self,
        config: &KitchenConfig,
        pass: Pass,
        index: usize,
    ) -> Result<Box<dyn Backend>, ExperimentError> {
        match config.robot {
            KitchenRobot::TrueModel => {
                let backend =
                    TrueModelBackend::new(self.truth_domain.clone(), self.truths[index].clone())
                        .map_err(|it| ExperimentError::Model(it.to_string()))?;
                Ok(Box::new(backend))
            }
            KitchenRobot::Sim => Ok(Box::new(self.simulated_robot(config, pass, index)?)),
        }
    }

    /// Adds what the paper reports beside the passes: its Table 1 row, and
    /// how many episodes the true robot cannot do.
    pub fn finish(&self, result: &mut ScenarioResult, config: &KitchenConfig) {
        result.paper = Some(self.scenario.paper_counts());
        let reference_arm = NaoSim::default();
        // Per episode: can the true robot do it (`None`: the planner could
        // not tell within its limits).
        let verdicts: Vec<Option<bool>> = self
            .episodes
            .iter()
            .zip(&self.truths)
            .map(|(episode, truth)| match config.robot {
                KitchenRobot::Sim => Some(episode.candidate_distances_cm.iter().any(|distance| {
                    ArmModel::grip_succeeds(&reference_arm, *distance, episode.angle_deg)
                })),
                KitchenRobot::TrueModel => solvable(&self.truth_domain, truth, &config.planner),
            })
            .collect();
        result.set_truth(&verdicts);
        let truth = self.true_bounds(config);
        result.true_bounds = [
            ("(mindis grp)", truth.mindis),
            ("(maxdis grp)", truth.maxdis),
            ("(minhwangle nao)", truth.minhwangle),
            ("(maxhwangle nao)", truth.maxhwangle),
        ]
        .into_iter()
        .map(|(bound, value)| (bound.to_owned(), value))
        .collect();
        if let (Some(domain), Some(problem)) = (&result.refined_domain, &result.refined_problem) {
            result.bound_errors = bound_errors(domain, problem, &truth);
            let limit_holds = crate::report::holds_limit(problem);
            for error in &mut result.bound_errors {
                error.interval = result.intervals.get(&error.bound).copied();
                error.limit_holds = limit_holds && crate::report::superseded_by_limit(&error.bound);
            }
        }
        let Some(true_edges) = self.true_edges(config) else {
            return;
        };
        if let (Some(domain), Some(problem)) = (&result.refined_domain, &result.refined_problem) {
            result.limit_error = self.limit_error(&true_edges, domain, problem);
        }
        // The knowledge changes on few tasks: the error is measured again
        // only when it did.
        let mut last: Option<(&std::sync::Arc<Domain>, &Problem, Option<f64>)> = None;
        let mut curve = Vec::new();
        for (idx, (domain, problem)) in result.knowledge_trajectory.iter().enumerate() {
            let error = match last {
                Some((last_domain, last_problem, error))
                    if std::sync::Arc::ptr_eq(last_domain, domain) && last_problem == problem =>
                {
                    error
                }
                _ => self
                    .limit_error(&true_edges, domain, problem)
                    .map(|it| it.mean_error),
            };
            last = Some((domain, problem, error));
            if let Some(error) = error {
                curve.push(((idx + 1) as f64, error));
            }
        }
        result.limit_error_curve = curve;
    }

    /// The bounds the robot really has. The simulator's are where its arm
    /// stops reaching, found by bisection at the scenario's typical other
    /// value (the angle at -2 deg, the distance at 18 cm); the true-model
    /// backend's are `truth-domain.pddl`'s.
    pub fn true_bounds(&self, config: &KitchenConfig) -> kitchen::Bounds {
        match config.robot {
            KitchenRobot::TrueModel => kitchen::TRUE_BOUNDS,
            KitchenRobot::Sim => {
                let arm = NaoSim::default();
                let grips =
                    |distance: f64, angle: f64| ArmModel::grip_succeeds(&arm, distance, angle);
                kitchen::Bounds {
                    mindis: edge(|it| grips(it, -2.0), 18.0, 5.0),
                    maxdis: edge(|it| grips(it, -2.0), 18.0, 35.0),
                    minhwangle: edge(|it| grips(18.0, it), -2.0, -45.0),
                    maxhwangle: edge(|it| grips(18.0, it), -2.0, 10.0),
                }
            }
        }
    }
}

/// Where `succeeds` stops holding between `inside` (it holds) and
/// `outside` (it does not), to a thousandth of a unit.
fn edge(succeeds: impl Fn(f64) -> bool, mut inside: f64, mut outside: f64) -> f64 {
    while (outside - inside).abs() > 1e-3 {
        let mid = (inside + outside) / 2.0;
        if succeeds(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    (inside + outside) / 2.0
}

/// The refined problem's kitchen bounds beside `truth`.
fn bound_errors(
    domain: &Domain,
    problem: &Problem,
    truth: &kitchen::Bounds,
) -> Vec<crate::report::BoundError> {
    [
        ("mindis", "grp", truth.mindis),
        ("maxdis", "grp", truth.maxdis),
        ("minhwangle", "nao", truth.minhwangle),
        ("maxhwangle", "nao", truth.maxhwangle),
    ]
    .into_iter()
    .filter_map(|(function, object, truth)| {
        let key = planner::validate::GroundAtom::new(function, &[object]);
        let target = adkra::attributes::BoundTarget::InitFluent(key.clone());
        let learned = adkra::apply::bound_value(domain, problem, &target)?;
        Some(crate::report::BoundError {
            bound: key.to_string(),
            learned,
            truth,
            error: (learned - truth).abs(),
            interval: None,
            limit_holds: false,
        })
    })
    .collect()
}

/// The simulated NAO (the calibrated scene) in the kitchen `problem`
/// places, its sensors noisy or exact with noise stream `seed`.
pub fn simulated_nao(
    domain: &Domain,
    problem: &Problem,
    noisy: bool,
    seed: u64,
) -> Result<NaoBackend<NaoSim>, ExperimentError> {
    let sensors = if noisy {
        SensorConfig::noisy(seed)
    } else {
        SensorConfig::exact(seed)
    };
    let sim = NaoSim::new(SceneConfig::calibrated(), sensors);
    let world = KitchenWorld::from_problem(domain, problem)
        .map_err(|it| ExperimentError::Model(it.to_string()))?;
    Ok(NaoBackend::new(sim, world))
}

/// Runs one kitchen scenario.
pub fn run_kitchen(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    make_learner: &mut LearnerFactory<'_>,
    store: Option<&mut ExperienceStore>,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    let setup = KitchenSetup::new(scenario, config)?;
    let mut robot = |pass: Pass, index: usize| setup.robot(config, pass, index);
    let procedure = Procedure {
        name: scenario.name().to_owned(),
        domain: setup.domain.clone(),
        problems: setup.problems.clone(),
        bound_functions: kitchen_bound_functions(),
        robot: &mut robot,
        planner: config.planner.clone(),
        noise_margins: setup.noise_margins.clone(),
        sensor_noise: setup.sensor_noise.clone(),
        explore_budget: config.explore_budget,
        reapproaches: config.reapproaches,
    };
    let mut result = run_procedure(procedure, make_learner, store, on_episode)?;
    setup.finish(&mut result, config);
    Ok(result)
}

/// How many distances the learned limit is compared with the reach at.
const LIMIT_GRID: usize = 15;

/// The angle's limit the knowledge plans with at one distance: the least
/// angle (to 0.01 deg, searched over -45..0) at which `admits` lets the
/// grip through; `None` when it refuses every angle there.
fn angle_edge(admits: &dyn Fn(f64, f64) -> bool, distance: f64) -> Option<f64> {
    let (mut outside, mut inside) = (-45.0, -0.01);
    if !admits(distance, inside) {
        return None;
    }
    if admits(distance, outside) {
        return Some(outside);
    }
    while inside - outside > 0.01 {
        let mid = (inside + outside) / 2.0;
        if admits(distance, mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    Some((inside + outside) / 2.0)
}

/// Whether `domain` and `problem` (the learner's knowledge) let the grip
/// from wp2 through with the cup `distance` cm away at `angle` deg: what
/// the planner would do with that world, as the validator judges the
/// step. Every learned piece of a limit and every bound takes part.
fn grip_admitted<'a>(
    world: &'a planner::validate::World<'a>,
    state: &planner::validate::State,
) -> impl Fn(f64, f64) -> bool + 'a {
    let mut base = state.clone();
    base.remove_atom(&planner::validate::GroundAtom::new(
        "atrobby",
        &["nao", "wp0"],
    ));
    base.insert_atom(planner::validate::GroundAtom::new(
        "atrobby",
        &["nao", "wp2"],
    ));
    let step = planner::PlanStep {
        action: "grip".into(),
        args: ["nao", "redcup", "wp2", "wp1", "grp"]
            .map(String::from)
            .to_vec(),
        time: None,
        duration: None,
    };
    move |distance, angle| {
        let mut state = base.clone();
        state.set_value(
            planner::validate::GroundAtom::new("dist_to", &["wp2", "wp1"]),
            distance,
        );
        state.set_value(
            planner::validate::GroundAtom::new("hwangle", &["nao"]),
            angle,
        );
        world.applicable(&state, &step).is_ok()
    }
}

impl KitchenSetup {
    /// The distances over which the angle's limit decides in this
    /// scenario: where the episodes' grips are read (the angle fault's 18 cm
    /// spread by `goto`'s placement, the others' sampled range), and only
    /// where the robot reaches the cup at some angle. `None` for the
    /// distance fault, whose angle is fixed.
    fn limit_range(&self) -> Option<(f64, f64)> {
        match self.scenario {
            KitchenScenario::Distance => None,
            KitchenScenario::Angle => Some((16.5, 19.5)),
            KitchenScenario::Collective | KitchenScenario::Group => {
                Some((16.0, self.scenario.kb_bounds().maxdis - 0.5))
            }
        }
    }

    /// The robot's least angle at each distance of an even grid of
    /// [`KitchenSetup::limit_range`] (`None` where it reaches the cup at
    /// no angle).
    fn true_edges(&self, config: &KitchenConfig) -> Option<Vec<(f64, Option<f64>)>> {
        let (lo, hi) = self.limit_range()?;
        let arm = NaoSim::default();
        let truth_world = planner::validate::World::new(&self.truth_domain, &self.truths[0]);
        let truth_state = truth_world.initial_state().ok()?;
        let truth_model = grip_admitted(&truth_world, &truth_state);
        let truly = |distance: f64, angle: f64| match config.robot {
            KitchenRobot::Sim => ArmModel::grip_succeeds(&arm, distance, angle),
            KitchenRobot::TrueModel => truth_model(distance, angle),
        };
        Some(
            (0..LIMIT_GRID)
                .map(|idx| {
                    let distance = lo + (hi - lo) * idx as f64 / (LIMIT_GRID - 1) as f64;
                    (distance, angle_edge(&truly, distance))
                })
                .collect(),
        )
    }

    /// [`KitchenSetup::limit_error`] against this robot's own reach, for
    /// knowledge `domain` and `problem`; `None` for the distance fault.
    pub fn limit_error_of(
        &self,
        config: &KitchenConfig,
        domain: &Domain,
        problem: &Problem,
    ) -> Option<crate::report::LimitError> {
        self.limit_error(&self.true_edges(config)?, domain, problem)
    }

    /// The learned limit of the angle against the distance (every bound
    /// and learned piece of `domain` and `problem` together) beside the
    /// robot's reach `true_edges` ([`KitchenSetup::true_edges`]): what
    /// decides which grips are tried once a pair's limit holds the
    /// failures, where a single bound's error measures nothing.
    fn limit_error(
        &self,
        true_edges: &[(f64, Option<f64>)],
        domain: &Domain,
        problem: &Problem,
    ) -> Option<crate::report::LimitError> {
        let (lo, hi) = self.limit_range()?;
        let learned_world = planner::validate::World::new(domain, problem);
        let learned_state = learned_world.initial_state().ok()?;
        let learned = grip_admitted(&learned_world, &learned_state);
        // (distance, learned edge, true edge) where both exist.
        let mut edges = Vec::new();
        let mut refused = 0;
        for (distance, true_edge) in true_edges {
            let (distance, Some(true_edge)) = (*distance, *true_edge) else {
                continue;
            };
            match angle_edge(&learned, distance) {
                Some(edge) => edges.push((distance, edge, true_edge)),
                None => refused += 1,
            }
        }
        if edges.is_empty() {
            return None;
        }
        let errors: Vec<(f64, f64)> = edges.iter().map(|it| (it.0, it.1 - it.2)).collect();
        let n = errors.len() as f64;
        let line_of = |pick: fn(&(f64, f64, f64)) -> f64| {
            least_squares_line(&edges.iter().map(|it| (it.0, pick(it))).collect::<Vec<_>>())
        };
        let (learned_line, true_line) = (line_of(|it| it.1), line_of(|it| it.2));
        let middle = (lo + hi) / 2.0;
        let at = |(c0, c1): (f64, f64), x: f64| c0 + c1 * x;
        Some(crate::report::LimitError {
            limit: "(hwangle nao) against (dist_to ?waypoint1 ?waypoint2)".into(),
            range: (lo, hi),
            mean_error: errors.iter().map(|it| it.1.abs()).sum::<f64>() / n,
            max_error: errors.iter().map(|it| it.1.abs()).fold(0.0, f64::max),
            mean_signed: errors.iter().map(|it| it.1).sum::<f64>() / n,
            refused_distances: refused,
            points: errors,
            learned_line,
            true_line,
            slope_error: learned_line.1 - true_line.1,
            angle_error_deg: (learned_line.1.atan() - true_line.1.atan()).to_degrees(),
            offset_error: at(learned_line, middle) - at(true_line, middle),
        })
    }
}

/// The least-squares line `y = c0 + c1 x` through `points` (`c1` = 0 when
/// they share one `x`): `(c0, c1)`.
fn least_squares_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len().max(1) as f64;
    let mean_x = points.iter().map(|it| it.0).sum::<f64>() / n;
    let mean_y = points.iter().map(|it| it.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|it| (it.0 - mean_x).powi(2)).sum();
    let sxy: f64 = points
        .iter()
        .map(|it| (it.0 - mean_x) * (it.1 - mean_y))
        .sum();
    let c1 = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    (mean_y - c1 * mean_x, c1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The true model's limit is known in closed form: the angle must
    /// exceed `-25 + 2.6 (d - 15)`. The faulty KB has no relationship, so
    /// its limit is -25 everywhere, `2.6 (d - 15)` too optimistic; the
    /// truth's own knowledge is the limit itself.
    #[test]
    fn a_limits_error_is_its_distance_from_the_true_limit_over_the_range() {
        let config = KitchenConfig {
            episodes: 2,
            robot: KitchenRobot::TrueModel,
            ..KitchenConfig::default()
        };
        let setup = KitchenSetup::new(KitchenScenario::Collective, &config).unwrap();
        let kb = setup
            .limit_error_of(&config, &setup.domain, &setup.problems[0])
            .unwrap();
        assert_eq!(kb.range, (16.0, 22.5));
        assert_eq!(kb.points.len(), LIMIT_GRID);
        // The mean of 2.6 (d - 15) over an even grid of 16..22.5.
        let expected = 2.6 * ((16.0 + 22.5) / 2.0 - 15.0);
        assert!((kb.mean_error - expected).abs() < 0.05, "{kb:?}");
        assert!((kb.mean_signed + expected).abs() < 0.05, "{kb:?}");
        assert!((kb.max_error - 2.6 * 7.5).abs() < 0.05, "{kb:?}");
        // As lines: the KB's is flat at -25, the truth's rises 2.6 deg/cm
        // (69 deg in the plane), 11.05 deg above it at 19.25 cm.
        assert!(kb.learned_line.1.abs() < 1e-9, "{kb:?}");
        assert!((kb.true_line.1 - 2.6).abs() < 0.01, "{kb:?}");
        assert!((kb.slope_error + 2.6).abs() < 0.01, "{kb:?}");
        assert!((kb.angle_error_deg + 2.6f64.atan().to_degrees()).abs() < 0.1);
        assert!((kb.offset_error + 2.6 * 4.25).abs() < 0.05, "{kb:?}");
        let truth = setup
            .limit_error_of(&config, &setup.truth_domain, &setup.truths[0])
            .unwrap();
        assert!(truth.max_error < 0.05, "{truth:?}");
        assert!(truth.slope_error.abs() < 0.01 && truth.offset_error.abs() < 0.05);
        assert_eq!(truth.refused_distances, 0);
        // The distance fault's angle is fixed: no limit decides there.
        let distance = KitchenSetup::new(KitchenScenario::Distance, &config).unwrap();
        assert_eq!(
            distance.limit_error_of(&config, &distance.domain, &distance.problems[0]),
            None
        );
    }
}
