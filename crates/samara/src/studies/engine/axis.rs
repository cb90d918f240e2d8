//! The axes of a sweep: a key and its values, listed or a run of integers
//! never listed, and how `sweep.json` records them.

use crate::config::parse_value;
use crate::error::{Error, Result};
use crate::table::cell;
use serde::Serialize;

/// One axis of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Configuration key path, e.g. `geometry.rod.dx`.
    pub key: String,
    /// Values, as TOML values (numbers, or strings such as method names).
    pub values: Values,
}

/// The values of an axis: listed, or a run of consecutive integers that is
/// never enumerated (a million flights' `wind.seed` costs nothing before
/// the first flight, and `sweep.json` records two numbers for it).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Every value.
    List(Vec<toml::Value>),
    /// `start, start + 1, …, start + count − 1`.
    Integers {
        /// The first.
        start: i64,
        /// How many.
        count: usize,
    },
}

impl Values {
    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Values::List(v) => v.len(),
            Values::Integers { count, .. } => *count,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `i`, if there is one.
    pub fn get(&self, i: usize) -> Option<toml::Value> {
        match self {
            Values::List(v) => v.get(i).cloned(),
            Values::Integers { start, count } => (i < *count)
                .then(|| start.checked_add(i as i64).map(toml::Value::Integer))
                .flatten(),
        }
    }

    /// Every value, in order.
    pub fn iter(&self) -> impl Iterator<Item = toml::Value> + '_ {
        (0..self.len()).filter_map(|i| self.get(i))
    }

    /// The values that decide whether the axis's key takes its values (a
    /// run of integers is one type and range: its ends).
    pub(super) fn representatives(&self) -> Vec<toml::Value> {
        match self {
            Values::List(v) => v.clone(),
            Values::Integers { count: 0, .. } => Vec::new(),
            Values::Integers { count, .. } => {
                [0, count - 1].iter().filter_map(|&i| self.get(i)).collect()
            }
        }
    }

    /// The values as `sweep.json` records them (see [`Serialize`]).
    pub(super) fn from_json(v: &serde_json::Value) -> Values {
        match (
            v.get("start").and_then(|x| x.as_i64()),
            v.get("count").and_then(|x| x.as_u64()),
        ) {
            (Some(start), Some(count)) => Values::Integers {
                start,
                count: count as usize,
            },
            _ => Values::List(
                v.as_array()
                    .map(|vs| vs.iter().map(json_to_toml).collect())
                    .unwrap_or_default(),
            ),
        }
    }
}

impl Serialize for Values {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::{SerializeMap, SerializeSeq};
        match self {
            Values::List(v) => {
                let mut seq = s.serialize_seq(Some(v.len()))?;
                for x in v {
                    match x {
                        toml::Value::Float(f) => seq.serialize_element(f)?,
                        toml::Value::Integer(i) => seq.serialize_element(i)?,
                        other => seq.serialize_element(&cell(other))?,
                    }
                }
                seq.end()
            }
            Values::Integers { start, count } => {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("start", start)?;
                m.serialize_entry("count", count)?;
                m.end()
            }
        }
    }
}

impl Axis {
    /// `KEY=START:STOP:COUNT`: `COUNT` equally spaced values, ends included.
    pub fn grid(spec: &str) -> Result<Axis> {
        let bad = |why: &str| {
            Error::Request(format!(
                "--grid {spec}: {why} (expected KEY=START:STOP:COUNT)"
            ))
        };
        let (key, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(bad("need three fields after `=`"));
        }
        let start: f64 = parts[0].parse().map_err(|_| bad("START is not a number"))?;
        let stop: f64 = parts[1].parse().map_err(|_| bad("STOP is not a number"))?;
        let count: usize = parts[2]
            .parse()
            .map_err(|_| bad("COUNT is not a whole number"))?;
        if !start.is_finite() || !stop.is_finite() {
            return Err(bad("START and STOP must be finite"));
        }
        if count == 0 || count > 1_000_000 {
            return Err(bad("COUNT must be in 1..=1000000"));
        }
        if count == 1 && start != stop {
            return Err(bad("COUNT = 1 needs START = STOP"));
        }
        let values = (0..count)
            .map(|i| {
                let v = if count == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (count - 1) as f64
                };
                // Integer keys (strip counts) get integers.
                toml::Value::Float(clean(v))
            })
            .collect();
        Ok(Axis {
            key: key.to_string(),
            values: Values::List(values),
        })
    }

    /// `KEY=v1,v2,...`: the listed values (numbers or words).
    pub fn list(spec: &str) -> Result<Axis> {
        let bad =
            |why: &str| Error::Request(format!("--list {spec}: {why} (expected KEY=v1,v2,...)"));
        let (key, vals) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        let values: Vec<toml::Value> = vals
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(parse_value)
            .collect();
        if values.is_empty() {
            return Err(bad("no values"));
        }
        Ok(Axis {
            key: key.to_string(),
            values: Values::List(values),
        })
    }

    /// An axis of numbers.
    pub fn numbers(key: &str, values: impl IntoIterator<Item = f64>) -> Axis {
        Axis {
            key: key.to_string(),
            values: Values::List(
                values
                    .into_iter()
                    .map(|v| toml::Value::Float(clean(v)))
                    .collect(),
            ),
        }
    }

    /// The integers `start, start + 1, …` (`count` of them), never listed.
    pub fn integers(key: &str, start: i64, count: usize) -> Axis {
        Axis {
            key: key.to_string(),
            values: Values::Integers { start, count },
        }
    }

    /// An axis of words (e.g. integration methods).
    pub fn words(key: &str, values: &[&str]) -> Axis {
        Axis {
            key: key.to_string(),
            values: Values::List(
                values
                    .iter()
                    .map(|v| toml::Value::String((*v).to_string()))
                    .collect(),
            ),
        }
    }
}

/// Rounds away the last-digit noise of `start + step i` (so 0.015·7 prints
/// as 0.105) without moving a value by more than 1e-12 relative.
fn clean(v: f64) -> f64 {
    let r = (v * 1e12).round() / 1e12;
    if (r - v).abs() <= 1e-12 * v.abs().max(1e-300) {
        r
    } else {
        v
    }
}

/// A JSON value of `sweep.json`'s axes as the TOML value it was.
fn json_to_toml(v: &serde_json::Value) -> toml::Value {
    match v {
        serde_json::Value::Number(n) if n.is_i64() => toml::Value::Integer(n.as_i64().unwrap_or(0)),
        serde_json::Value::Number(n) => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::Bool(b) => toml::Value::Boolean(*b),
        serde_json::Value::String(s) => toml::Value::String(s.clone()),
        other => toml::Value::String(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_and_list_parse() {
        let a = Axis::grid("geometry.rod.dx=0:0.3:21").unwrap();
        assert_eq!(a.values.len(), 21);
        assert_eq!(a.values.get(7), Some(toml::Value::Float(0.105)));
        assert_eq!(a.values.get(20), Some(toml::Value::Float(0.3)));
        let l = Axis::list("integrator.method=ab4, rk4").unwrap();
        assert_eq!(l.values.get(1), Some(toml::Value::String("rk4".into())));
        for bad in ["x", "x=1:2", "x=a:2:3", "x=0:1:0", "=0:1:3", "x=0:1:2.5"] {
            let e = Axis::grid(bad).unwrap_err().to_string();
            assert!(e.starts_with("--grid"), "{e}");
        }
    }
}
