//! A brute-force enumeration of a contact state graph, written independently of `generate`'s
//! search: the test oracle the generator's node and arc sets are compared with exactly.
//!
//! **Scope.** A convex moving object against the fixed faces that face the seed's region (the
//! seed object's centroid lies on the face's outer side, and the face's box is within the
//! region). For a convex object every PC with a fixed face's interior is a support contact: the
//! object lies on the outer side of the face's plane, so at most one of its features touches the
//! face (the support feature in the direction `−n`), and a PC set assigns each local face none
//! or one moving feature — sound, no CF is left out by it. PCs with a *concave* fixed edge
//! (face-edge, edge-edge) or with a fixed vertex all of whose edges are concave (face-vertex)
//! cannot hold for a convex object (its local cone would have to fit in the fixed solid's
//! complement, a wedge of less than π, while containing a line or a half-space), so they are left
//! out too. The fixed edges and vertices considered are those of the local faces; a scene with a
//! convex one in the region is refused (panic: this is test code).
//!
//! **Nodes.** Every PC set is decided by searching for a robust witness
//! ([`robust_witness`]) with many seeded restarts: an orientation that maps a random direction of
//! the relative interior of each chosen moving feature's normal cone onto the opposed fixed
//! face normal (Kabsch), a translation that puts each chosen feature on its face and every other
//! local face a random gap away, then Newton projection onto the CF and the robust check.
//!
//! **Arcs.** `A — B` for B a relaxation of A (each PC kept, relaxed per the lattice or removed,
//! any number at once): a motion from one of A's robust witnesses along B's tangent space, in
//! seeded random directions at several lengths, whose poses classify as A or B only and whose
//! end is a robust pose of B.
//!
//! The graph compared is the relaxation closure of the seed's CF (the CFs reached from it by a
//! chain of relaxing motions, arcs followed from a CF to its relaxation only), with witnesses
//! within `reach · L` of the seed (as `GraphOptions::reach`).

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use nalgebra::{DMatrix, Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::ContactOracle;
use super::relaxation::relaxations;
use super::witness::robust_witness;
use crate::contact::constraint::scaled_gram_svd;
use crate::contact::{
    Constraints, ContactFormation, ContactScene, PrincipalContact, ProjectionOptions, perturb,
    project,
};
use crate::model::{Convexity, FeatureId, Polyhedron};
use crate::se3::{Pose, Vector6};

/// The enumerated graph: each CF with the robust witnesses found, and the arcs as CF pairs
/// (smaller first).
pub(super) struct Enumerated {
    pub nodes: BTreeMap<ContactFormation, Vec<Pose>>,
    pub arcs: BTreeSet<(ContactFormation, ContactFormation)>,
    /// PC sets decided (for the report).
    pub candidates: usize,
}

/// Tuning of the enumeration.
pub(super) struct Enumeration {
    /// Restarts per PC set.
    pub restarts: usize,
    /// Witnesses kept per CF (arcs are searched from each).
    pub witnesses: usize,
    /// Random directions per witness and relaxation in the arc search.
    pub arc_directions: usize,
    /// The region, as a fraction of `L` around the seed's translation.
    pub reach: f64,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for Enumeration {
    fn default() -> Self {
        Self {
            restarts: 48,
            witnesses: 4,
            arc_directions: 36,
            reach: 1.0,
            seed: 7,
        }
    }
}

/// The outward normals of the faces around `f` of `m`: the generators of its normal cone.
fn cone(m: &Polyhedron, f: FeatureId) -> Vec<Vector3<f64>> {
    let faces: Vec<usize> = match f {
        FeatureId::Face(i) => vec![i],
        FeatureId::Edge(e) => m.edges()[e].faces().to_vec(),
        FeatureId::Vertex(v) => m.vertices()[v].faces().to_vec(),
    };
    faces
        .iter()
        .map(|&i| m.faces()[i].normal().into_inner())
        .collect()
}

/// The vertices of feature `f` of `m`.
fn vertices_of(m: &Polyhedron, f: FeatureId) -> Vec<usize> {
    match f {
        FeatureId::Face(i) => m.faces()[i].vertices().to_vec(),
        FeatureId::Edge(e) => m.edges()[e].vertices().to_vec(),
        FeatureId::Vertex(v) => vec![v],
    }
}

/// The rotation that best maps each `u` onto its `w` (Kabsch, equal weights).
fn kabsch(pairs: &[(Vector3<f64>, Vector3<f64>)]) -> UnitQuaternion<f64> {
    let mut h = Matrix3::zeros();
    for (u, w) in pairs {
        h += w * u.transpose();
    }
    let svd = h.svd(true, true);
    let (uu, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let d = (uu * vt).determinant().signum();
    let r = uu * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * vt;
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r))
}

fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// Enumerates the graph of `scene` around `seed` (see the module docs).
pub(super) fn enumerate(scene: &ContactScene, seed: &Pose, options: &Enumeration) -> Enumerated {
    let (moving, fixed) = (scene.moving(), scene.fixed());
    assert!(moving.is_convex(), "the enumerator needs a convex object");
    let length = ContactOracle::length(scene);
    let reach = options.reach * length;
    let centre = seed * moving.centroid();
    let radius = (0..moving.vertices().len())
        .map(|v| (moving.position(v) - moving.centroid()).norm())
        .fold(0.0, f64::max);
    let local: Vec<usize> = (0..fixed.faces().len())
        .filter(|&f| {
            let face = &fixed.faces()[f];
            let outside = face.normal().dot(&centre.coords) - face.offset() > 0.0;
            let pts = fixed.face_points(f);
            let (lo, hi) = pts.iter().fold(
                (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                ),
                |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
            );
            let gap = (lo - centre.coords)
                .sup(&(centre.coords - hi))
                .sup(&Vector3::zeros())
                .norm();
            outside && gap <= reach + radius
        })
        .collect();
    // The edges and vertices of the local faces in the region: only concave ones are
    // supported.
    let near = |p: &Point3<f64>| (p - centre).norm() <= reach + radius;
    for &f in &local {
        for &e in fixed.faces()[f].edges() {
            let [a, b] = fixed.edge_points(e);
            let mid = nalgebra::center(&a, &b);
            let convex = fixed.edges()[e].convexity() == Convexity::Convex;
            assert!(
                !(convex && (near(&a) || near(&b) || near(&mid))),
                "convex fixed edge {e} in the region: not supported by the enumerator"
            );
        }
        for &v in fixed.faces()[f].vertices() {
            let all_concave = fixed.vertices()[v]
                .edges()
                .iter()
                .all(|&e| fixed.edges()[e].convexity() != Convexity::Convex);
            assert!(
                all_concave || !near(&fixed.position(v)),
                "fixed vertex {v} in the region: not supported by the enumerator"
            );
        }
    }

    let features: Vec<FeatureId> = moving.features().collect();
    let mut nodes: BTreeMap<ContactFormation, Vec<Pose>> = BTreeMap::new();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let k = local.len();
    let choices = features.len() + 1;
    let total = choices.pow(k as u32);
    for code in 0..total {
        // Decode the assignment: local face i gets feature (digit i − 1), or nothing (0).
        let mut c = code;
        let mut assign: Vec<Option<FeatureId>> = Vec::with_capacity(k);
        for _ in 0..k {
            let d = c % choices;
            c /= choices;
            assign.push((d > 0).then(|| features[d - 1]));
        }
        let pcs: Vec<PrincipalContact> = assign
            .iter()
            .zip(&local)
            .filter_map(|(a, &f)| {
                a.map(|m| PrincipalContact::from_features(m, FeatureId::Face(f)).unwrap())
            })
            .collect();
        let cf = ContactFormation::new(pcs);
        let Ok(constraints) = Constraints::new(&cf, moving, fixed) else {
            continue;
        };
        let mut found: Vec<Pose> = Vec::new();
        for _ in 0..options.restarts {
            // Orientation: the chosen features' normal cones onto the opposed face normals.
            let mut pairs = Vec::new();
            for (a, &f) in assign.iter().zip(&local) {
                if let Some(m) = a {
                    let gens = cone(moving, *m);
                    let mut u = Vector3::zeros();
                    for g in &gens {
                        u += g * rng.random_range(0.05..1.0);
                    }
                    pairs.push((u.normalize(), -fixed.faces()[f].normal().into_inner()));
                }
            }
            let rotation = match pairs.len() {
                0 => UnitQuaternion::from_scaled_axis(
                    random_unit(&mut rng) * rng.random_range(0.0..3.1),
                ),
                1 => {
                    let (u, w) = pairs[0];
                    let align = UnitQuaternion::rotation_between(&u, &w).unwrap_or_else(|| {
                        UnitQuaternion::from_scaled_axis(
                            random_unit(&mut rng) * std::f64::consts::PI,
                        )
                    });
                    UnitQuaternion::from_scaled_axis(w * rng.random_range(-3.1..3.1)) * align
                }
                _ => kabsch(&pairs),
            };
            // Cheap filter: each chosen feature must be (nearly) the support feature.
            let support_ok = assign.iter().zip(&local).all(|(a, &f)| {
                let Some(m) = a else { return true };
                let d = -fixed.faces()[f].normal().into_inner();
                let h = |v: usize| (rotation * moving.position(v).coords).dot(&d);
                let top = (0..moving.vertices().len())
                    .map(h)
                    .fold(f64::NEG_INFINITY, f64::max);
                vertices_of(moving, *m)
                    .iter()
                    .all(|&v| top - h(v) <= 0.05 * length)
            });
            if !support_ok {
                continue;
            }
            // Translation: chosen features on their faces, the other local faces a gap away,
            // as close to the seed as that allows (least squares about the seed's translation).
            let mut rows: Vec<(Vector3<f64>, f64)> = Vec::new();
            for (a, &f) in assign.iter().zip(&local) {
                let face = &fixed.faces()[f];
                let n = face.normal().into_inner();
                let gap = match a {
                    Some(_) => 0.0,
                    None => rng.random_range(0.01..0.3) * length,
                };
                // The object's lowest point towards the face (its support point in −n).
                let low = (0..moving.vertices().len())
                    .map(|v| n.dot(&(rotation * moving.position(v).coords)))
                    .fold(f64::INFINITY, f64::min);
                rows.push((n, face.offset() + gap - low));
            }
            let t0 = seed.translation.vector;
            let t = if rows.is_empty() {
                t0 + random_unit(&mut rng) * rng.random_range(0.0..0.5) * reach
            } else {
                let a = DMatrix::from_fn(rows.len(), 3, |r, c| rows[r].0[c]);
                let b =
                    nalgebra::DVector::from_fn(rows.len(), |r, _| rows[r].1 - rows[r].0.dot(&t0));
                let x = a.clone().pseudo_inverse(1e-9).unwrap() * b;
                t0 + Vector3::new(x[0], x[1], x[2])
            };
            let start = Pose::from_parts(t.into(), rotation);
            let Some(w) = robust_witness(scene, &cf, &constraints, &start) else {
                continue;
            };
            if (w.translation.vector - t0).norm() > reach {
                continue;
            }
            found.push(w);
            if found.len() >= options.witnesses {
                break;
            }
        }
        if !found.is_empty() {
            nodes.insert(cf, found);
        }
    }

    finish(scene, seed, nodes, &mut rng, length, options, total)
}

/// The arcs between the CFs of `nodes` and the seed's relaxation closure (shared by
/// [`enumerate`] and [`enumerate_lattice`]): `A — B` for `B` a relaxation of `A` with a
/// relaxing motion from one of `A`'s witnesses, then the CFs reached from the seed's CF by
/// chains of such motions.
fn finish(
    scene: &ContactScene,
    seed: &Pose,
    mut nodes: BTreeMap<ContactFormation, Vec<Pose>>,
    rng: &mut ChaCha8Rng,
    length: f64,
    options: &Enumeration,
    total: usize,
) -> Enumerated {
    let (moving, fixed) = (scene.moving(), scene.fixed());
    // Arcs: A → B for B a relaxation of A, with evidence from one of A's witnesses.
    let mut arcs = BTreeSet::new();
    let mut down: BTreeSet<(ContactFormation, ContactFormation)> = BTreeSet::new();
    let cfs: Vec<ContactFormation> = nodes.keys().cloned().collect();
    for a in &cfs {
        let relaxed: Vec<Vec<Option<PrincipalContact>>> = a
            .iter()
            .map(|pc| {
                let mut r = relaxations(pc, moving, fixed);
                r.push(Some(*pc));
                r
            })
            .collect();
        for b in &cfs {
            if b == a || arcs.contains(&ordered(a, b)) || !is_relaxation(b, &relaxed) {
                continue;
            }
            let Ok(cb) = Constraints::new(b, moving, fixed) else {
                continue;
            };
            'witnesses: for w in &nodes[a] {
                for _ in 0..options.arc_directions {
                    if motion(scene, a, b, &cb, w, rng, length) {
                        arcs.insert(ordered(a, b));
                        down.insert((a.clone(), b.clone()));
                        break 'witnesses;
                    }
                }
            }
        }
    }

    // The relaxation closure of the seed's CF: the CFs reached from it by relaxing motions.
    let start = ContactOracle::classify(scene, seed).expect("the seed is a CF");
    let mut keep = BTreeSet::from([start.clone()]);
    let mut queue = VecDeque::from([start]);
    while let Some(c) = queue.pop_front() {
        for (_, child) in down
            .range((c.clone(), ContactFormation::free())..)
            .take_while(|(p, _)| p == &c)
        {
            if keep.insert(child.clone()) {
                queue.push_back(child.clone());
            }
        }
    }
    nodes.retain(|c, _| keep.contains(c));
    arcs.retain(|(x, y)| keep.contains(x) && keep.contains(y));
    Enumerated {
        nodes,
        arcs,
        candidates: total,
    }
}

