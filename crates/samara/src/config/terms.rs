//! The switches of the optional terms of MODEL §11, and their values.
//!
//! A term declares its switch once, in its own file: a [`TermSwitch`] in
//! the registry [`TERMS`] (its key, the values that turn it on and off,
//! its coefficients with their defaults, what it is called in variants and
//! tables). Nothing here names a term: the `[aero]` section keeps every
//! declared switch and coefficient in [`TermValues`] (read, written and
//! refused by key), the one validation checks every coefficient, and the
//! `samara-plus` preset, `samara study physics`, the variants of `samara
//! validate` and the physics study's table read [`term_switches`]. The
//! physics of a term is in `model/terms/` (the additive ones register
//! themselves there too); the inflow, a choice that changes the wind the
//! wing sees, is declared below and keeps its typed field in `[aero]`.

use linkme::distributed_slice;
use serde::de::{Error as _, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::sync::OnceLock;

/// One switchable term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermSwitch {
    /// Its key (`aero.nut_drag`).
    pub key: &'static str,
    /// The TOML value that turns it on (`true`, `"momentum"`).
    pub on: &'static str,
    /// The TOML value that turns it off.
    pub off: &'static str,
    /// Its name in words (a variant of `samara validate`: `+nut drag`).
    pub name: &'static str,
    /// Its column in the physics study's table, and the column's width.
    pub column: (&'static str, usize),
    /// Its coefficients under `[aero]`, each with its key and default: none
    /// may be negative (the one validation checks every switch's).
    pub coefficients: &'static [Coefficient],
    /// Its place in every list of the terms (presets, variants, columns):
    /// the lists are sorted on it.
    pub shown: u8,
}

/// A term's coefficient under `[aero]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficient {
    /// Its key (`aero.nut_cd`).
    pub key: &'static str,
    /// Its default.
    pub default: f64,
}

/// Every declared term switch, filled by the files that declare them.
#[distributed_slice]
pub static TERMS: [TermSwitch];

/// The momentum inflow (MODEL §11.4): a choice (`aero.inflow`), typed in
/// `sections.rs` because the tip loss (`aero.tip_loss`) refines it.
#[distributed_slice(TERMS)]
static INFLOW: TermSwitch = TermSwitch {
    key: "aero.inflow",
    on: "\"momentum\"",
    off: "\"none\"",
    name: "inflow",
    column: ("inflow", 9),
    coefficients: &[],
    shown: 30,
};

/// The declared term switches, in the order every list of them is shown.
pub fn term_switches() -> &'static [&'static TermSwitch] {
    static SORTED: OnceLock<Vec<&'static TermSwitch>> = OnceLock::new();
    SORTED.get_or_init(|| {
        let mut v: Vec<&'static TermSwitch> = TERMS.iter().collect();
        v.sort_by_key(|t| (t.shown, t.key));
        v
    })
}

impl TermSwitch {
    /// The `--set` override that turns it on (`aero.nut_drag=true`).
    pub fn set_on(&self) -> String {
        format!("{}={}", self.key, self.on)
    }

    /// Its key with the value that turns it on, in words: `aero.nut_drag`
    /// for a switch, `aero.inflow = momentum` for a choice.
    pub fn described(&self) -> String {
        if self.is_flag() {
            self.key.to_string()
        } else {
            format!("{} = {}", self.key, self.on.trim_matches('"'))
        }
    }

    /// Whether it is turned on by `true` (and so kept in [`TermValues`])
    /// rather than being a choice with a typed field of its own.
    pub fn is_flag(&self) -> bool {
        self.on == "true" && self.off == "false"
    }
}

/// The value of one declared key.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Flag(bool),
    Number(f64),
}

/// The declared switches (those turned on by `true`) and coefficients of
/// the optional terms, as they stand in `[aero]`: every declared key with
/// its value, in the order of [`term_switches`] (each switch followed by
/// its coefficients). Keys are given whole (`aero.nut_drag`).
#[derive(Debug, Clone, PartialEq)]
pub struct TermValues {
    values: Vec<(&'static str, Value)>,
}

impl Default for TermValues {
    fn default() -> TermValues {
        let mut values = Vec::new();
        for t in term_switches() {
            if t.is_flag() {
                values.push((field(t.key), Value::Flag(false)));
            }
            for c in t.coefficients {
                values.push((field(c.key), Value::Number(c.default)));
            }
        }
        TermValues { values }
    }
}

/// The field name of a key of `[aero]` (`aero.nut_drag` → `nut_drag`).
fn field(key: &str) -> &str {
    key.strip_prefix("aero.").unwrap_or(key)
}

impl TermValues {
    fn get(&self, key: &str) -> Option<Value> {
        let f = field(key);
        self.values.iter().find(|(k, _)| *k == f).map(|(_, v)| *v)
    }

    fn slot(&mut self, key: &str) -> &mut Value {
        let f = field(key);
        match self.values.iter_mut().find(|(k, _)| *k == f) {
            Some((_, v)) => v,
            None => panic!("{key} is not a declared term key"),
        }
    }

    /// Whether the declared switch `key` is on (false for an undeclared
    /// key or a coefficient).
    pub fn is_on(&self, key: &str) -> bool {
        matches!(self.get(key), Some(Value::Flag(true)))
    }

