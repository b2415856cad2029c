//! nao-exec
pub mod backend;
pub mod exec;
