//! The one integration-test binary of `pddl-parse` (STYLE.md section 6).
mod corpus;
mod edit;
mod invalid;
mod parse;
mod print;
mod roundtrip;
