//! Span-preserving edits.
