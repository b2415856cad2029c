//! A robot across a socket: the JSON-lines protocol of `docs/PROTOCOL.md`
//! over TCP. [`RemoteBackend`] is the executor's side (it reconnects with
//! backoff, and turns a robot lost mid-action into a failed-unknown
//! execution); [`serve`] is the robot's side, exposing any [`Backend`]
//! (`pddl-refine nao serve` exposes the simulator).
//!
//! [`Backend`]: crate::exec::Backend

mod client;
mod protocol;
mod server;

pub use client::{Backoff, RemoteBackend};
pub use protocol::{Message, PROTOCOL};
pub use server::{serve, serve_with, ServeOptions, MAX_LINE_BYTES};
