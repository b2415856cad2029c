//! Robots behind [`crate::exec::Backend`]:
//!
//! - [`truth::TrueModelBackend`]: any PDDL domain; a hidden correct domain
//!   and problem decide whether a step succeeds and supply the observed
//!   values, which makes every benchmark domain a test bed for refinement;
//! - [`nao::NaoBackend`]: the kitchen scenario on a simulated arm;
//! - [`crate::remote::RemoteBackend`]: a robot across a socket.

pub mod nao;
pub mod truth;
mod walk;

pub use nao::{ArmModel, GripVerdict, KitchenWorld, NaoBackend};
pub use truth::TrueModelBackend;