    /// The declared coefficient `key`. Panics on an undeclared key: a term
    /// reads only the coefficients it declares.
    pub fn coefficient(&self, key: &str) -> f64 {
        match self.get(key) {
            Some(Value::Number(x)) => x,
            _ => panic!("{key} is not a declared term coefficient"),
        }
    }

    /// Turns the declared switch `key` on or off. Panics on an undeclared
    /// key (a configuration from a file or `--set` is refused by key
    /// instead).
    pub fn set_on(&mut self, key: &str, on: bool) {
        match self.slot(key) {
            Value::Flag(b) => *b = on,
            Value::Number(_) => panic!("{key} is a coefficient, not a switch"),
        }
    }

    /// Sets the declared coefficient `key`. Panics on an undeclared key.
    pub fn set_coefficient(&mut self, key: &str, x: f64) {
        match self.slot(key) {
            Value::Number(v) => *v = x,
            Value::Flag(_) => panic!("{key} is a switch, not a coefficient"),
        }
    }

    /// Every declared coefficient with its key (`aero.nut_cd`) and value.
    pub fn coefficients(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        term_switches()
            .iter()
            .flat_map(|t| t.coefficients)
            .map(|c| (c.key, self.coefficient(c.key)))
    }
}

impl Serialize for TermValues {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.values.len()))?;
        for (k, v) in &self.values {
            match v {
                Value::Flag(b) => m.serialize_entry(k, b)?,
                Value::Number(x) => m.serialize_entry(k, x)?,
            }
        }
        m.end()
    }
}

/// Marks a message about one declared key, so that the path of the key
/// can be put before it (`config/keys.rs`): serde's path stops at the
/// section for keys gathered this way.
pub(crate) const KEY_MARK: &str = "in key `";

impl<'de> Deserialize<'de> for TermValues {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<TermValues, D::Error> {
        struct Keys;
        impl<'de> Visitor<'de> for Keys {
            type Value = TermValues;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the keys of [aero]")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<TermValues, A::Error> {
                let mut t = TermValues::default();
                while let Some(k) = a.next_key::<String>()? {
                    let Some((_, slot)) = t.values.iter_mut().find(|(f, _)| *f == k) else {
                        return Err(A::Error::unknown_field(&k, aero_keys()));
                    };
                    let mark = |e: A::Error| A::Error::custom(format!("{KEY_MARK}{k}`: {e}"));
                    *slot = match slot {
                        Value::Flag(_) => Value::Flag(a.next_value().map_err(mark)?),
                        Value::Number(_) => Value::Number(a.next_value().map_err(mark)?),
                    };
                }
                Ok(t)
            }
        }
        d.deserialize_map(Keys)
    }
}

/// Every key `[aero]` knows, for the message that refuses another: the
/// keys of its default, written out (the table of a `table` polar, which
/// is not written when unset, added).
fn aero_keys() -> &'static [&'static str] {
    static KEYS: OnceLock<Vec<&'static str>> = OnceLock::new();
    KEYS.get_or_init(|| {
        let table = toml::Table::try_from(super::AeroConfig::default()).unwrap_or_default();
        let mut keys: Vec<&'static str> = table
            .keys()
            .map(|k| &*Box::leak(k.clone().into_boxed_str()))
            .collect();
        if !keys.contains(&"table") {
            keys.push("table");
        }
        keys
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_switches_are_listed_once_each_in_their_order() {
        // Every key, switch or coefficient, is declared once in all.
        let keys: Vec<&str> = term_switches()
            .iter()
            .flat_map(|t| std::iter::once(t.key).chain(t.coefficients.iter().map(|c| c.key)))
            .collect();
        let distinct: std::collections::BTreeSet<&str> = keys.iter().copied().collect();
        assert_eq!(keys.len(), distinct.len(), "{keys:?}");
        assert!(keys.iter().all(|k| k.starts_with("aero.")), "{keys:?}");
        assert_eq!(term_switches().last().map(|t| t.key), Some("aero.inflow"));
        let shown: Vec<u8> = term_switches().iter().map(|t| t.shown).collect();
        assert!(shown.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn every_declared_key_is_read_from_a_configuration() {
        // A key that another field of `[aero]` also had would never reach
        // the term: each is set through the file's path and read back.
        for t in term_switches().iter().filter(|t| t.is_flag()) {
            let c = crate::config::Config::default()
                .with_overrides(&[&t.set_on()])
                .unwrap();
            assert!(c.aero.terms.is_on(t.key), "{}", t.key);
            for k in t.coefficients {
                let x = k.default + 0.5;
                let c = crate::config::Config::default()
                    .with_overrides(&[&format!("{}={x:?}", k.key)])
                    .unwrap();
                assert_eq!(c.aero.terms.coefficient(k.key), x, "{}", k.key);
            }
        }
    }

    #[test]
    fn values_are_read_and_set_by_key() {
        let mut v = TermValues::default();
        let t = term_switches().iter().find(|t| t.is_flag()).unwrap();
        assert!(!v.is_on(t.key));
        v.set_on(t.key, true);
        assert!(v.is_on(t.key));
        for c in t.coefficients {
            assert_eq!(v.coefficient(c.key), c.default);
            v.set_coefficient(c.key, 2.5);
            assert_eq!(v.coefficient(c.key), 2.5);
        }
        assert!(!v.is_on("aero.no_such_term"));
    }
}
