//! Numbers and words of the JSON files samara writes and reads back
//! (`validation.json`): JSON has no NaN, so serde_json writes a missing
//! number as `null`; these read a `null` where a number is due back as
//! NaN, so that a file is read into the types that wrote it. Use them as
//! `#[serde(deserialize_with = "crate::table::json::…")]` on the fields.

use serde::{Deserialize, Deserializer};
use std::borrow::Cow;

/// A word of a file: a constant when written, owned when read back.
pub type Text = Cow<'static, str>;

fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// A number (`null`: NaN).
pub fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Option::<f64>::deserialize(d).map(nan)
}

/// A list of numbers.
pub fn numbers<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Vec::<Option<f64>>::deserialize(d).map(|v| v.into_iter().map(nan).collect())
}

/// A pair of numbers.
pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    <(Option<f64>, Option<f64>)>::deserialize(d).map(|(a, b)| (nan(a), nan(b)))
}

fn fixed<E: serde::de::Error, const N: usize>(v: Vec<Option<f64>>) -> Result<[f64; N], E> {
    let n = v.len();
    let a: [Option<f64>; N] = v
        .try_into()
        .map_err(|_| E::invalid_length(n, &format!("{N} numbers").as_str()))?;
    Ok(a.map(nan))
}

/// A list of pairs of numbers.
pub fn pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(f64, f64)>, D::Error> {
    Vec::<(Option<f64>, Option<f64>)>::deserialize(d)
        .map(|v| v.into_iter().map(|(a, b)| (nan(a), nan(b))).collect())
}

/// A fixed number of numbers.
pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    fixed(Vec::<Option<f64>>::deserialize(d)?)
}

/// A fixed number of numbers, or none at all (`null`).
pub fn maybe_array<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    Option::<Vec<Option<f64>>>::deserialize(d)?
        .map(fixed)
        .transpose()
}

/// Named values with their uncertainties, `[name, value, error]` each.
pub fn named_pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, f64, f64)>, D::Error> {
    Vec::<(String, Option<f64>, Option<f64>)>::deserialize(d)
        .map(|v| v.into_iter().map(|(n, a, b)| (n, nan(a), nan(b))).collect())
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Serialize, Deserialize)]
    struct Row {
        #[serde(deserialize_with = "super::number")]
        x: f64,
        #[serde(deserialize_with = "super::numbers")]
        xs: Vec<f64>,
        #[serde(deserialize_with = "super::pair")]
        p: (f64, f64),
        #[serde(deserialize_with = "super::array")]
        a: [f64; 2],
        #[serde(deserialize_with = "super::maybe_array")]
        m: Option<[f64; 2]>,
        #[serde(deserialize_with = "super::named_pairs")]
        n: Vec<(String, f64, f64)>,
    }

    #[test]
    fn what_was_written_with_nan_reads_back_with_nan() {
        let nan = f64::NAN;
        let row = Row {
            x: nan,
            xs: vec![1.5, nan],
            p: (nan, 2.0),
            a: [3.0, nan],
            m: Some([nan, 4.0]),
            n: vec![("k".into(), 5.0, nan)],
        };
        let text = serde_json::to_string(&row).unwrap();
        assert_eq!(
            text,
            r#"{"x":null,"xs":[1.5,null],"p":[null,2.0],"a":[3.0,null],"m":[null,4.0],"n":[["k",5.0,null]]}"#
        );
        let back: Row = serde_json::from_str(&text).unwrap();
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        assert!(same(back.x, nan) && same(back.xs[0], 1.5) && same(back.xs[1], nan));
        assert!(same(back.p.0, nan) && same(back.p.1, 2.0));
        assert!(same(back.a[0], 3.0) && same(back.a[1], nan));
        let m = back.m.unwrap();
        assert!(same(m[0], nan) && same(m[1], 4.0));
        assert!(back.n[0].0 == "k" && same(back.n[0].1, 5.0) && same(back.n[0].2, nan));
        let none: Row =
            serde_json::from_str(r#"{"x":1,"xs":[],"p":[1,2],"a":[1,2],"m":null,"n":[]}"#).unwrap();
        assert!(none.m.is_none() && none.x == 1.0);
        let short =
            serde_json::from_str::<Row>(r#"{"x":1,"xs":[],"p":[1,2],"a":[1],"m":null,"n":[]}"#);
        assert!(short.unwrap_err().to_string().contains("2 numbers"));
    }
}
