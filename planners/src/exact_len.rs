//! Serde helpers that insist on exact vector lengths.
//!
//! serde's fixed-size arrays (and nalgebra's vectors) take the first elements of a longer
//! TOML/JSON array and silently drop the rest; a scenario with `center = [1, 2, 3]` would then
//! be accepted with a wrong meaning. These read the whole array and reject any other length.

use crate::geometry::Vec3;
use serde::de::{Deserializer, Error};
use serde::Deserialize;

fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    v.as_slice().try_into().map_err(|_| D::Error::custom(format!("invalid length {}, expected an array of length {N}", v.len())))
}

/// A 3-vector from an array of exactly 3 numbers.
pub fn vec3<'de, D: Deserializer<'de>>(d: D) -> Result<Vec3, D::Error> {
    exact::<D, 3>(d).map(Vec3::from)
}

/// An optional 3-vector.
pub fn opt_vec3<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec3>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?
        .map(|v| {
            <[f64; 3]>::try_from(v.as_slice())
                .map(Vec3::from)
                .map_err(|_| D::Error::custom(format!("invalid length {}, expected an array of length 3", v.len())))
        })
        .transpose()
}

/// An (x, y) pair from an array of exactly 2 numbers.
pub fn xy<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact::<D, 2>(d)
}

/// A list of 3-vectors, each of exactly 3 numbers.
pub fn vec3_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec3>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    v.iter()
        .enumerate()
        .map(|(k, x)| {
            <[f64; 3]>::try_from(x.as_slice())
                .map(Vec3::from)
                .map_err(|_| D::Error::custom(format!("element {k}: invalid length {}, expected an array of length 3", x.len())))
        })
        .collect()
}
