//! [`CandidateGraph`]: the CFs a recogniser chooses from and the arcs between them — a task's
//! whole contact state graph, not only its planned path, so that a CF the plan never visits
//! (an offset environment, an unplanned push) is still recognised for what it is.

use std::collections::HashMap;

use crate::contact::ContactFormation;
use crate::graph::ContactStateGraph;

/// The candidate CFs and the arcs between them (candidate index pairs, either way).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CandidateGraph {
    /// The candidate CFs, each once.
    pub formations: Vec<ContactFormation>,
    /// The arcs (indices into `formations`).
    pub arcs: Vec<(usize, usize)>,
}

impl CandidateGraph {
    /// The nodes and arcs of a contact state graph, with free space added (when the graph
    /// does not hold it) and joined to every one-contact CF.
    pub fn from_graph(graph: &ContactStateGraph) -> Self {
        let g = graph.graph();
        let formations = g.node_indices().map(|i| g[i].cf.clone()).collect();
        let arcs = g
            .edge_indices()
            .filter_map(|e| g.edge_endpoints(e))
            .map(|(a, b)| (a.index(), b.index()))
            .collect();
        Self::from_parts(formations, arcs)
    }

    /// `formations` (repeats merged) with `arcs` between them, free space added as in
    /// [`from_graph`](Self::from_graph). Arcs that name no formation are dropped.
    pub fn from_parts(formations: Vec<ContactFormation>, arcs: Vec<(usize, usize)>) -> Self {
        let mut out = Self::default();
        let mut index: HashMap<ContactFormation, usize> = HashMap::new();
        let map: Vec<usize> = formations
            .into_iter()
            .map(|f| out.add(f, &mut index))
            .collect();
        out.arcs = arcs
            .into_iter()
            .filter_map(|(a, b)| Some((*map.get(a)?, *map.get(b)?)))
            .collect();
        if !out.formations.iter().any(ContactFormation::is_free) {
            let free = out.formations.len();
            for (i, f) in out.formations.iter().enumerate() {
                if f.len() == 1 {
                    out.arcs.push((i, free));
                }
            }
            out.formations.push(ContactFormation::free());
        }
        out
    }

    fn add(&mut self, f: ContactFormation, index: &mut HashMap<ContactFormation, usize>) -> usize {
        *index.entry(f.clone()).or_insert_with(|| {
            self.formations.push(f);
            self.formations.len() - 1
        })
    }

    /// The index of `cf`, if it is a candidate.
    pub fn position(&self, cf: &ContactFormation) -> Option<usize> {
        self.formations.iter().position(|f| f == cf)
    }

    /// Adds `path` (CFs in order; each consecutive pair an arc) to the candidates: CFs not yet
    /// among them are appended (a one-contact one joined to free space). Returns the indices
    /// of the path's CFs.
    pub fn add_path<'a>(
        &mut self,
        path: impl IntoIterator<Item = &'a ContactFormation>,
    ) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for f in path {
            let i = self.position(f).unwrap_or_else(|| {
                self.formations.push(f.clone());
                let i = self.formations.len() - 1;
                if f.len() == 1
                    && let Some(free) = self.position(&ContactFormation::free())
                {
                    self.arcs.push((i, free));
                }
                i
            });
            if let Some(&j) = out.last()
                && j != i
            {
                self.arcs.push((j, i));
            }
            out.push(i);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{PcKind, PrincipalContact};
    use crate::model::FeatureId;

    fn cf(faces: &[usize]) -> ContactFormation {
        ContactFormation::new(faces.iter().map(|&f| {
            PrincipalContact::new(PcKind::FaceFace, FeatureId::Face(f), FeatureId::Face(f)).unwrap()
        }))
    }

    #[test]
    fn repeats_merge_free_space_joins_single_contacts_and_paths_extend() {
        let g = CandidateGraph::from_parts(
            vec![cf(&[0, 1]), cf(&[0]), cf(&[0, 1]), cf(&[1])],
            vec![(0, 1), (2, 3), (1, 9)],
        );
        assert_eq!(g.formations.len(), 4);
        assert_eq!(g.formations[3], ContactFormation::free());
        assert_eq!(g.arcs, vec![(0, 1), (0, 2), (1, 3), (2, 3)]);
        let mut g = g;
        let path = [cf(&[0, 1]), cf(&[2]), cf(&[2]), cf(&[0, 1, 2])];
        let idx = g.add_path(path.iter());
        assert_eq!(idx, vec![0, 4, 4, 5]);
        assert!(g.arcs.contains(&(0, 4)) && g.arcs.contains(&(4, 3)) && g.arcs.contains(&(4, 5)));
    }
}
