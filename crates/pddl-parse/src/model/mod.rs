//! What a domain and problem mean, above their syntax: facts resolved once
//! so that every tool (grounder, validator, ADKRA, the executor) reads the
//! same answer instead of deriving its own.
//!
//! - [`Typing`]: the objects and constants, their declared types and the
//!   type hierarchy, and which objects have a type.

mod typing;

pub use typing::{ObjectId, Typing, ROOT_TYPE};
