//! `adkra`: anomaly detection and knowledge refinement over execution
//! experience, as in "Experience-based Refinement of Task Planning Knowledge
//! in Autonomous Robots".
//!
//! - [`experience`]: execution records and their JSON Lines form.
//! - [`store`]: the SQLite experience store (training data, KB versions,
//!   refinements, attribute relationships).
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

pub mod experience;
pub mod store;
