//! What a domain and problem mean, above their syntax: facts resolved once
//! so that every tool (grounder, validator, ADKRA, the executor) reads the
//! same answer instead of deriving its own.
//!
//! - [`TypeHierarchy`]: the types and their supertypes (the checker's
//!   type errors and the objects' types both read it).
//! - [`Typing`]: the objects and constants, their declared types, and
//!   which objects have a type.
//! - [`Symbols`]: the predicates, functions and actions, interned, with
//!   their arity and whether any effect changes them.

mod hierarchy;
pub(crate) mod name_map;
mod symbols;
mod typing;

pub(crate) use hierarchy::parent_names;
pub use hierarchy::{TypeHierarchy, TypeId, OBJECT};
pub use symbols::{ActionId, FunctionId, PredicateId, Symbol, Symbols};
pub use typing::{ObjectId, Typing, ROOT_TYPE};
