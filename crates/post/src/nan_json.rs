//! NaN in report.json: serde_json writes a NaN as `null`; these read a `null` back as NaN.
//! report.json's layout is [`crate::report_json`].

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

/// Deserialises two numbers (a window) with `null`s as NaNs.
pub fn nan_pair<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let [a, b] = <[Option<f64>; 2]>::deserialize(d)?;
    Ok([a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)])
}

/// Deserialises an optional list of (x, y) pairs with `null`s as NaNs.
pub fn nan_pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<(f64, f64)>>, D::Error> {
    Ok(
        Option::<Vec<(Option<f64>, Option<f64>)>>::deserialize(d)?.map(|v| {
            v.into_iter()
                .map(|(a, b)| (a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)))
                .collect()
        }),
    )
}
