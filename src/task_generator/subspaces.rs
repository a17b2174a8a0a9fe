//! The wrench and twist controlled subspaces `W` and `T` (paper §4.3, eqs 25–30).
//!
//! Given the unit wrenches of a contact formation's elementary contacts, the SVD of
//! `W_CF = [w_unit_1 … w_unit_p]` (eq 26) splits the six directions into those the contacts can
//! push along (`W`, singular value above a threshold, eq 29) and those they leave free (`T`).
//!
//! The threshold must not depend on units or on the choice of reference point (§6.3.3): the
//! torque rows of `W_CF` are in N·m, the force rows in N, so a raw SVD mixes them. We therefore
//! run the SVD on the *normalised* matrix `W̃_CF = Lᵀ W_CF`, where `C = L Lᵀ` is the Cholesky
//! factor of the wrench norm (eq 9: for the indirect specification this scales torques by
//! `1/l_w`). In those coordinates `w̃ᵀw̃ = wᵀCw` is an energy and the singular values are
//! dimensionless multiples of `√c`, so a relative threshold means the same thing in metres and in
//! millimetres. The bases are mapped back with `W = L⁻ᵀ Ũ_W` and `T = L Ũ_T`; since
//! `w̃ · t̃ = (Lᵀw)·(L⁻¹t) = w · t`, the orthogonality of `Ũ`'s columns becomes exactly the
//! reciprocity `Wᵀ T = 0` of eq 30.

use nalgebra::Point3;
use serde::{Deserialize, Serialize, Serializer};

use crate::contact::ElementaryContact;
use crate::se3::{Frame, Matrix6, Vector6};

/// Default relative threshold on the normalised singular values (eq 29's ε): a direction is in
/// `W` when its singular value exceeds `ε · s_1`.
pub const DEFAULT_SINGULAR_VALUE_THRESHOLD: f64 = 1e-6;

/// Bases of the wrench space `W` and the reciprocal twist space `T` at one pose.
///
/// Column `j < dim_wrench` of `wrench_basis` is a wrench `[f; τ]`; column `j < 6 − dim_wrench`
/// of `twist_basis` is a twist `[v; ω]`; the remaining columns are zero. Both are expressed in
/// `frame` and reduced to `ref_point`. The bases are not orthonormal in raw coordinates (they
/// are in the normalised ones); everything downstream uses weighted pseudo-inverses, which do
/// not depend on the choice of basis (§6.3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subspaces {
    /// `W`: wrench-controlled directions in its first `dim_wrench` columns.
    pub wrench_basis: Matrix6,
    /// `T`: twist-controlled directions in its first `6 − dim_wrench` columns.
    pub twist_basis: Matrix6,
    /// `h = dim(W)`, the contact strength (eq 24); `dim(T) = 6 − h`.
    pub dim_wrench: usize,
    /// The frame both bases are expressed in (the task frame).
    pub frame: Frame,
    /// The reference point both bases are reduced to, in `frame` coordinates.
    pub ref_point: Point3<f64>,
}

impl Subspaces {
    /// Free space: `W = {0}`, `T` = all twists.
    pub fn free(frame: Frame, ref_point: Point3<f64>) -> Self {
        Self {
            wrench_basis: Matrix6::zeros(),
            twist_basis: Matrix6::identity(),
            dim_wrench: 0,
            frame,
            ref_point,
        }
    }

    /// `dim(T) = 6 − dim(W)`.
    pub fn dim_twist(&self) -> usize {
        6 - self.dim_wrench
    }

    /// The subspaces spanned by the unit wrenches of `contacts` (eqs 25–29), reduced to
    /// `ref_point` in the environment frame. Allocation-free.
    ///
    /// `compliance_cholesky` is `L` with `C = L Lᵀ` for the wrench norm `C` expressed at the same
    /// frame and point; `threshold` is the relative ε of eq 29.
    pub fn from_contacts(
        contacts: &[ElementaryContact],
        ref_point: Point3<f64>,
        compliance_cholesky: &Matrix6,
        threshold: f64,
    ) -> Self {
        Self::from_unit_wrenches(
            contacts
                .iter()
                .map(|ec| ec.unit_wrench(ref_point).to_vector()),
            ref_point,
            compliance_cholesky,
            threshold,
        )
    }

