//! The one integration-test binary of `pddl-parse` (STYLE.md section 6).
mod corpus;
mod edit;
mod invalid;
mod own_corpus;
mod parse;
mod print;
mod roundtrip;
mod wild;
