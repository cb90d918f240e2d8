//! Key paths and `KEY=VALUE` overrides: parsing a value as TOML, setting
//! a dotted key in a table, merging tables, and error messages that name
//! the full key path.

use crate::error::{Error, Result};

/// Keys whose values are integers in the schema.
pub fn is_integer_key(key: &str) -> bool {
    matches!(
        key,
        "aero.strips"
            | "integrator.output_every"
            | "integrator.max_steps"
            | "output.max_bytes"
            | "analysis.average_revolutions"
            | "analysis.judge_revolutions"
            | "wind.seed"
            | "rotor.wings"
    )
}

/// Refuses a key given twice among the keys of one command's axes
/// (`--grid`, `--list`, `--vary`, `--bounds`, `--param`, `--free`): each key is one
/// dimension, and a second value for it would overwrite the first.
pub fn check_distinct<S: AsRef<str>>(flag: &str, keys: &[S], what: &str) -> Result<()> {
    for (i, k) in keys.iter().enumerate() {
        let k = k.as_ref();
        if keys[..i].iter().any(|a| a.as_ref() == k) {
            return Err(Error::Request(format!(
                "{flag} {k}: given twice; each key is one {what}"
            )));
        }
    }
    Ok(())
}

/// Recursively overlays `over` onto `base`: tables merge, other values replace.
pub fn merge_tables(base: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// Splits `key.path=value` and parses the value.
pub fn parse_assignment(s: &str) -> Result<(String, toml::Value)> {
    let (key, raw) = s
        .split_once('=')
        .ok_or_else(|| Error::Config(format!("--set {s}: expected key.path=value")))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(Error::Config(format!("--set {s}: empty key path")));
    }
    Ok((key.to_string(), parse_value(raw.trim())))
}

/// Reads a TOML value; a bare word becomes a string.
pub fn parse_value(raw: &str) -> toml::Value {
    let doc = format!("v = {raw}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) if t.len() == 1 => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        _ => toml::Value::String(raw.to_string()),
    }
}

/// Sets a dotted key path in a table, creating intermediate tables.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = table;
    for (i, part) in parts.iter().enumerate() {
        if i + 1 == parts.len() {
            cur.insert((*part).to_string(), value);
            return Ok(());
        }
        let entry = cur
            .entry((*part).to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = match entry {
            toml::Value::Table(t) => t,
            _ => {
                return Err(Error::Config(format!(
                    "{key}: `{}` is a value, not a section",
                    parts[..=i].join(".")
                )))
            }
        };
    }
    Ok(())
}

/// Turns a serde message into one that leads with the key path.
pub(crate) fn describe_de_error(path: &str, msg: &str) -> String {
    // The TOML layer appends its own location on a new line; the path says it.
    let msg = msg.split('\n').next().unwrap_or(msg).trim();
    let path = &crate::error::abbreviate(path);
    // A key of `[aero]` declared by a term: serde's path stops at `aero`.
    if let Some((key, rest)) = msg
        .split_once(super::terms::KEY_MARK)
        .and_then(|(_, r)| r.split_once("`: "))
    {
        return format!("{path}.{key}: {rest}");
    }
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        let field = &crate::error::abbreviate(rest.split('`').next().unwrap_or(""));
        let full = if path.is_empty() || path == "." {
            field.to_string()
        } else if path.ends_with(field) {
            path.to_string()
        } else {
            format!("{path}.{field}")
        };
        let expected = rest
            .split_once("expected ")
            .map(|(_, e)| format!(" (expected {})", e.trim()))
            .unwrap_or_default();
        return format!("{full}: unknown key{expected}");
    }
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let variant = rest.split('`').next().unwrap_or("");
        let expected = rest
            .split_once("expected ")
            .map(|(_, e)| format!(" (expected {e})"))
            .unwrap_or_default();
        return format!("{path} = \"{variant}\": unknown value{expected}");
    }
    if path.is_empty() || path == "." {
        msg.to_string()
    } else {
        format!("{path}: {msg}")
    }
}
