//! The kitchen scenario on a simulated arm: `goto` walks to a waypoint
//! (ending with a placement error), `grip` succeeds when the arm can reach
//! the cup from where the robot really stands, and the robot reports what
//! its camera estimates as the domain's fluents `(dist_to ?waypoint1
//! ?waypoint2)` and `(hwangle ?r)`.
//!
//! The arm is behind [`ArmModel`], so the backend runs on the kinematic
//! simulator ([`crate::sim::NaoSim`]) or on any other reach model.
//!
//! Why a grip failed, for scoring detection, is decided by two
//! counterfactuals at the true position: the distance is a cause when the
//! grip would also fail with the cup straight ahead (the best angle), the
//! angle is a cause when it would also fail from the best distance; when
//! both counterfactuals succeed the failure is the combination (the
//! paper's collective anomaly) and both attributes are its causes.

use std::collections::BTreeMap;

use pddl_parse::ast::{Domain, Problem};
use planner::trace::GroundAtom;
use planner::validate;

use crate::exec::{ActionDispatch, ActionFeedback, Backend, BackendError, FeedbackStatus};

/// Whether a grip works and what the robot senses.
pub trait ArmModel {
    /// Whether the hand reaches the cup from `distance_cm` at `angle_deg`.
    fn grip_succeeds(&self, distance_cm: f64, angle_deg: f64) -> bool;
    /// The sensed (distance cm, angle deg) of a cup truly at these values.
    fn sense(&mut self, distance_cm: f64, angle_deg: f64) -> (f64, f64);
    /// Where a walk towards `target_cm` really ends.
    fn place(&mut self, target_cm: f64) -> f64;
    /// The angle at which gripping is easiest (deg).
    fn best_angle_deg(&self) -> f64 {
        0.0
    }
    /// The distance at which gripping is easiest (cm).
    fn best_distance_cm(&self) -> f64 {
        17.0
    }
}

/// Why a grip failed, for scoring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GripVerdict {
    /// Whether it succeeded.
    pub success: bool,
    /// The distance is a cause: alone, or in combination with the angle.
    pub(crate) distance_cause: bool,
    /// The angle is a cause: alone, or in combination with the distance.
    pub(crate) angle_cause: bool,
}

/// Decides a grip and its causes.
pub(crate) fn grip_verdict(arm: &dyn ArmModel, distance_cm: f64, angle_deg: f64) -> GripVerdict {
    if arm.grip_succeeds(distance_cm, angle_deg) {
        return GripVerdict {
            success: true,
            distance_cause: false,
            angle_cause: false,
        };
    }
    let distance_cause = !arm.grip_succeeds(distance_cm, arm.best_angle_deg());
    let angle_cause = !arm.grip_succeeds(arm.best_distance_cm(), angle_deg);
    let combination = !distance_cause && !angle_cause;
    GripVerdict {
        success: false,
        distance_cause: distance_cause || combination,
        angle_cause: angle_cause || combination,
    }
}

/// The kitchen as it truly is: each waypoint's distance to the cup's
/// place, the cup's angle, where robot and cup are.
#[derive(Debug, Clone, PartialEq)]
pub struct KitchenWorld {
    /// Waypoint -> distance (cm) to the cup's waypoint.
    pub(crate) waypoint_distance_cm: BTreeMap<String, f64>,
    /// The waypoint the cup stands at.
    pub(crate) cup_waypoint: String,
    /// The cup.
    pub cup: String,
    /// The cup's true angle (deg).
    pub(crate) cup_angle_deg: f64,
    /// The robot's start waypoint.
    pub(crate) robot_waypoint: String,
}

impl KitchenWorld {
    /// Reads the world from a kitchen problem (its `dist_to`, `pos`,
    /// `atrobby` and `hwangle` entries).
    pub fn from_problem(domain: &Domain, problem: &Problem) -> Result<KitchenWorld, BackendError> {
        let bad = |what: &str| BackendError::Unsupported(format!("kitchen world: {what}"));
        let state = validate::initial_state(domain, problem).map_err(|it| bad(&it.to_string()))?;
        let (cup, cup_waypoint) = state
            .atoms()
            .find(|atom| atom.name == "pos" && atom.args.len() == 2)
            .map(|atom| (atom.args[0].clone(), atom.args[1].clone()))
            .ok_or_else(|| bad("no `(pos cup waypoint)`"))?;
        let robot_waypoint = state
            .atoms()
            .find(|atom| atom.name == "atrobby" && atom.args.len() == 2)
            .map(|atom| atom.args[1].clone())
            .ok_or_else(|| bad("no `(atrobby robot waypoint)`"))?;
        let mut waypoint_distance_cm = BTreeMap::new();
        let mut cup_angle_deg = None;
        for (fluent, value) in state.fluents() {
            match fluent.name.as_str() {
                "dist_to" if fluent.args.len() == 2 && fluent.args[1] == cup_waypoint => {
                    waypoint_distance_cm.insert(fluent.args[0].clone(), value);
                }
                "hwangle" => cup_angle_deg = Some(value),
                _ => {}
            }
        }
        Ok(KitchenWorld {
            waypoint_distance_cm,
            cup_waypoint,
            cup,
            cup_angle_deg: cup_angle_deg.ok_or_else(|| bad("no `(hwangle robot)`"))?,
            robot_waypoint,
        })
    }
}

/// See the module documentation.
pub struct NaoBackend<A> {
    arm: A,
    world: KitchenWorld,
    robot_waypoint: String,
    /// True distance to the table after the last walk.
    robot_distance_cm: f64,
    holding: bool,
    /// Whether a walk ends by looking at the cup and reporting the reading.
    senses_on_arrival: bool,
}

