//! NaN in report.json: serde_json writes a NaN as `null`; these read a `null` back as NaN.

use serde::{Deserialize, Deserializer};

/// NaN, as a serde default.
pub fn nan() -> f64 {
    f64::NAN
}

/// Deserialises a number written as `null` (a NaN in JSON) as NaN.
pub fn nan_f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Deserialises a list of numbers with `null`s (NaNs in JSON) as NaNs.
pub fn nan_vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}
