//! Step 2 of classification: the boundary-element rule (paper §2.1).

use crate::contact::scene::Closures;

use super::broad_phase::Touch;

/// The boundary-element rule (step 2 of the module docs), with the scene's precomputed region
/// closures of each body's features: the pairs of `pairs` that no other pair absorbs, into
/// `kept` (cleared first; it keeps its allocation).
pub(crate) fn reduce_into(
    cl_a: &Closures,
    cl_b: &Closures,
    pairs: &[Touch],
    kept: &mut Vec<Touch>,
) {
    kept.clear();
    kept.extend(pairs.iter().filter(|p| {
        !pairs.iter().any(|q| {
            q.moving.dimension() + q.fixed.dimension() > p.moving.dimension() + p.fixed.dimension()
                && cl_a.of(q.moving).contains(&p.moving)
                && cl_b.of(q.fixed).contains(&p.fixed)
        })
    }));
}
