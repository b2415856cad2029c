//! Walks over every span of a tree (span invariants, comparison ignoring spans).
