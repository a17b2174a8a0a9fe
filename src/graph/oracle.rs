//! [`ContactOracle`]: what graph generation needs to know about the two bodies.

use crate::contact::{ContactFormation, ElementaryContact, PrincipalContact};
use crate::model::Polyhedron;
use crate::se3::Pose;

/// The geometric questions graph generation (and the planner) asks.
///
/// The contact model answers them ([`crate::contact`]); tests may answer them with a simpler
/// model. A pose is the moving object's frame relative to the fixed environment's frame.
pub trait ContactOracle {
    /// The manipulated object, in its own frame.
    fn moving(&self) -> &Polyhedron;

    /// The environment, in its own (the task) frame.
    fn fixed(&self) -> &Polyhedron;

    /// The contact formation that holds at `pose`: the principal contacts within tolerance,
    /// after the boundary-element rule. `None` when the bodies penetrate or the contact is
    /// degenerate (vertex-vertex, vertex-edge, edge-vertex), i.e. the pose is no CF's.
    fn classify(&self, pose: &Pose) -> Option<ContactFormation>;

    /// [`classify`](Self::classify), when the CF is one that `wanted` accepts; `None` otherwise.
    /// An oracle may skip its costly checks (the penetration test) for an unwanted CF; the
    /// answer is the same as filtering [`classify`](Self::classify).
    fn classify_where(
        &self,
        pose: &Pose,
        wanted: &dyn Fn(&ContactFormation) -> bool,
    ) -> Option<ContactFormation> {
        self.classify(pose).filter(|cf| wanted(cf))
    }

    /// A length that sets the scale of motions (m): the moving object's size by default.
    /// Every tolerance and step of graph generation is a fraction of it, so the graph does not
    /// depend on the unit of length.
    fn length(&self) -> f64 {
        self.moving().size()
    }

    /// The distance (m) below which two features count as touching in
    /// [`classify`](Self::classify).
    fn distance_tolerance(&self) -> f64;

    /// The PCs touching at `pose` when every pair of features closer than `tolerance` (m)
    /// counts as touching (boundary-element rule applied; no penetration test); `None` when a
    /// degenerate contact touches at that tolerance. At a tolerance above
    /// [`distance_tolerance`](Self::distance_tolerance) this decides whether a pose is a
    /// *robust* pose of its CF ([`super::witness::robust_witness`]).
    fn touching_within(&self, pose: &Pose, tolerance: f64) -> Option<ContactFormation>;

    /// The elementary contacts of each PC of `cf` at `pose` (one per boundary point of its
    /// contacting area, with the normal from the environment towards the object), environment
    /// frame; `None` when they cannot be computed. Generation uses the points to keep only
    /// relaxations whose features touch at the pose, and the points with their normals to find
    /// the motions that open a chosen set of contacts (first-order separation `n·v(c) > 0`).
    fn elementary_contacts(
        &self,
        cf: &ContactFormation,
        pose: &Pose,
    ) -> Option<Vec<(PrincipalContact, Vec<ElementaryContact>)>>;
}

/// The contact model answers the oracle's questions: a pose's CF is its classification when
/// the contact is regular and nothing penetrates.
impl ContactOracle for crate::contact::ContactScene {
    fn moving(&self) -> &Polyhedron {
        crate::contact::ContactScene::moving(self)
    }

    fn fixed(&self) -> &Polyhedron {
        crate::contact::ContactScene::fixed(self)
    }

    /// The touching CF, then the penetration test (the boolean one, [`crate::contact::penetrates`]).
    fn classify(&self, pose: &Pose) -> Option<ContactFormation> {
        self.classify_where(pose, &|_| true)
    }

    /// The touching CF first; the penetration test only for a wanted, regular one.
    fn classify_where(
        &self,
        pose: &Pose,
        wanted: &dyn Fn(&ContactFormation) -> bool,
    ) -> Option<ContactFormation> {
        let (cf, degenerate) = crate::contact::touching_formation(self, pose).ok()?;
        (degenerate.is_empty() && wanted(&cf) && !self.penetrates(pose)).then_some(cf)
    }

    fn distance_tolerance(&self) -> f64 {
        crate::contact::ContactScene::distance_tolerance(self)
    }

    /// The angle tolerance grows with the distance tolerance (`tolerance / L`, at least the
    /// scene's): two edges nearly parallel over the object's size are within `tolerance` of
    /// each other along it.
    fn touching_within(&self, pose: &Pose, tolerance: f64) -> Option<ContactFormation> {
        let angle = self
            .angle_tolerance()
            .max(tolerance / ContactOracle::length(self))
            .min(1.0);
        let (cf, degenerate) =
            crate::contact::touching_formation_with(self, pose, tolerance, angle).ok()?;
        degenerate.is_empty().then_some(cf)
    }

    fn elementary_contacts(
        &self,
        cf: &ContactFormation,
        pose: &Pose,
    ) -> Option<Vec<(PrincipalContact, Vec<ElementaryContact>)>> {
        let areas = crate::contact::contact_areas(self, cf, pose).ok()?;
        Some(areas.into_iter().map(|(pc, area)| (pc, area.ecs)).collect())
    }
}
