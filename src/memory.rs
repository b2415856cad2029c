//! The process's heap, counted: the planner's `--memory-limit` is checked
//! against what is really allocated (grounding included), not against an
//! estimate of the search's own structures. `cap` wraps the system
//! allocator with one atomic counter; no limit is set on it, so running out
//! is always reported by the planner's own poll, never as an abort.

#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

/// Bytes allocated now.
pub fn allocated() -> usize {
    ALLOCATOR.allocated()
}
