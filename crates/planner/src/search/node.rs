//! Per-state search data, shared by every engine.

use crate::task::OpId;

/// `parent` of the initial state.
pub(crate) const NO_PARENT: u32 = u32::MAX;

/// One state's search data, indexed by its [`StateId`](crate::state::StateId).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub parent: u32,
    pub op: u32,
    pub g: f64,
    pub h: f64,
    pub closed: bool,
}

// One node per reached state: its size is the search's memory.
const _: () = assert!(std::mem::size_of::<Node>() == 32);

/// Follows parents from `goal` back to the initial state.
pub(crate) fn trace(nodes: &[Node], goal: u32) -> Vec<OpId> {
    let mut ops = Vec::new();
    let mut current = goal;
    while nodes[current as usize].parent != NO_PARENT {
        ops.push(OpId(nodes[current as usize].op));
        current = nodes[current as usize].parent;
    }
    ops.reverse();
    ops
}
