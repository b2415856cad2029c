//! The four fault scenarios of the paper's section 5.5 on the kitchen
//! domain, and their random problems.
//!
//! | scenario | faulty KB (the paper's) | what varies per episode |
//! |---|---|---|
//! | distance | maxdis 27 (truth 23) | the distances of two candidate waypoints, 15.5..27 cm; angle fixed at -2 deg |
//! | angle | minhwangle -29 (truth -25) | the cup's angle, -29..0 deg; distance fixed at 18 cm |
//! | collective | bounds right, the distance/angle relationship missing | distance 15.5..23 cm and angle -25..0 deg |
//! | group | maxdis 25 and minhwangle -27 | distance 15.5..25 cm and angle -27..0 deg |
//!
//! Every sampled world satisfies the faulty KB, so each of the 100
//! problems has a plan under it and is executed in the pass without ADKRA.
//! Values are rounded to 0.1 (cm, deg), as a problem generator writing
//! sensor readings would. The truth for the true-model backend is the
//! same world with the true bounds (15 < d < 23, -25 < angle < 0) in
//! `truth-domain.pddl`, with the relationship (2.6 deg/cm) in the
//! collective scenario only, as the paper states its truths; the simulator
//! has its own truth, the arm's reach.

use std::fmt::Write as _;

use nao_exec::sim::rng::SimRng;
use pddl_parse::{parse_domain, parse_problem, Domain, FileId, Problem};

/// The kitchen domain the KB starts from (the paper's Figure 9).
pub const KB_DOMAIN: &str = include_str!("../../../corpus/nao-kitchen/domain.pddl");
/// The kitchen as the robot really behaves, for the true-model backend.
pub(crate) const TRUTH_DOMAIN: &str =
    include_str!("../../../corpus/nao-kitchen/faults/truth-domain.pddl");

/// One of the fault kinds of section 5.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KitchenScenario {
    /// maxdis too large.
    Distance,
    /// minhwangle too small.
    Angle,
    /// The distance/angle relationship ignored.
    Collective,
    /// maxdis and minhwangle both wrong.
    Group,
}

/// The grip rule's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// `(mindis grp)` (cm).
    pub mindis: f64,
    /// `(maxdis grp)` (cm).
    pub maxdis: f64,
    /// `(minhwangle nao)` (deg).
    pub minhwangle: f64,
    /// `(maxhwangle nao)` (deg).
    pub maxhwangle: f64,
}

/// The true bounds the paper measured on the right hand.
pub(crate) const TRUE_BOUNDS: Bounds = Bounds {
    mindis: 15.0,
    maxdis: 23.0,
    minhwangle: -25.0,
    maxhwangle: 0.0,
};

/// The paper's narrowing of the angle range with distance (deg per cm).
pub(crate) const TRUE_NARROWING: f64 = 2.6;

/// How many standard deviations of the readings' noise the learner keeps
/// inside its bounds by default: a grip planned at a learned bound then
/// fails about 2% of the time, and the repeat pass meets the noisy target
/// (`--margin-sd` trades failures against refused tasks).
pub const DEFAULT_MARGIN_SD: f64 = 2.0;

/// Exploration's default risk budget: expected probe failures per 100
/// tasks (see the experiment README for the measurements behind it).
pub const DEFAULT_EXPLORE_BUDGET: f64 = 1.0;

/// How many times the robot walks again, by default, when the reading it
/// takes on arrival puts it where the knowledge in force forbids the grip.
/// Each walk ends with a fresh placement error, so two walks turn most
/// grips from a bad place into grips from a good one; see the experiment
/// README for the measurements.
pub const DEFAULT_REAPPROACHES: usize = 2;

/// The noise margins of the simulated NAO's readings, `sd` standard
/// deviations (`NoiseLevels::nao_v5`): the distance estimate scatters by up
/// to 0.6 cm in the grip range (README, Sensors) and `goto` ends within
/// 0.8 cm (sd) of its target, so the distance at the grip is known to
/// about 1.0 cm (sd); the bearing to about 0.1 deg.
pub fn nao_noise_margins(sd: f64) -> Vec<(String, f64)> {
    let levels = nao_exec::sim::sensors::NoiseLevels::nao_v5();
    let distance_sd = (0.6f64.powi(2) + levels.placement_sigma_cm.powi(2)).sqrt();
    vec![
        ("dist_to".to_owned(), sd * distance_sd),
        ("hwangle".to_owned(), sd * 0.1),
    ]
}

