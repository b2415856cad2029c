//! `adkra`: anomaly detection and knowledge refinement over execution
//! experience, as in "Experience-based Refinement of Task Planning Knowledge
//! in Autonomous Robots".
//!
//! - [`experience`]: execution records and their JSON Lines form.
//! - [`store`]: the SQLite experience store (training data, KB versions,
//!   refinements, attribute relationships).
//! - [`attributes`]: the attributes and bounds of an arbitrary numeric domain.
//! - [`detect`]: anomaly detectors (Algorithm 2, density, collective).
//! - [`rules`]: the refinement rules over the master/slave graph.
//! - [`learn`]: learners (Algorithm 3 and beyond) and Algorithm 4's test.
//! - [`engine`]: Algorithm 1, [`Adkra`].
//! - [`apply`]: refinements as AST edits and span-preserving text rewrites.
//! - [`metrics`]: the paper's Table 1.
//!
//! ```
//! use adkra::store::ExperienceStore;
//!
//! let mut store = ExperienceStore::open_in_memory().unwrap();
//! let jsonl = r#"{"action": "grip", "args": ["nao"], "outcome": "succeeded", "observed": {"(HWANGLE nao)": -10}}"#;
//! assert_eq!(store.import_jsonl(jsonl.as_bytes()).unwrap(), 1);
//! let mut exported = Vec::new();
//! store.export_jsonl(&mut exported).unwrap();
//! assert_eq!(
//!     String::from_utf8(exported).unwrap(),
//!     "{\"id\":1,\"action\":\"grip\",\"args\":[\"nao\"],\"outcome\":\"succeeded\",\"observed\":{\"(hwangle nao)\":-10.0}}\n"
//! );
//! ```
//!
//! Algorithm 1 on a one-action domain: successes at 1..4, a failure at 7 with
//! the bound at 9; the paper's learner moves the bound one step from the
//! outlier, to 6 (the default learner, [`LearnerKind::Estimate`], takes the
//! middle of the gap between the last success and the failure, 5.5).
//!
//! ```
//! use adkra::experience::parse_json_line;
//! use adkra::{Adkra, Config, LearnerKind};
//! use pddl_parse::{parse_domain, parse_problem, FileId};
//!
//! let domain = "(define (domain d) (:functions (x) (b))
//!   (:action act :parameters () :precondition (< (x) (b)) :effect (and)))";
//! let problem = "(define (problem p) (:domain d) (:init (= (x) 0) (= (b) 9)) (:goal (and)))";
//! let config = Config {
//!     observed: vec!["x".into()],
//!     learner: LearnerKind::Paper,
//!     ..Config::default()
//! };
//! let mut engine = Adkra::new(
//!     parse_domain(domain, FileId(0)).tree,
//!     parse_problem(problem, FileId(1)).tree,
//!     config,
//! )
//! .unwrap();
//! for (value, outcome) in [(1, "succeeded"), (4, "succeeded"), (7, "failed")] {
//!     let line = format!(r#"{{"action": "act", "args": [], "outcome": "{outcome}", "observed": {{"(x)": {value}}}}}"#);
//!     engine.observe(&parse_json_line(&line).unwrap()).unwrap();
//! }
//! let texts = engine.refined_texts(domain, problem).unwrap();
//! assert!(texts.problem.contains("(= (b) 6)"));
//! assert_eq!(engine.reports()[0].status.as_str(), "temporary");
//! ```

pub mod apply;
pub mod attributes;
mod config;
mod detect;
pub mod engine;
mod error;
pub mod experience;
#[cfg(test)]
mod fixtures;
mod learn;
pub mod metrics;
mod rules;
pub mod store;

pub use config::{Config, DetectorKind, LearnerKind};
pub use engine::{Adkra, Event, RefinementReport, Step};
pub use error::AdkraError;
pub use learn::explore::{ExploreBudget, PREFERRED_RISK};
pub use learn::Estimate;