    /// The subspaces spanned by the wrenches `unit_wrenches` (`[f; τ]`, environment frame,
    /// reduced to `ref_point`): [`from_contacts`](Self::from_contacts) for wrenches that are not
    /// all an elementary contact's, e.g. a CF's unit wrenches and one pure force through the
    /// reference point (the approach of a new contact, see
    /// [`super::generator::GeneratorConfig::force_closed_approach`]). No wrench: free space.
    /// Allocation-free.
    pub fn from_unit_wrenches(
        unit_wrenches: impl Iterator<Item = Vector6>,
        ref_point: Point3<f64>,
        compliance_cholesky: &Matrix6,
        threshold: f64,
    ) -> Self {
        let frame = Frame::Environment;
        // The SVD of W̃_CF = Lᵀ W_CF (eq 26) through its Gram matrix W̃ W̃ᵀ = Σ w̃_k w̃_kᵀ:
        // see `crate::linalg` for why not nalgebra's SVD.
        let lt = compliance_cholesky.transpose();
        let mut gram = Matrix6::zeros();
        let mut any = false;
        for w in unit_wrenches {
            let w = lt * w;
            gram += w * w.transpose();
            any = true;
        }
        if !any {
            return Self::free(frame, ref_point);
        }
        let (u, s) = crate::linalg::left_singular_vectors(&gram);
        let dim_wrench = s.iter().filter(|&&si| si > threshold * s[0]).count(); // eq 29

        let l = compliance_cholesky;
        let l_inv_t = l
            .try_inverse()
            .expect("a Cholesky factor of an SPD matrix is invertible")
            .transpose();
        let mut wrench_basis = Matrix6::zeros();
        let mut twist_basis = Matrix6::zeros();
        for j in 0..6 {
            let uj: Vector6 = u.column(j).into_owned();
            if j < dim_wrench {
                wrench_basis.set_column(j, &(l_inv_t * uj));
            } else {
                twist_basis.set_column(j - dim_wrench, &(l * uj));
            }
        }
        Self {
            wrench_basis,
            twist_basis,
            dim_wrench,
            frame,
            ref_point,
        }
    }

    /// The `dim(W)` wrench basis vectors.
    pub fn wrench_directions(&self) -> impl Iterator<Item = Vector6> + '_ {
        (0..self.dim_wrench).map(|j| self.wrench_basis.column(j).into_owned())
    }

    /// The `dim(T)` twist basis vectors.
    pub fn twist_directions(&self) -> impl Iterator<Item = Vector6> + '_ {
        (0..self.dim_twist()).map(|j| self.twist_basis.column(j).into_owned())
    }
}

/// JSON form: `{"dim_wrench": h, "frame": …, "ref_point": […], "wrench_basis": [[f;τ]…h],
/// "twist_basis": [[v;ω]…6−h]}`.
impl Serialize for Subspaces {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Repr {
            dim_wrench: usize,
            dim_twist: usize,
            frame: Frame,
            ref_point: [f64; 3],
            wrench_basis: Vec<[f64; 6]>,
            twist_basis: Vec<[f64; 6]>,
        }
        let col = |v: Vector6| [v[0], v[1], v[2], v[3], v[4], v[5]];
        Repr {
            dim_wrench: self.dim_wrench,
            dim_twist: self.dim_twist(),
            frame: self.frame,
            ref_point: [self.ref_point.x, self.ref_point.y, self.ref_point.z],
            wrench_basis: self.wrench_directions().map(col).collect(),
            twist_basis: self.twist_directions().map(col).collect(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Subspaces {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        struct Repr {
            dim_wrench: usize,
            frame: Frame,
            ref_point: [f64; 3],
            wrench_basis: Vec<[f64; 6]>,
            twist_basis: Vec<[f64; 6]>,
        }
        let r = Repr::deserialize(d)?;
        if r.dim_wrench > 6
            || r.wrench_basis.len() != r.dim_wrench
            || r.twist_basis.len() != 6 - r.dim_wrench
        {
            return Err(serde::de::Error::custom(format!(
                "subspaces: dim_wrench = {} needs {} wrench and {} twist basis vectors, got {} and {}",
                r.dim_wrench,
                r.dim_wrench,
                6usize.saturating_sub(r.dim_wrench),
                r.wrench_basis.len(),
                r.twist_basis.len()
            )));
        }
        let mut wrench_basis = Matrix6::zeros();
        for (j, c) in r.wrench_basis.iter().enumerate() {
            wrench_basis.set_column(j, &Vector6::from_row_slice(c));
        }
        let mut twist_basis = Matrix6::zeros();
        for (j, c) in r.twist_basis.iter().enumerate() {
            twist_basis.set_column(j, &Vector6::from_row_slice(c));
        }
        Ok(Self {
            wrench_basis,
            twist_basis,
            dim_wrench: r.dim_wrench,
            frame: r.frame,
            ref_point: Point3::from(r.ref_point),
        })
    }
}
