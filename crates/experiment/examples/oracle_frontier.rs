//! What no learner can beat in a noisy kitchen scenario: an oracle that
//! knows every task's true success probability under `goto`'s placement
//! error (N(0, 0.8 cm) along the approach, the simulated NAO's) and admits
//! a task when that probability exceeds a threshold. For each threshold it
//! prints the repeat pass's failures per 100 tasks and its over-caution
//! (truly feasible tasks refused, "feasible" judged at the planned
//! distance, as the experiment judges it), pooled over seeds 1-40 of 100
//! episodes. A learner's (failures, over-caution) lies on or above this
//! frontier.
//!
//! ```text
//! cargo run --release -p experiment --example oracle_frontier -- collective
//! ```
//!
//! The angle, collective and group scenarios have one usable waypoint per
//! episode; the distance scenario's planner chooses between two, which
//! this oracle does not model.

use experiment::kitchen::KitchenScenario;
use nao_exec::backend::ArmModel;
use nao_exec::sim::NaoSim;

/// `goto`'s placement error (cm, sd): `NoiseLevels::nao_v5`.
const PLACEMENT_SD: f64 = 0.8;

/// Placement errors are integrated over this many equal-probability
/// quantiles of the normal.
const QUANTILES: usize = 200;

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "collective".into());
    let Some(scenario) = KitchenScenario::from_name(&name) else {
        eprintln!("unknown scenario `{name}`");
        std::process::exit(2);
    };
    let arm = NaoSim::default();
    let errors: Vec<f64> = (0..QUANTILES)
        .map(|idx| PLACEMENT_SD * normal_quantile((idx as f64 + 0.5) / QUANTILES as f64))
        .collect();
    // Per task: its success probability and whether it is truly feasible.
    let mut tasks = Vec::new();
    for seed in 1..=40u64 {
        for episode in scenario.episodes(100, seed) {
            let distance: f64 = episode
                .kb_problem_text
                .split("(dist_to wp2 wp1) ")
                .nth(1)
                .and_then(|rest| rest.split(')').next())
                .and_then(|it| it.parse().ok())
                .expect("the episode places wp2");
            let angle = episode.angle_deg;
            let succeeds = errors
                .iter()
                .filter(|error| ArmModel::grip_succeeds(&arm, distance + **error, angle))
                .count();
            tasks.push((
                succeeds as f64 / QUANTILES as f64,
                ArmModel::grip_succeeds(&arm, distance, angle),
            ));
        }
    }
    let n_tasks = tasks.len() as f64;
    let n_feasible = tasks.iter().filter(|it| it.1).count() as f64;
    println!("{name}: {n_tasks} tasks, {n_feasible} truly feasible");
    println!("| admit when p(success) > | repeat failures /100 | over-caution |");
    println!("|---|---|---|");
    for threshold in [0.0, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9] {
        let failures: f64 = tasks
            .iter()
            .filter(|it| it.0 > threshold)
            .map(|it| 1.0 - it.0)
            .sum();
        let refused = tasks.iter().filter(|it| it.1 && it.0 <= threshold).count() as f64;
        println!(
            "| {threshold:.2} | {:.2} | {:.1} % |",
            100.0 * failures / n_tasks,
            100.0 * refused / n_feasible
        );
    }
}

/// The standard normal quantile, by bisection on the CDF.
fn normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (-8.0f64, 8.0f64);
    for _ in 0..80 {
        let mid = (lo + hi) / 2.0;
        if normal_cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo + hi) / 2.0
}

/// The standard normal CDF (Abramowitz and Stegun 7.1.26, error below
/// 1.5e-7).
fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * z);
    let poly = ((((1.061_405_429 * t - 1.453_152_027) * t + 1.421_413_741) * t - 0.284_496_736)
        * t
        + 0.254_829_592)
        * t;
    let erf = 1.0 - poly * (-z * z).exp();
    if x >= 0.0 {
        0.5 * (1.0 + erf)
    } else {
        0.5 * (1.0 - erf)
    }
}