/// The sensing part of those margins alone (two standard deviations of the
/// camera's estimates, without `goto` placement error): the scatter of a
/// reading about where the robot really is. Placement error is real
/// variation of the distance, which the reading sees, so it is no noise to
/// a detector that compares readings with readings.
pub(crate) fn nao_sensor_noise() -> Vec<(String, f64)> {
    vec![
        // 0.3 to 0.6 cm over the grip range (README, Sensors).
        ("dist_to".to_owned(), 2.0 * 0.5),
        ("hwangle".to_owned(), 2.0 * 0.1),
    ]
}

/// One episode: its world, as the KB's problem and as the truth's.
#[derive(Debug, Clone)]
pub struct KitchenEpisode {
    /// 0-based.
    pub index: usize,
    /// Distances (cm) of the candidate waypoints wp2, wp3 to the cup.
    pub(crate) candidate_distances_cm: [f64; 2],
    /// The cup's angle (deg).
    pub angle_deg: f64,
    /// The problem under the faulty KB.
    pub kb_problem_text: String,
    /// The same world under the true knowledge (for `truth-domain.pddl`).
    pub(crate) truth_problem_text: String,
}

impl KitchenScenario {
    /// The four, in the paper's order.
    pub const ALL: [KitchenScenario; 4] = [
        KitchenScenario::Distance,
        KitchenScenario::Angle,
        KitchenScenario::Collective,
        KitchenScenario::Group,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            KitchenScenario::Distance => "distance",
            KitchenScenario::Angle => "angle",
            KitchenScenario::Collective => "collective",
            KitchenScenario::Group => "group",
        }
    }

    /// Parses a name.
    pub fn from_name(name: &str) -> Option<KitchenScenario> {
        KitchenScenario::ALL
            .into_iter()
            .find(|it| it.name().eq_ignore_ascii_case(name))
    }

    /// The faulty KB's bounds.
    pub fn kb_bounds(self) -> Bounds {
        match self {
            KitchenScenario::Distance => Bounds {
                maxdis: 27.0,
                ..TRUE_BOUNDS
            },
            KitchenScenario::Angle => Bounds {
                minhwangle: -29.0,
                ..TRUE_BOUNDS
            },
            KitchenScenario::Collective => TRUE_BOUNDS,
            KitchenScenario::Group => Bounds {
                maxdis: 25.0,
                minhwangle: -27.0,
                ..TRUE_BOUNDS
            },
        }
    }

    /// The truth's narrowing (deg/cm).
    pub(crate) fn truth_narrowing(self) -> f64 {
        match self {
            KitchenScenario::Collective => TRUE_NARROWING,
            _ => 0.0,
        }
    }

    /// The paper's Table 1 row: (Obs, TP, FN).
    pub(crate) fn paper_counts(self) -> (u64, u64, u64) {
        match self {
            KitchenScenario::Distance => (65, 61, 2),
            KitchenScenario::Angle => (34, 15, 2),
            KitchenScenario::Collective => (39, 25, 7),
            KitchenScenario::Group => (36, 24, 9),
        }
    }

    /// `n` random episodes; the same seed gives the same episodes.
    pub fn episodes(self, n: usize, seed: u64) -> Vec<KitchenEpisode> {
        let mut rng = SimRng::seed_from_u64(seed ^ scenario_salt(self));
        (0..n).map(|index| self.episode(index, &mut rng)).collect()
    }

    fn episode(self, index: usize, rng: &mut SimRng) -> KitchenEpisode {
        let kb = self.kb_bounds();
        // Strictly inside the KB's open intervals, on the 0.1 grid.
        let mut inside = |low: f64, high: f64| round1(rng.uniform_in(low + 0.1, high - 0.1));
        let (candidates, angle) = match self {
            KitchenScenario::Distance => ([inside(15.5, kb.maxdis), inside(15.5, kb.maxdis)], -2.0),
            KitchenScenario::Angle => ([18.0, 12.0], inside(kb.minhwangle, kb.maxhwangle)),
            KitchenScenario::Collective | KitchenScenario::Group => {
                let distance = inside(15.5, kb.maxdis);
                ([distance, 12.0], inside(kb.minhwangle, kb.maxhwangle))
            }
        };
        let name = format!("kitchen-{}-{:03}", self.name(), index + 1);
        KitchenEpisode {
            index,
            candidate_distances_cm: candidates,
            angle_deg: angle,
            kb_problem_text: problem_text(&name, candidates, angle, kb, None),
            truth_problem_text: problem_text(
                &format!("{name}-truth"),
                candidates,
                angle,
                TRUE_BOUNDS,
                Some(self.truth_narrowing()),
            ),
        }
    }
}

