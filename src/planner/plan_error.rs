//! [`PlanError`]: why no compliant path was planned, with what to change.

/// Why no path was planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The plan was cancelled through [`PlannerOptions::cancel`](super::PlannerOptions::cancel).
    #[error("the planning was cancelled")]
    Cancelled,
    /// A CF the user named is not a node of the contact state graph.
    #[error(
        "{role} contact formation {cf} is not in the contact state graph (infeasible, or not \
         reachable by relaxation from the graph's seeds)"
    )]
    NotInGraph {
        /// "start", "via 2", "goal".
        role: String,
        /// The CF's label.
        cf: String,
    },
    /// Two consecutive named CFs are not connected in the graph: they lie in different CF
    /// families (connected pieces of the graph), each named.
    #[error(
        "no sequence of adjacent contact formations leads from {from} to {to}: the graph's \
         family of {from} ({from_family}) and that of {to} ({to_family}) are not connected, \
         not even through free space; name a via contact formation that touches both \
         families' features (a contact made at the passage between them), give start/goal \
         poses nearer each other, or raise graph.max_nodes / graph.max_duration_s if the \
         graph is partial"
    )]
    Unreachable {
        /// Label of the CF the leg starts at.
        from: String,
        /// Label of the CF it should reach.
        to: String,
        /// The CFs connected to `from`, in words (count and the most constrained).
        from_family: String,
        /// The CFs connected to `to`, in words.
        to_family: String,
    },
    /// The start or goal pose is not in its CF: by how much it misses it, and which contact
    /// fails.
    #[error(
        "the {role} pose is classified as {found}, not as the {role} contact formation {cf}: \
         {failing}; the nearest pose that makes the contacts' equations hold is {miss_m:.3e} m \
         and {miss_rad:.3e} rad away"
    )]
    PoseNotInCf {
        /// "start" or "goal".
        role: &'static str,
        /// What the pose is.
        found: String,
        /// What it should be.
        cf: String,
        /// Translation (m) from the pose to its Newton projection onto the CF's contact
        /// equations (NaN when the projection does not converge).
        miss_m: f64,
        /// Rotation (rad) from the pose to that projection (NaN likewise).
        miss_rad: f64,
        /// Which contact fails, in words: the PC of the CF whose equations the pose misses
        /// most (with the distance), or the contacts it makes that the CF does not, or that
        /// the object penetrates or touches degenerately.
        failing: String,
    },
    /// The graph has no evidence for a transition (should not happen for generated graphs).
    #[error("no transition motion from {from} to {to} in the graph")]
    NoTransition {
        /// From.
        from: String,
        /// To.
        to: String,
    },
    /// The PRM used all its samples without a compliant motion within a CF: the leg, how
    /// far apart the two pieces of the roadmap stayed, and what to change.
    #[error(
        "no compliant motion found within contact formation {cf} on the leg {leg}: the \
         roadmap ({roadmap} poses) grown from the leg's first pose came no nearer than {gap:.3e} \
         m (translation + object size · rotation) to the part grown from its last pose, and \
         {rejected} of {samples} samples left {cf} (met another contact, or penetrated){transit}{families}; \
         the passage is narrower than the samples reach: name a via contact formation that \
         makes contact through it (e.g. a contact with the passage's wall), give start/goal \
         poses on either side of it, or raise the PRM sample count"
    )]
    NoMotionInCf {
        /// The CF's label.
        cf: String,
        /// The leg, in words: "from the start pose to the transition into {…}", ….
        leg: String,
        /// The PRM's sample count.
        samples: usize,
        /// See [`InCfFailure::Exhausted`](super::InCfFailure::Exhausted): the distance between the two roadmap pieces (m).
        gap: f64,
        /// Poses in the roadmap.
        roadmap: usize,
        /// Samples that left the CF.
        rejected: usize,
        /// In free space, how the lift–carry–lower transit failed, in words (empty otherwise;
        /// boxed, as the two texts below keep the error small enough to return by value).
        transit: Box<str>,
        /// In free space between two CF families joined only through it: both, named (empty
        /// otherwise).
        families: Box<str>,
    },
    /// The time budget ran out before the path was complete.
    #[error(
        "no compliant path found within the time budget of {budget_s} s (stopped while \
         planning the motion within contact formation {cf}, {done} of {total} CFs done); \
         raise the time budget"
    )]
    OutOfTime {
        /// The budget (s).
        budget_s: f64,
        /// The label of the CF being planned.
        cf: String,
        /// CFs of the sequence whose motion was complete.
        done: usize,
        /// CFs in the sequence.
        total: usize,
    },
    /// A CF's constraint equations cannot be built.
    #[error("the constraints of contact formation {cf} cannot be built")]
    BadConstraints {
        /// The CF's label.
        cf: String,
    },
    /// The step limits are not positive finite numbers.
    #[error(
        "the planner's step limits must be positive finite numbers, got translation {translation} \
         and rotation {rotation}"
    )]
    InvalidSteps {
        /// Δtrans given (m).
        translation: f64,
        /// Δrot given (rad).
        rotation: f64,
    },
}