/// The seed CF's *lattice* graph: the enumeration of [`enumerate`] over the PC sets that the
/// relaxation closure of the seed's CF can contain, for scenes whose region is too rich for
/// the exhaustive assignment of every moving feature to every local face (the peg in its hole:
/// eight local faces and convex rim edges).
///
/// **Soundness of the restriction.** An arc of the closure goes from a CF `A` to a relaxation
/// `B`: each PC of `A` is kept, replaced by one of its lattice relaxations or removed (the
/// relation [`enumerate`] uses for its arcs too). Along a chain from the seed's CF, each PC of
/// a CF reached is therefore a lattice descendant (itself, or a relaxation of a relaxation …)
/// of one seed PC, and distinct PCs come from distinct seed PCs. So every CF of the closure is
/// one of the PC sets decided here: for each seed PC, one of its descendants or nothing. The
/// node set and arc set of the closure are then decided exactly as in [`enumerate`] (robust
/// witnesses from seeded restarts, relaxing motions with evidence).
///
/// **Witnesses.** The object must be convex. Each chosen PC `(m, f)` touches with a contact
/// normal `w` in the normal cone of the fixed feature `f` (a face's normal, a positive
/// combination of a convex edge's two face normals or of a vertex's face normals) and `−w` in
/// that of `m`: the orientation maps a random direction of `m`'s cone onto `−w` (Kabsch over
/// the chosen PCs), the translation puts the object's support point in `−w` on the plane of
/// normal `w` through `f` (least squares about the seed's translation, plus a random offset in
/// the directions those rows leave free), then Newton projection onto the CF and the robust
/// check, as in [`enumerate`]. As many restarts again are local: the seed pose turned by a
/// small rotation and moved a little, then projected (a tight fit's CFs need tilts far smaller
/// than a random cone direction gives).
pub(super) fn enumerate_lattice(
    scene: &ContactScene,
    seed: &Pose,
    options: &Enumeration,
) -> Enumerated {
    let (moving, fixed) = (scene.moving(), scene.fixed());
    assert!(moving.is_convex(), "the enumerator needs a convex object");
    let length = ContactOracle::length(scene);
    let reach = options.reach * length;
    let start = ContactOracle::classify(scene, seed).expect("the seed is a CF");
    // Each seed PC's lattice descendants (itself included).
    let descendants: Vec<Vec<PrincipalContact>> = start
        .iter()
        .map(|pc| {
            let mut all = BTreeSet::from([*pc]);
            let mut queue = VecDeque::from([*pc]);
            while let Some(p) = queue.pop_front() {
                for q in relaxations(&p, moving, fixed).into_iter().flatten() {
                    if all.insert(q) {
                        queue.push_back(q);
                    }
                }
            }
            all.into_iter().collect()
        })
        .collect();
    let mut nodes: BTreeMap<ContactFormation, Vec<Pose>> = BTreeMap::new();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let total: usize = descendants.iter().map(|d| d.len() + 1).product();
    let t0 = seed.translation.vector;
    for code in 0..total {
        let mut c = code;
        let mut pcs: Vec<PrincipalContact> = Vec::new();
        for d in &descendants {
            let k = c % (d.len() + 1);
            c /= d.len() + 1;
            if k > 0 {
                pcs.push(d[k - 1]);
            }
        }
        let distinct: BTreeSet<PrincipalContact> = pcs.iter().copied().collect();
        if distinct.len() < pcs.len() {
            continue;
        }
        let cf = ContactFormation::new(pcs.clone());
        let Ok(constraints) = Constraints::new(&cf, moving, fixed) else {
            continue;
        };
        let mut found: Vec<Pose> = Vec::new();
        for restart in 0..2 * options.restarts {
            // Every other restart is local: the seed pose turned by a small random rotation
            // (log-uniform from 1e-4 to 0.1 rad) and moved by a small random translation (up to
            // 0.1 L), then projected. In a tight fit (the peg in its 1 mm-clearance hole) the
            // CFs near the seed need tilts far smaller than the global construction's.
            if restart % 2 == 1 {
                let angle = 10f64.powf(rng.random_range(-4.0..-1.0));
                let rotation =
                    UnitQuaternion::from_scaled_axis(random_unit(&mut rng) * angle) * seed.rotation;
                let shift = random_unit(&mut rng) * rng.random_range(0.0..0.1) * length;
                let start = Pose::from_parts((t0 + shift).into(), rotation);
                if let Some(w) = robust_witness(scene, &cf, &constraints, &start)
                    && (w.translation.vector - t0).norm() <= reach
                {
                    found.push(w);
                    if found.len() >= options.witnesses {
                        break;
                    }
                }
                continue;
            }
            // Contact normals (fixed side, outward) and the moving cones' directions.
            let mut pairs = Vec::new();
            let mut normals = Vec::new();
            for pc in &pcs {
                let mut w = Vector3::zeros();
                for g in cone(fixed, pc.fixed()) {
                    w += g * rng.random_range(0.05..1.0);
                }
                let mut u = Vector3::zeros();
                for g in cone(moving, pc.moving()) {
                    u += g * rng.random_range(0.05..1.0);
                }
                let (Some(w), Some(u)) = (w.try_normalize(1e-12), u.try_normalize(1e-12)) else {
                    continue;
                };
                pairs.push((u, -w));
                normals.push((w, pc.fixed()));
            }
            let rotation = match pairs.len() {
                0 => UnitQuaternion::from_scaled_axis(
                    random_unit(&mut rng) * rng.random_range(0.0..3.1),
                ),
                1 => {
                    let (u, w) = pairs[0];
                    let align = UnitQuaternion::rotation_between(&u, &w).unwrap_or_else(|| {
                        UnitQuaternion::from_scaled_axis(
                            random_unit(&mut rng) * std::f64::consts::PI,
                        )
                    });
                    UnitQuaternion::from_scaled_axis(w * rng.random_range(-3.1..3.1)) * align
                }
                _ => kabsch(&pairs),
            };
            // Translation rows: the support point in −w on the plane through the fixed feature.
            let rows: Vec<(Vector3<f64>, f64)> = normals
                .iter()
                .map(|(w, f)| {
                    let on = vertices_of(fixed, *f)
                        .iter()
                        .map(|&v| w.dot(&fixed.position(v).coords))
                        .fold(f64::NEG_INFINITY, f64::max);
                    let low = (0..moving.vertices().len())
                        .map(|v| w.dot(&(rotation * moving.position(v).coords)))
                        .fold(f64::INFINITY, f64::min);
                    (*w, on - low)
                })
                .collect();
            let free = random_unit(&mut rng) * rng.random_range(0.0..0.5) * reach;
            let t = if rows.is_empty() {
                t0 + free
            } else {
                let a = DMatrix::from_fn(rows.len(), 3, |r, c| rows[r].0[c]);
                let pinv = a.clone().pseudo_inverse(1e-9).unwrap();
                let b = nalgebra::DVector::from_fn(rows.len(), |r, _| {
                    rows[r].1 - rows[r].0.dot(&(t0 + free))
                });
                let x = pinv * b;
                t0 + free + Vector3::new(x[0], x[1], x[2])
            };
            let start = Pose::from_parts(t.into(), rotation);
            let Some(w) = robust_witness(scene, &cf, &constraints, &start) else {
                continue;
            };
            if (w.translation.vector - t0).norm() > reach {
                continue;
            }
            found.push(w);
            if found.len() >= options.witnesses {
                break;
            }
        }
        if !found.is_empty() {
            nodes.insert(cf, found);
        }
    }
    finish(scene, seed, nodes, &mut rng, length, options, total)
}

