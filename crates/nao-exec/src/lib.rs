//! `nao-exec`: the executor side of `pddl-refine`, and the only crate that
//! talks to a robot or a simulator.
//!
//! [`sim`] is a simulated NAO H25 V5 in the paper's kitchen: right-arm
//! kinematics decide whether a grip succeeds, and a camera model with seeded
//! noise estimates distance and angle. [`exec`] is the dispatch loop, which
//! plans, dispatches each step to a [`exec::Backend`] ([`backend`]: the
//! simulated NAO, a hidden true model; [`remote`]: a robot across a socket)
//! and hands every execution to a [`exec::Recorder`] and a
//! [`exec::Knowledge`].
//!
//! Architecture invariant: the crate knows no ADKRA. Its executions are
//! [`planner::trace`]'s records, which ADKRA's store imports; the paper's
//! experiments, which put the two together, live in `experiment`.
//!
//! ```
//! use nao_exec::sim::{region::Grid, NaoSim};
//!
//! let sim = NaoSim::default();
//! let grid = Grid {
//!     distance_min_cm: 14.0,
//!     distance_max_cm: 24.0,
//!     distance_step_cm: 2.0,
//!     angle_min_deg: -30.0,
//!     angle_max_deg: 5.0,
//!     angle_step_deg: 5.0,
//! };
//! let region = sim.success_region(&grid);
//! assert!(region.contains(18.0, -5.0));
//! ```

pub mod backend;
pub mod exec;
pub mod remote;
pub mod sim;
