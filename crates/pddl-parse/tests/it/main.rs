//! The one integration-test binary of `pddl-parse`.

mod edit;
mod print;
mod roundtrip;
