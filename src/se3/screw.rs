//! The arithmetic [`Twist`](super::Twist) and [`Wrench`](super::Wrench) share: both are screw
//! vectors — two 3-vectors (`[v; ω]`, `[f; τ]`) expressed in a [`Frame`](super::Frame) and
//! reduced to a reference point. Only the change of reference point differs between them (and
//! stays written out in each type's own file).

/// Declares a screw-vector type: the struct with its two 3-vector parts `$first` and `$second`
/// (in that order in the coordinates `$coords`), its `frame` and its `ref_point`, and the
/// operations that treat both parts alike: `new`, `zero`, `from_vector`, `to_vector`,
/// `expressed_in`, `scaled`, `try_add` and `is_finite`. The type must itself define
/// `reduced_to(&self, Point3<f64>) -> Self`.
macro_rules! screw_vector {
    (
        $(#[$meta:meta])*
        pub struct $ty:ident {
            $(#[$first_doc:meta])*
            $first:ident,
            $(#[$second_doc:meta])*
            $second:ident,
        }
        coordinates = $coords:literal;
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $ty {
            $(#[$first_doc])*
            pub $first: nalgebra::Vector3<f64>,
            $(#[$second_doc])*
            pub $second: nalgebra::Vector3<f64>,
            /// The frame both vectors and `ref_point` are expressed in.
            pub frame: $crate::se3::Frame,
            /// The reference point (m), in `frame` coordinates.
            pub ref_point: nalgebra::Point3<f64>,
        }

        impl $ty {
            /// A value from its parts.
            pub fn new(
                $first: nalgebra::Vector3<f64>,
                $second: nalgebra::Vector3<f64>,
                frame: $crate::se3::Frame,
                ref_point: nalgebra::Point3<f64>,
            ) -> Self {
                Self {
                    $first,
                    $second,
                    frame,
                    ref_point,
                }
            }

            /// The zero value in `frame` at `ref_point`.
            pub fn zero(frame: $crate::se3::Frame, ref_point: nalgebra::Point3<f64>) -> Self {
                Self::new(
                    nalgebra::Vector3::zeros(),
                    nalgebra::Vector3::zeros(),
                    frame,
                    ref_point,
                )
            }

            #[doc = concat!("A value from `", $coords, "` coordinates.")]
            pub fn from_vector(
                coords: &$crate::se3::Vector6,
                frame: $crate::se3::Frame,
                ref_point: nalgebra::Point3<f64>,
            ) -> Self {
                Self::new(
                    coords.fixed_rows::<3>(0).into_owned(),
                    coords.fixed_rows::<3>(3).into_owned(),
                    frame,
                    ref_point,
                )
            }

            #[doc = concat!("The `", $coords, "` coordinates (in `frame`, at `ref_point`).")]
            pub fn to_vector(&self) -> $crate::se3::Vector6 {
                $crate::se3::Vector6::new(
                    self.$first.x,
                    self.$first.y,
                    self.$first.z,
                    self.$second.x,
                    self.$second.y,
                    self.$second.z,
                )
            }

            /// The same screw expressed in `change.to` (vectors rotated, reference point mapped).
            pub fn expressed_in(
                &self,
                change: &$crate::se3::FrameChange,
            ) -> Result<Self, $crate::se3::FrameError> {
                $crate::se3::frame::same_frame(self.frame, change.from)?;
                Ok(Self {
                    $first: change.pose.rotation * self.$first,
                    $second: change.pose.rotation * self.$second,
                    frame: change.to,
                    ref_point: change.pose * self.ref_point,
                })
            }

            /// The value multiplied by `k` (both parts).
            pub fn scaled(&self, k: f64) -> Self {
                Self {
                    $first: self.$first * k,
                    $second: self.$second * k,
                    ..*self
                }
            }

            /// `self + other`, with `other` first reduced to `self`'s reference point.
            pub fn try_add(&self, other: &Self) -> Result<Self, $crate::se3::FrameError> {
                $crate::se3::frame::same_frame(self.frame, other.frame)?;
                let o = other.reduced_to(self.ref_point);
                Ok(Self {
                    $first: self.$first + o.$first,
                    $second: self.$second + o.$second,
                    ..*self
                })
            }

            /// True when all six coordinates and the reference point are finite.
            pub fn is_finite(&self) -> bool {
                self.$first
                    .iter()
                    .chain(self.$second.iter())
                    .all(|x| x.is_finite())
                    && self.ref_point.iter().all(|x| x.is_finite())
            }
        }
    };
}

pub(super) use screw_vector;