/// The pair in order.
pub(super) fn ordered(
    a: &ContactFormation,
    b: &ContactFormation,
) -> (ContactFormation, ContactFormation) {
    if a < b {
        (a.clone(), b.clone())
    } else {
        (b.clone(), a.clone())
    }
}

/// Whether `b` is obtained from the PCs of `relaxed`'s CF by choosing, for each PC, one of its
/// options (itself, a lattice relaxation, or removal).
fn is_relaxation(b: &ContactFormation, relaxed: &[Vec<Option<PrincipalContact>>]) -> bool {
    fn rec(
        i: usize,
        relaxed: &[Vec<Option<PrincipalContact>>],
        left: &mut BTreeSet<PrincipalContact>,
    ) -> bool {
        if i == relaxed.len() {
            return left.is_empty();
        }
        for o in &relaxed[i] {
            match o {
                None => {
                    if rec(i + 1, relaxed, left) {
                        return true;
                    }
                }
                Some(p) => {
                    if left.remove(p) {
                        let ok = rec(i + 1, relaxed, left);
                        left.insert(*p);
                        if ok {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
    let mut left: BTreeSet<PrincipalContact> = b.iter().copied().collect();
    rec(0, relaxed, &mut left)
}

/// One random motion from `w` (a robust pose of `a`) along `b`'s tangent space: true when all
/// its poses are `a`'s or `b`'s and it ends at a robust pose of `b`.
fn motion(
    scene: &ContactScene,
    a: &ContactFormation,
    b: &ContactFormation,
    cb: &Constraints,
    w: &Pose,
    rng: &mut ChaCha8Rng,
    length: f64,
) -> bool {
    let d: Vector6 = if cb.is_empty() {
        let v = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        v.normalize()
    } else {
        let Ok(j) = cb.jacobian(w) else { return false };
        let (v, s) = scaled_gram_svd(&j, length);
        let cut = 1e-6 * s[0].max(f64::MIN_POSITIVE);
        let mut d = Vector6::zeros();
        for c in 0..6 {
            if s[c] <= cut {
                d += v.column(c) * rng.random_range(-1.0..1.0);
            }
        }
        if d.norm() < 1e-9 {
            return false;
        }
        d.normalize()
    };
    let d = Vector6::new(
        d[0],
        d[1],
        d[2],
        d[3] / length,
        d[4] / length,
        d[5] / length,
    );
    let step = [0.004, 0.02, 0.08][rng.random_range(0..3)] * length;
    let n = 4;
    for k in 1..=n {
        let x = perturb(w, &(d * (step * k as f64 / n as f64)));
        let x = if cb.is_empty() {
            x
        } else {
            match project(cb, &x, &ProjectionOptions::default()) {
                Ok(p) => p.pose,
                Err(_) => return false,
            }
        };
        if k == n {
            return robust_witness(scene, b, cb, &x).is_some();
        }
        match ContactOracle::classify(scene, &x) {
            Some(c) if &c == a || &c == b => {}
            _ => return false,
        }
    }
    false
}
