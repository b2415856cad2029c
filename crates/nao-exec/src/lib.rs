//! nao-exec: the NAO executor and simulator.
pub mod sim;
pub mod svg;
