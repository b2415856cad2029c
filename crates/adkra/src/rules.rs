//! Refinement rules: which anomaly to refine when a failure shows several.
//!
//! The relationships between an action's attributes form a directed graph,
//! an edge from a *master* to its *slave* (the paper's Figure 13: the angle
//! is the slave of the distance). They come from the configuration and from
//! the experience store's relationships table (kind `master-slave`), and a
//! learned linear relationship is stored there too (kind `linear`).
//!
//! The rule, applied to the anomalies of one failure:
//! 1. Only anomalies that can be refined are candidates: a point anomaly
//!    whose attribute has a constraint on the side the outlier lies
//!    (above its nearest TD neighbour: an upper bound; below: a lower one), or
//!    a collective anomaly.
//! 2. A collective anomaly refines the slave of the pair (the paper: "the
//!    refinement system is set to only learn and refine the HeadYawAngle
//!    attribute"); with no edge between the two, the later attribute in
//!    precondition order is taken as the slave.
//! 3. Point anomalies come before collective ones, and among point anomalies
//!    an attribute none of whose masters is anomalous comes first: a slave's
//!    admissible range depends on its master, so a slave that looks
//!    anomalous next to an anomalous master may be explained by the master.
//!    Ties go to the larger detector score.
//!
//! One anomaly is refined per failure (the paper's single `Out`); the others
//! are reported.

use petgraph::stable_graph::{NodeIndex, StableGraph};
use petgraph::Direction;

use crate::attributes::AttributeIdx;
use crate::detect::{Anomaly, AnomalyKind};

/// The kind of an edge.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum RelationKind {
    /// Given by the engineer.
    MasterSlave,
    /// Learned by the linear learner.
    Linear,
}

/// The master/slave graph of one action's attributes.
#[derive(Debug, Clone, Default)]
pub(crate) struct RelationshipGraph {
    graph: StableGraph<AttributeIdx, RelationKind>,
}

impl RelationshipGraph {
    /// A graph with one node per attribute.
    pub fn new(n_attributes: usize) -> RelationshipGraph {
        let mut graph = StableGraph::new();
        for idx in 0..n_attributes {
            graph.add_node(AttributeIdx(idx));
        }
        RelationshipGraph { graph }
    }

    fn node(&self, attribute: AttributeIdx) -> Option<NodeIndex> {
        self.graph
            .node_indices()
            .find(|it| self.graph[*it] == attribute)
    }

    /// Adds `master -> slave` (once per kind).
    pub fn add(&mut self, master: AttributeIdx, slave: AttributeIdx, kind: RelationKind) {
        let (Some(from), Some(to)) = (self.node(master), self.node(slave)) else {
            return;
        };
        let exists = self
            .graph
            .edges_connecting(from, to)
            .any(|edge| *edge.weight() == kind);
        if !exists && from != to {
            self.graph.add_edge(from, to, kind);
        }
    }

    /// Whether `master -> slave` is an edge.
    pub(crate) fn is_master_of(&self, master: AttributeIdx, slave: AttributeIdx) -> bool {
        match (self.node(master), self.node(slave)) {
            (Some(from), Some(to)) => self.graph.contains_edge(from, to),
            _ => false,
        }
    }

    /// The masters of an attribute.
    pub(crate) fn masters(&self, slave: AttributeIdx) -> Vec<AttributeIdx> {
        let Some(node) = self.node(slave) else {
            return Vec::new();
        };
        self.graph
            .neighbors_directed(node, Direction::Incoming)
            .map(|it| self.graph[it])
            .collect()
    }

    /// For a collective anomaly over `(a, b)`: `(master, slave)`.
    pub(crate) fn orient(&self, a: AttributeIdx, b: AttributeIdx) -> (AttributeIdx, AttributeIdx) {
        // With no edge, the later attribute in precondition order is the slave.
        let b_is_master = self.is_master_of(b, a) || (!self.is_master_of(a, b) && b < a);
        if b_is_master {
            (b, a)
        } else {
            (a, b)
        }
    }

    /// Orders the refinable anomalies by the rule above (best first).
    pub(crate) fn rank<'a>(
        &self,
        anomalies: &'a [Anomaly],
        refinable: impl Fn(&Anomaly) -> bool,
    ) -> Vec<&'a Anomaly> {
        let anomalous: Vec<AttributeIdx> = anomalies
            .iter()
            .filter(|it| it.kind == AnomalyKind::Point)
            .map(|it| it.attribute)
            .collect();
        let mut res: Vec<&Anomaly> = anomalies.iter().filter(|it| refinable(it)).collect();
        let rank = |anomaly: &Anomaly| match anomaly.kind {
            AnomalyKind::Point => {
                let has_anomalous_master = self
                    .masters(anomaly.attribute)
                    .iter()
                    .any(|it| anomalous.contains(it));
                u8::from(has_anomalous_master)
            }
            AnomalyKind::Collective => 2,
        };
        res.sort_by(|a, b| rank(a).cmp(&rank(b)).then(b.score.total_cmp(&a.score)));
        res
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(attribute: usize, score: f64) -> Anomaly {
        Anomaly {
            attribute: AttributeIdx(attribute),
            value: 0.0,
            partner: None,
            score,
            kind: AnomalyKind::Point,
        }
    }

    #[test]
    fn masters_come_before_their_anomalous_slaves() {
        let mut graph = RelationshipGraph::new(2);
        graph.add(AttributeIdx(0), AttributeIdx(1), RelationKind::MasterSlave);
        let anomalies = [point(1, 5.0), point(0, 1.0)];
        let ranked = graph.rank(&anomalies, |_| true);
        assert_eq!(ranked[0].attribute, AttributeIdx(0));
        // Without the edge the score decides.
        let ranked = RelationshipGraph::new(2).rank(&anomalies, |_| true);
        assert_eq!(ranked[0].attribute, AttributeIdx(1));
    }

    #[test]
    fn orientation_follows_the_graph() {
        let mut graph = RelationshipGraph::new(2);
        assert_eq!(
            graph.orient(AttributeIdx(1), AttributeIdx(0)),
            (AttributeIdx(0), AttributeIdx(1))
        );
        graph.add(AttributeIdx(1), AttributeIdx(0), RelationKind::MasterSlave);
        assert_eq!(
            graph.orient(AttributeIdx(0), AttributeIdx(1)),
            (AttributeIdx(1), AttributeIdx(0))
        );
    }
}
