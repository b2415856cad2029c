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

pub mod apply;
pub mod attributes;
pub mod config;
pub mod detect;
pub mod engine;
mod error;
pub mod experience;
pub mod learn;
pub mod metrics;
pub mod rules;
pub mod store;

pub use config::{Config, DetectorKind, LearnerKind};
pub use engine::{Adkra, Event, RefinementReport};
pub use error::AdkraError;
