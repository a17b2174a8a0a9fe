//! `#[serde(with = "quaternion_json")]` for a quaternion held as `[qx, qy, qz, qw]`: written as
//! the ROS geometry_msgs object `{"x":…,"y":…,"z":…,"w":…}`, read from that object or from the
//! earlier array form `[qx, qy, qz, qw]`.

use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserializer, Serializer};

const EXPECTED: &str = "a quaternion {x, y, z, w} (or the array [qx, qy, qz, qw])";

/// Writes `[qx, qy, qz, qw]` as `{"x":qx,"y":qy,"z":qz,"w":qw}`.
pub fn serialize<S: Serializer>(q: &[f64; 4], s: S) -> Result<S::Ok, S::Error> {
    let mut o = s.serialize_struct("Quaternion", 4)?;
    o.serialize_field("x", &q[0])?;
    o.serialize_field("y", &q[1])?;
    o.serialize_field("z", &q[2])?;
    o.serialize_field("w", &q[3])?;
    o.end()
}

/// Reads `{x, y, z, w}` (each exactly once, no other key) or `[qx, qy, qz, qw]`.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 4], D::Error> {
    d.deserialize_any(QuaternionVisitor)
}

struct QuaternionVisitor;

impl<'de> Visitor<'de> for QuaternionVisitor {
    type Value = [f64; 4];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(EXPECTED)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut q = [0.0; 4];
        for (i, c) in q.iter_mut().enumerate() {
            *c = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(i, &EXPECTED))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(5, &EXPECTED));
        }
        Ok(q)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut q = [None; 4];
        while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
            let i = match key.as_ref() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                "w" => 3,
                other => {
                    return Err(de::Error::custom(format_args!(
                        "unknown quaternion component `{other}`: expected {EXPECTED}"
                    )));
                }
            };
            if q[i].replace(map.next_value::<f64>()?).is_some() {
                return Err(de::Error::custom(format_args!(
                    "quaternion component `{key}` given twice: expected {EXPECTED}"
                )));
            }
        }
        match q {
            [Some(x), Some(y), Some(z), Some(w)] => Ok([x, y, z, w]),
            _ => Err(de::Error::custom(format_args!(
                "a quaternion component is missing: expected {EXPECTED}"
            ))),
        }
    }
}
