//! nao-exec
pub mod sim;
