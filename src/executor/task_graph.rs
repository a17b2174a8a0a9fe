//! [`Client::recognition_graph`]: a task's contact state graph (`GET /v1/tasks/{id}/graph`) as
//! the recogniser's candidates ([`CandidateGraph`]).

use serde::Deserialize;

use super::client::{Client, ClientError, ProblemBody};
use crate::contact::{ContactFormation, PrincipalContact};
use crate::recognition::CandidateGraph;

/// The part of the graph document the recogniser needs: each node's principal contacts (by
/// feature ids) and the arcs' ends (the document's other fields are not read).
#[derive(Debug, Deserialize)]
struct GraphCfs {
    nodes: Vec<NodeCf>,
    arcs: Vec<ArcEnds>,
}

#[derive(Debug, Deserialize)]
struct NodeCf {
    id: usize,
    principal_contacts: Vec<PrincipalContact>,
}

#[derive(Debug, Deserialize)]
struct ArcEnds {
    from: usize,
    to: usize,
}

impl Client {
    /// The contact state graph of `task` as recognition candidates: its nodes' CFs, its arcs
    /// as the transitions (free space joined to the one-contact CFs). `None` for a task
    /// without a graph (an explicit path: 404 `urn:cfplan:problem:no-graph`).
    pub fn recognition_graph(&self, task: &str) -> Result<Option<CandidateGraph>, ClientError> {
        let g: GraphCfs = match self.get_json(&format!("/v1/tasks/{task}/graph")) {
            Err(ClientError::Status { status: 404, body })
                if serde_json::from_str::<ProblemBody>(&body)
                    .is_ok_and(|p| p.kind == "urn:cfplan:problem:no-graph") =>
            {
                return Ok(None);
            }
            other => other?,
        };
        // Node ids are the document's indices; map them to positions all the same.
        let position = |id: usize| g.nodes.iter().position(|n| n.id == id);
        let formations = g
            .nodes
            .iter()
            .map(|n| ContactFormation::new(n.principal_contacts.iter().copied()))
            .collect();
        let arcs = g
            .arcs
            .iter()
            .filter_map(|a| Some((position(a.from)?, position(a.to)?)))
            .collect();
        Ok(Some(CandidateGraph::from_parts(formations, arcs)))
    }
}