impl<A: ArmModel> NaoBackend<A> {
    /// The robot at its start waypoint in `world`.
    pub fn new(arm: A, world: KitchenWorld) -> NaoBackend<A> {
        let robot_distance_cm = world
            .waypoint_distance_cm
            .get(&world.robot_waypoint)
            .copied()
            .unwrap_or(f64::INFINITY);
        NaoBackend {
            arm,
            robot_waypoint: world.robot_waypoint.clone(),
            robot_distance_cm,
            world,
            holding: false,
            senses_on_arrival: false,
        }
    }

    /// The robot looks at the cup when a walk ends and reports what it
    /// reads in the walk's feedback, as `grip` does, so the dispatcher can
    /// check the next step against where the robot really stands
    /// ([`crate::exec::ExecutorConfig::max_reapproaches`]).
    pub fn sensing_on_arrival(mut self) -> NaoBackend<A> {
        self.senses_on_arrival = true;
        self
    }

    /// A new task in another world, keeping the arm (and its noise stream).
    pub fn reset(&mut self, world: KitchenWorld) {
        self.robot_distance_cm = world
            .waypoint_distance_cm
            .get(&world.robot_waypoint)
            .copied()
            .unwrap_or(f64::INFINITY);
        self.robot_waypoint = world.robot_waypoint.clone();
        self.world = world;
        self.holding = false;
    }

    /// The arm.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    fn goto(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        let target = dispatch
            .parameter("to")
            .or_else(|| dispatch.parameters.last().map(|it| it.value.as_str()))
            .ok_or_else(|| BackendError::Protocol("goto without a target".into()))?;
        let mut feedback = ActionFeedback::new(dispatch.action_id, FeedbackStatus::Achieved);
        match self.world.waypoint_distance_cm.get(target) {
            Some(nominal) => {
                self.robot_distance_cm = self.arm.place(*nominal);
                self.robot_waypoint = target.to_owned();
            }
            None => {
                feedback.status = FeedbackStatus::Failed;
                return Ok(feedback);
            }
        }
        if self.senses_on_arrival {
            let robot = dispatch
                .parameter("r")
                .or_else(|| dispatch.parameters.first().map(|it| it.value.as_str()))
                .ok_or_else(|| BackendError::Protocol("goto without a robot".into()))?
                .to_owned();
            let place = self.world.cup_waypoint.clone();
            self.look(&robot, target, &place, &mut feedback)?;
        }
        Ok(feedback)
    }

    /// Looks at the cup from where the robot stands and adds the readings
    /// of `(dist_to stand place)` and `(hwangle robot)` to `feedback`;
    /// their keys.
    fn look(
        &mut self,
        robot: &str,
        stand: &str,
        place: &str,
        feedback: &mut ActionFeedback,
    ) -> Result<(GroundAtom, GroundAtom), BackendError> {
        let (sensed_distance, sensed_angle) = self
            .arm
            .sense(self.robot_distance_cm, self.world.cup_angle_deg);
        let key = |name: &str, args: &[&str]| {
            GroundAtom::checked(name, args)
                .map_err(|error| BackendError::Protocol(error.to_string()))
        };
        let distance_key = key("dist_to", &[stand, place])?;
        let angle_key = key("hwangle", &[robot])?;
        feedback
            .observed
            .insert(distance_key.clone(), sensed_distance);
        feedback.observed.insert(angle_key.clone(), sensed_angle);
        Ok((distance_key, angle_key))
    }

    fn grip(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        let parameter = |idx: usize, key: &str| {
            dispatch
                .parameter(key)
                .or_else(|| dispatch.parameters.get(idx).map(|it| it.value.as_str()))
                .map(str::to_owned)
                .ok_or_else(|| BackendError::Protocol(format!("grip without `{key}`")))
        };
        let robot = parameter(0, "r")?;
        let object = parameter(1, "obj")?;
        let stand = parameter(2, "waypoint1")?;
        let place = parameter(3, "waypoint2")?;
        let mut feedback = ActionFeedback::new(dispatch.action_id, FeedbackStatus::Failed);
        // The symbolic part of the precondition: a real robot finds out by
        // looking; a wrong one fails without an attribute to blame.
        if stand != self.robot_waypoint
            || place != self.world.cup_waypoint
            || object != self.world.cup
            || self.holding
        {
            return Ok(feedback);
        }
        let (distance_key, angle_key) = self.look(&robot, &stand, &place, &mut feedback)?;
        let verdict = grip_verdict(&self.arm, self.robot_distance_cm, self.world.cup_angle_deg);
        if verdict.success {
            feedback.status = FeedbackStatus::Achieved;
            self.holding = true;
        } else {
            if verdict.distance_cause {
                feedback.causes.push(distance_key);
            }
            if verdict.angle_cause {
                feedback.causes.push(angle_key);
            }
        }
        Ok(feedback)
    }
}

impl<A: ArmModel> Backend for NaoBackend<A> {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        match dispatch.name.as_str() {
            "goto" => self.goto(dispatch),
            "grip" => self.grip(dispatch),
            other => Err(BackendError::Unsupported(other.to_owned())),
        }
    }
}

/// The kinematic simulator as the arm: IK decides, the camera senses, the
/// walk has its placement error.
impl ArmModel for crate::sim::NaoSim {
    fn grip_succeeds(&self, distance_cm: f64, angle_deg: f64) -> bool {
        crate::sim::NaoSim::grip_succeeds(self, distance_cm, angle_deg).success
    }

    fn sense(&mut self, distance_cm: f64, angle_deg: f64) -> (f64, f64) {
        let observation = self.observe(distance_cm, angle_deg);
        (observation.distance_cm, observation.angle_deg)
    }

    fn place(&mut self, target_cm: f64) -> f64 {
        self.goto(target_cm)
    }
}
