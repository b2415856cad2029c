//! `nao-exec`: the executor side of `pddl-refine`, and the only crate that
//! talks to a robot or a simulator.
//!
//! [`sim`] is a simulated NAO H25 V5 in the paper's kitchen: right-arm
//! kinematics decide whether a grip succeeds, a camera model with seeded
//! noise estimates distance and angle, and [`svg`] draws the success region
//! and line plots.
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
//! assert!(nao_exec::svg::region_svg(&region).starts_with("<svg"));
//! ```

pub mod backend;
pub mod exec;
pub mod experiment;
pub mod remote;
pub mod sim;
pub mod svg;
