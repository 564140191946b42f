//! Serde support for `[T; N]` with a const-generic N (serde itself covers only N ≤ 32 literals).

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub(crate) fn serialize<S, T, const N: usize>(a: &[T; N], s: S) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    T: Serialize,
{
    s.collect_seq(a.iter())
}

pub(crate) fn deserialize<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    // Configuration-time only: a temporary Vec is fine here.
    let v = Vec::<T>::deserialize(d)?;
    let len = v.len();
    <[T; N]>::try_from(v)
        .map_err(|_| D::Error::invalid_length(len, &format!("an array of {N}").as_str()))
}