fn scenario_salt(scenario: KitchenScenario) -> u64 {
    match scenario {
        KitchenScenario::Distance => 0x6469_7374,
        KitchenScenario::Angle => 0x616e_676c,
        KitchenScenario::Collective => 0x636f_6c6c,
        KitchenScenario::Group => 0x6772_6f75,
    }
}

fn round1(value: f64) -> f64 {
    (value * 10.0).round() / 10.0
}

fn problem_text(
    name: &str,
    candidates: [f64; 2],
    angle: f64,
    bounds: Bounds,
    narrowing: Option<f64>,
) -> String {
    let mut res = String::new();
    let _ = writeln!(res, "(define (problem {name})");
    res.push_str("  (:domain NAO)\n");
    res.push_str(
        "  (:objects nao - robot grp - gripper redcup - thing wp0 wp1 wp2 wp3 - waypoint)\n",
    );
    res.push_str("  (:init\n    (atrobby nao wp0)\n    (pos redcup wp1)\n    (free nao grp)\n");
    res.push_str("    (= (dist_to wp0 wp1) 60)\n    (= (dist_to wp1 wp1) 0)\n");
    let _ = writeln!(res, "    (= (dist_to wp2 wp1) {})", candidates[0]);
    let _ = writeln!(res, "    (= (dist_to wp3 wp1) {})", candidates[1]);
    let _ = writeln!(res, "    (= (mindis grp) {})", bounds.mindis);
    let _ = writeln!(res, "    (= (maxdis grp) {})", bounds.maxdis);
    let _ = writeln!(res, "    (= (hwangle nao) {angle})");
    let _ = writeln!(res, "    (= (minhwangle nao) {})", bounds.minhwangle);
    let _ = writeln!(res, "    (= (maxhwangle nao) {})", bounds.maxhwangle);
    if let Some(narrowing) = narrowing {
        let _ = writeln!(res, "    (= (hwangle_narrowing grp) {narrowing})");
    }
    res.push_str("  )\n  (:goal (carry nao redcup grp)))\n");
    res
}

/// Parses a domain the experiment generated or embedded.
pub fn parse_domain_text(text: &str) -> Result<Domain, String> {
    let parse = parse_domain(text, FileId(0));
    if parse.has_errors() {
        return Err(format!("{:?}", parse.diagnostics));
    }
    Ok(parse.tree)
}

/// Parses a domain and a problem a driver sent and checks them as
/// `pddl-refine check` would: the node refuses what the CLI refuses.
pub fn parse_checked_pair(
    domain_text: &str,
    problem_text: &str,
) -> Result<(Domain, Problem), String> {
    let domain = parse_domain_text(domain_text)?;
    let problem = parse_problem_text(problem_text)?;
    check_problem_against(&domain, &problem)?;
    Ok((domain, problem))
}

/// The checker's errors for `domain` and `problem`, one per line, as
/// `error[code]: message`; `Ok` when there are none.
pub fn check_problem_against(domain: &Domain, problem: &Problem) -> Result<(), String> {
    let errors: Vec<String> = pddl_parse::check::check_all(domain, &[problem])
        .into_iter()
        .filter(|it| it.is_error())
        .map(|it| format!("error[{}]: {}", it.code, it.message))
        .collect();
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("\n"))
    }
}

/// Parses a problem the experiment generated.
pub fn parse_problem_text(text: &str) -> Result<Problem, String> {
    let parse = parse_problem(text, FileId(1));
    if parse.has_errors() {
        return Err(format!("{:?}", parse.diagnostics));
    }
    Ok(parse.tree)
}
