//! `adkra`: anomaly detection and knowledge refinement over execution
//! experience, as in "Experience-based Refinement of Task Planning Knowledge
//! in Autonomous Robots".
//!
//! - [`experience`]: execution records and their JSON Lines form.
//! - [`store`]: the SQLite experience store (training data, KB versions,
//!   refinements, attribute relationships).

pub mod experience;
pub mod store;
