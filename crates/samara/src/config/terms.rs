//! The switches of the optional terms of MODEL §11, declared once: their
//! key, the values that turn them on and off, and what they are called in
//! variants and tables. The `samara-plus` preset, `samara study physics`,
//! the variants of `samara validate` and the physics study's table all
//! read this list, so a new term is added to them here, and so does the
//! check of its coefficients, which must not be negative. (Its physics is
//! its own file in `model/terms/`, listed in `ADDED` there; its keys are
//! fields of `[aero]` in `sections.rs`.)

use super::AeroConfig;

/// One switchable term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Its coefficients under `[aero]`, each with its key: none may be
    /// negative ([`AeroConfig::validate`] checks every switch's).
    pub coefficients: &'static [Coefficient],
}

/// A term's coefficient: its key, and how to read it from `[aero]`.
pub type Coefficient = (&'static str, fn(&AeroConfig) -> f64);

impl TermSwitch {
    /// The `--set` override that turns it on (`aero.nut_drag=true`).
    pub fn set_on(&self) -> String {
        format!("{}={}", self.key, self.on)
    }

    /// Its key with the value that turns it on, in words: `aero.nut_drag`
    /// for a switch, `aero.inflow = momentum` for a choice.
    pub fn described(&self) -> String {
        if self.on == "true" {
            self.key.to_string()
        } else {
            format!("{} = {}", self.key, self.on.trim_matches('"'))
        }
    }
}

/// The terms the `samara-plus` preset turns on, in the order every list of
/// them is shown. Tip loss (`aero.tip_loss`) refines the inflow and is not
/// a switch of its own here.
pub const TERM_SWITCHES: [TermSwitch; 4] = [
    TermSwitch {
        key: "aero.nut_drag",
        on: "true",
        off: "false",
        name: "nut drag",
        column: ("nut", 4),
        coefficients: &[("aero.nut_cd", |a| a.nut_cd)],
    },
    TermSwitch {
        key: "aero.rod_drag",
        on: "true",
        off: "false",
        name: "rod drag",
        column: ("rod", 4),
        coefficients: &[("aero.rod_cd", |a| a.rod_cd)],
    },
    TermSwitch {
        key: "aero.spanwise_friction",
        on: "true",
        off: "false",
        name: "spanwise friction",
        column: ("fric", 4),
        coefficients: &[("aero.spanwise_cf", |a| a.spanwise_cf)],
    },
    TermSwitch {
        key: "aero.inflow",
        on: "\"momentum\"",
        off: "\"none\"",
        name: "inflow",
        column: ("inflow", 9),
        coefficients: &[],
    },
];
