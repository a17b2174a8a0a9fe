//! Step 2 of classification: the boundary-element rule (paper §2.1).

use crate::contact::scene::Closures;

use super::broad_phase::Touch;

/// The boundary-element rule (step 2 of the module docs), with the scene's precomputed region
/// closures of each body's features.
pub(crate) fn reduce(cl_a: &Closures, cl_b: &Closures, pairs: &[Touch]) -> Vec<Touch> {
    pairs
        .iter()
        .filter(|p| {
            !pairs.iter().any(|q| {
                q.moving.dimension() + q.fixed.dimension()
                    > p.moving.dimension() + p.fixed.dimension()
                    && cl_a.of(q.moving).contains(&p.moving)
                    && cl_b.of(q.fixed).contains(&p.fixed)
            })
        })
        .copied()
        .collect()
}
