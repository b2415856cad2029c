//! The relaxation against a reference written from the definitions, on
//! the corpus and the shared benchmarks. Unit tests, so the relaxation's
//! internals stay private to the crate.

mod counting;
mod equality;
#[path = "../../../tests/it/paths.rs"]
#[allow(
    dead_code,
    reason = "shared with the integration tests, which use all of it"
)]
mod paths;
mod reference;
