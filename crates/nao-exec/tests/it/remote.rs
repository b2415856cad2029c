//! The executor against robots across a real socket.

use std::net::TcpListener;
use std::thread;
use std::time::Duration;

use nao_exec::backend::{KitchenWorld, NaoBackend, TrueModelBackend};
use nao_exec::exec::{
    ActionDispatch, ActionFeedback, Backend, BackendError, Executor, ExecutorConfig,
    StaticKnowledge, TaskOutcome,
};
use nao_exec::remote::{serve, Backoff, RemoteBackend, ServeOptions};
use nao_exec::sim::NaoSim;
use planner::trace::Outcome;

use crate::support::{domain_at, problem_at, set_init, Recorded};

/// A robot that loses power during its `fail_on`-th action (1-based).
struct PowerCut<B> {
    inner: B,
    fail_on: usize,
    n_dispatched: usize,
}

impl<B: Backend> Backend for PowerCut<B> {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        self.n_dispatched += 1;
        if self.n_dispatched == self.fail_on {
            return Err(BackendError::Unavailable("power cut".into()));
        }
        self.inner.dispatch(dispatch)
    }
}

fn quick_backoff() -> Backoff {
    Backoff {
        initial: Duration::from_millis(5),
        max: Duration::from_millis(50),
        attempts: 200,
    }
}

fn true_kitchen() -> (pddl_parse::Domain, pddl_parse::Problem) {
    let mut problem = problem_at("p01.pddl");
    set_init(&mut problem, "maxdis", &["grp"], 23.0);
    (domain_at("domain.pddl"), problem)
}

#[test]
fn a_robot_lost_mid_action_is_failed_unknown_and_the_loop_resumes() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap().to_string();
    let (domain, problem) = true_kitchen();
    let robot_domain = domain.clone();
    let robot_problem = problem.clone();
    let server = thread::spawn(move || {
        let mut robot = PowerCut {
            inner: TrueModelBackend::new(robot_domain, robot_problem).unwrap(),
            fail_on: 2,
            n_dispatched: 0,
        };
        let options = ServeOptions {
            robot_name: "kitchen-truth".into(),
            max_connections: Some(2),
        };
        serve(&listener, &mut robot, &mut |_| {}, &options).unwrap();
        robot.inner
    });

    let mut remote = RemoteBackend::new(address).with_backoff(quick_backoff());
    let mut recorded = Recorded::default();
    let mut knowledge = StaticKnowledge { domain, problem };
    let report = Executor::new(&mut remote, Some(&mut recorded), ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    assert_eq!(remote.n_connects(), 2);
    assert_eq!(remote.robot_name(), Some("kitchen-truth"));
    drop(remote);
    let stored = recorded.executions;
    let summary: Vec<(String, Outcome)> = stored
        .iter()
        .map(|it| (it.action.clone(), it.outcome))
        .collect();
    assert_eq!(
        summary,
        [
            ("goto".to_owned(), Outcome::Succeeded),
            ("grip".to_owned(), Outcome::FailedUnknown),
            ("grip".to_owned(), Outcome::Succeeded),
        ]
    );
    let robot = server.join().unwrap();
    assert!(robot.state().holds_atom("carry", &["nao", "redcup", "grp"]));
}

#[test]
fn the_executor_waits_for_a_robot_that_is_not_up_yet() {
    // Reserve a port, free it, and start the robot on it a little later.
    let address = {
        let probe = TcpListener::bind("127.0.0.1:0").unwrap();
        probe.local_addr().unwrap()
    };
    let (domain, problem) = true_kitchen();
    let robot_domain = domain.clone();
    let robot_problem = problem.clone();
    let server = thread::spawn(move || {
        thread::sleep(Duration::from_millis(100));
        let listener = TcpListener::bind(address).unwrap();
        let mut robot = TrueModelBackend::new(robot_domain, robot_problem).unwrap();
        let options = ServeOptions {
            robot_name: "late".into(),
            max_connections: Some(1),
        };
        serve(&listener, &mut robot, &mut |_| {}, &options).unwrap();
    });
    let mut remote = RemoteBackend::new(address.to_string()).with_backoff(quick_backoff());
    let mut knowledge = StaticKnowledge { domain, problem };
    let report = Executor::new(&mut remote, None, ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    drop(remote);
    server.join().unwrap();
}

#[test]
fn an_absent_robot_is_an_error_after_the_backoff() {
    let address = {
        let probe = TcpListener::bind("127.0.0.1:0").unwrap();
        probe.local_addr().unwrap()
    };
    let (domain, problem) = true_kitchen();
    let mut remote = RemoteBackend::new(address.to_string()).with_backoff(Backoff {
        initial: Duration::from_millis(1),
        max: Duration::from_millis(2),
        attempts: 3,
    });
    let mut knowledge = StaticKnowledge { domain, problem };
    let error = Executor::new(&mut remote, None, ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap_err();
    assert!(
        error.to_string().contains("gave up after 3 attempts"),
        "{error}"
    );
}

#[test]
fn the_simulated_nao_serves_grips_with_observations() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap().to_string();
    let (domain, problem) = true_kitchen();
    let world = KitchenWorld::from_problem(&domain, &problem).unwrap();
    let server = thread::spawn(move || {
        let mut robot = NaoBackend::new(NaoSim::default(), world.clone());
        let options = ServeOptions {
            robot_name: "nao-sim".into(),
            max_connections: Some(1),
        };
        serve(
            &listener,
            &mut robot,
            &mut |it| it.reset(world.clone()),
            &options,
        )
        .unwrap();
    });
    let mut remote = RemoteBackend::new(address).with_backoff(quick_backoff());
    remote.reset().unwrap();
    let mut knowledge = StaticKnowledge { domain, problem };
    let report = Executor::new(&mut remote, None, ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    let grip = report.records.last().unwrap();
    let observed: Vec<String> = grip
        .feedback
        .observed
        .keys()
        .map(ToString::to_string)
        .collect();
    assert_eq!(observed, ["(dist_to wp4 wp1)", "(hwangle nao)"]);
    let distance = grip.feedback.observed.values().next().unwrap();
    assert!((distance - 20.0).abs() < 1e-6, "{distance}");
    drop(remote);
    server.join().unwrap();
}

#[test]
fn a_quick_ready_is_the_answer_to_reset_not_a_stale_message() {
    // The robot answers `reset` at once; the client used to look for
    // unasked-for bytes between sending `reset` and reading its answer,
    // took a `ready` that was already there for one, and dropped the
    // connection (with a one-connection robot, the reset then failed).
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap().to_string();
    let (domain, problem) = true_kitchen();
    let world = KitchenWorld::from_problem(&domain, &problem).unwrap();
    let server = thread::spawn(move || {
        let mut robot = NaoBackend::new(NaoSim::default(), world);
        let options = ServeOptions {
            robot_name: "nao-sim".into(),
            max_connections: Some(1),
        };
        serve(&listener, &mut robot, &mut |_| {}, &options).unwrap();
    });
    let mut remote = RemoteBackend::new(address).with_backoff(quick_backoff());
    for _ in 0..300 {
        remote.reset().unwrap();
    }
    assert_eq!(remote.n_connects(), 1);
    drop(remote);
    server.join().unwrap();
}
