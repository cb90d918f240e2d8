//! Configuration: plain serde structs with defaults, presets, and key-path
//! overrides.
//!
//! A configuration is resolved in three layers: the preset (`thesis` unless the
//! document or the caller names another), then the TOML document, then the
//! `key.path=value` overrides, each layer replacing only the keys it names.
//! Unknown keys and wrong types are errors naming the full key path.
//!
//! All lengths are in units of the maximum chord `c`, times in `sqrt(c/g)`,
//! masses in `rho_s c^3` and inertias in `rho_s c^5` (MODEL §1).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

mod sections;
pub use sections::*;
mod seed_sections;
pub use seed_sections::*;
mod keys;
pub use keys::*;
mod validate;
pub use validate::*;
mod terms;
pub use terms::*;
pub mod wind_defaults;

/// Largest configuration file samara reads [bytes].
pub const MAX_CONFIG_BYTES: u64 = 1_000_000;
/// Largest polar table samara reads [bytes].
pub const MAX_TABLE_BYTES: u64 = 10_000_000;

/// Reads a text file the user named, refusing anything that is not a
/// regular file (`/dev/zero`, a FIFO, a folder) or is larger than `max`
/// bytes, so an input can never make samara read without end.
pub fn read_input_file(path: &Path, max: u64) -> std::result::Result<String, String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file".into());
    }
    if meta.len() > max {
        return Err(format!(
            "{} bytes, more than the {max} bytes samara reads",
            meta.len()
        ));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max + 1).read_to_string(&mut text))
        .map_err(|e| e.to_string())?;
    if text.len() as u64 > max {
        return Err(format!("more than the {max} bytes samara reads"));
    }
    Ok(text)
}

/// Names of the built-in presets, in the order they are listed to users.
pub const PRESETS: &[&str] = &["thesis", "thesis-geometry", "samara-plus"];

/// The whole configuration of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Preset the configuration is built on (`"thesis"` or
    /// `"thesis-geometry"`). Default `"thesis"`.
    pub preset: String,
    /// Case name, used for output folder names (`out/run-<name>`). Default:
    /// the preset name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Seed geometry (`[geometry]`, `[geometry.rod]`).
    pub geometry: GeometryConfig,
    /// A measured seed (`[measured]`), which replaces `[geometry]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredConfig>,
    /// Mass-property overrides (`[mass]`).
    pub mass: MassConfig,
    /// The surrounding fluid (`[fluid]`).
    pub fluid: FluidConfig,
    /// Blade-element aerodynamics (`[aero]`).
    pub aero: AeroConfig,
    /// Several wings about the nut (`[rotor]`); one flat wing by default,
    /// and then not written out.
    #[serde(skip_serializing_if = "RotorConfig::is_single")]
    pub rotor: RotorConfig,
    /// Initial conditions (`[initial]`).
    pub initial: InitialConfig,
    /// Time integration (`[integrator]`).
    pub integrator: IntegratorConfig,
    /// Post-processing and outcome classification (`[analysis]`).
    pub analysis: AnalysisConfig,
    /// What a run writes (`[output]`).
    pub output: OutputConfig,
    /// The ambient air (`[wind]`).
    pub wind: WindConfig,
    /// Release height and attitude (`[release]`).
    pub release: ReleaseConfig,
    /// Optional dimensional scales for SI output (`[units]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<UnitsConfig>,
}

impl Default for Config {
    fn default() -> Self {
        Config::preset("thesis").expect("built-in preset")
    }
}

impl Config {
    /// The configuration of a built-in preset.
    pub fn preset(name: &str) -> Result<Config> {
        let mut cfg = Config {
            preset: name.to_string(),
            name: None,
            geometry: GeometryConfig::default(),
            measured: None,
            mass: MassConfig::default(),
            fluid: FluidConfig::default(),
            aero: AeroConfig::default(),
            rotor: RotorConfig::default(),
            initial: InitialConfig::default(),
            integrator: IntegratorConfig::default(),
            analysis: AnalysisConfig::default(),
            output: OutputConfig::default(),
            wind: WindConfig::default(),
            release: ReleaseConfig::default(),
            units: None,
        };
        match name {
            "thesis" => cfg.mass.inertia = InertiaSource::Principal,
            "thesis-geometry" => cfg.mass.inertia = InertiaSource::Geometry,
            // MODEL §11: the exact-inertia seed with the physics the thesis
            // leaves out, on the polar without jumps.
            "samara-plus" => {
                cfg.mass.inertia = InertiaSource::Geometry;
                // Every declared term switch on (config/terms.rs), set on
                // the exact-inertia preset (an override of this one would
                // build this preset again).
                let on: Vec<String> = term_switches().iter().map(|t| t.set_on()).collect();
                let on: Vec<&str> = on.iter().map(String::as_str).collect();
                cfg.aero = Config::preset("thesis-geometry")?.with_overrides(&on)?.aero;
                cfg.aero.polar = PolarKind::Dickinson1999Smooth;
            }
            other => {
                return Err(Error::Config(format!(
                    "preset = \"{other}\": unknown preset (known: {})",
                    PRESETS.join(", ")
                )))
            }
        }
        Ok(cfg)
    }

    /// The release height in `c` (from `release.height`, or
    /// `release.height_m` over `units.chord_m`), if the flight has a ground.
    pub fn release_height(&self) -> Option<f64> {
        match (self.release.height, self.release.height_m, &self.units) {
            (Some(h), _, _) => Some(h),
            (None, Some(m), Some(u)) => Some(m / u.chord_m),
            _ => None,
        }
    }

    /// The canopy height in `c` (from `wind.canopy_height`, or
    /// `wind.canopy_height_m` over `units.chord_m`), if given.
    pub fn canopy_height(&self) -> Option<f64> {
        match (
            self.wind.canopy_height,
            self.wind.canopy_height_m,
            &self.units,
        ) {
            (Some(h), _, _) => Some(h),
            (None, Some(m), Some(u)) => Some(m / u.chord_m),
            _ => None,
        }
    }

    /// Case name: `name` if set, else the preset.
    pub fn case_name(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.preset)
    }

    /// The configuration as a TOML table (for merging and key-path edits).
    pub fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("configuration always serialises")
    }

    /// The configuration as a TOML document (the `config.toml` of a run).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("configuration always serialises")
    }

    /// Builds a configuration from a TOML table that may be partial: the
    /// preset it names (or `default_preset`) is the base, the table's keys
    /// replace the base's.
    pub fn from_table(table: &toml::Table, default_preset: Option<&str>) -> Result<Config> {
        let preset = match table.get("preset") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(Error::Config(format!(
                    "preset = {other}: must be a string naming a preset ({})",
                    PRESETS.join(", ")
                )))
            }
            // A measured seed's inertia is its own, never the thesis's.
            None if table.contains_key("measured") => "thesis-geometry".to_string(),
            None => default_preset.unwrap_or("thesis").to_string(),
        };
        let mut merged = Config::preset(&preset)?.to_table();
        merge_tables(&mut merged, table);
        merged.insert("preset".into(), toml::Value::String(preset));
        let value = toml::Value::Table(merged);
        let cfg: Config = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            Error::Config(describe_de_error(&path, &inner.to_string()))
        })?;
        let mut cfg = cfg;
        cfg.read_measured_outline()?;
        cfg.derive_measured_units();
        cfg.validate()?;
        Ok(cfg)
    }

    /// A `[measured]` outline given as a CSV file becomes its points.
    fn read_measured_outline(&mut self) -> Result<()> {
        let Some(m) = self.measured.as_mut() else {
            return Ok(());
        };
        if let Some(path) = m.outline_csv.take() {
            if !m.outline_mm.is_empty() {
                return Err(Error::Config(
                    "measured.outline_csv and measured.outline_mm: give the outline once".into(),
                ));
            }
            m.outline_mm = crate::plane::outline_from_csv(&path)?;
        }
        Ok(())
    }

    /// A measured seed's SI scales follow from it (MODEL §13.5): `c` is its
    /// largest chord; `g` and the fluid density are the user's or the
    /// defaults.
    fn derive_measured_units(&mut self) {
        if let Some(c) = self.measured.as_ref().and_then(Config::reference_chord_m) {
            let u = self.units.get_or_insert_with(UnitsConfig::default);
            u.chord_m = c;
        }
    }

    /// The reference length `c` [m] of a measured seed (its largest chord), or
    /// `None` while its outline is not yet valid (the seed's own checks then
    /// say why).
    fn reference_chord_m(m: &MeasuredConfig) -> Option<f64> {
        if m.outline_mm.len() < 3 || m.outline_mm.len() > crate::plane::MAX_OUTLINE_POINTS {
            return None;
        }
        let p: Vec<[f64; 2]> = m
            .outline_mm
            .iter()
            .map(|q| [m.scale * q[0], m.scale * q[1]])
            .collect();
        if p.iter().any(|q| !q[0].is_finite() || !q[1].is_finite()) {
            return None;
        }
        // An outline of no seed's length: its own check names it.
        let (y0, y1) = p
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q[1]), b.max(q[1]))
            });
        let (lo, hi) = crate::plane::SEED_LENGTH_MM;
        if !(lo..=hi).contains(&(y1 - y0)) {
            return None;
        }
        let (c, _) = crate::plane::largest_chord(&p);
        (c.is_finite() && c > 0.0).then_some(c * 1e-3)
    }

    /// Parses a TOML document (see [`Config::from_table`]).
    pub fn from_toml_str(text: &str, default_preset: Option<&str>) -> Result<Config> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            Error::Config(format!("not valid TOML: {}", e.message().trim()))
        })?;
        Config::from_table(&table, default_preset)
    }

    /// Reads a TOML file; `preset`, when given, replaces the file's `preset`
    /// key. A relative `aero.table` path is made relative to the file's
    /// directory.
    pub fn from_file(path: &Path, preset: Option<&str>) -> Result<Config> {
        resolve_with(preset, &[], Some(path), &[])
    }

    /// Applies `key.path=value` overrides (the CLI's `--set`). The value is
    /// read as a TOML value (number, boolean, array, quoted string); anything
    /// that does not parse as one is taken as a bare string.
    pub fn with_overrides<S: AsRef<str>>(&self, sets: &[S]) -> Result<Config> {
        if sets.is_empty() {
            return Ok(self.clone());
        }
        let mut table = self.to_table();
        for s in sets {
            let (key, value) = parse_assignment(s.as_ref())?;
            set_key(&mut table, &key, value)?;
        }
        let preset = match table.get("preset") {
            Some(toml::Value::String(p)) => Some(p.clone()),
            _ => None,
        };
        // A `--set preset=...` changes the base: keep what differs from the
        // old preset and lay it over the new one.
        if preset.as_deref() != Some(self.preset.as_str()) {
            let old_base = Config::preset(&self.preset)?.to_table();
            let delta = diff_tables(&table, &old_base);
            return Config::from_table(&delta, None);
        }
        Config::from_table(&table, Some(&self.preset))
    }

    /// Sets one numeric key path, e.g. `geometry.rod.dx`.
    pub fn with_number(&self, key: &str, value: f64) -> Result<Config> {
        let mut table = self.to_table();
        let v = if is_integer_key(key) && value.fract() == 0.0 && value.abs() < 1e15 {
            toml::Value::Integer(value as i64)
        } else {
            toml::Value::Float(value)
        };
        set_key(&mut table, key, v)?;
        Config::from_table(&table, Some(&self.preset))
    }

    /// Gives a flight released at a height room to land: `integrator.t_end`
    /// raised to `3 H` (even a tumbling seed falls faster than `c/3` per
    /// unit time). Returns the user's `t_end` when it was raised; refuses,
    /// naming the height, a fall that would need more than
    /// `integrator.max_steps` steps.
    pub fn room_to_land(&mut self) -> Result<Option<f64>> {
        let Some(h) = self.release_height() else {
            return Ok(None);
        };
        let asked = self.integrator.t_end;
        if asked >= 3.0 * h {
            return Ok(None);
        }
        self.integrator.t_end = 3.0 * h;
        let steps = self.integrator.grid_steps();
        if steps > self.integrator.max_steps as f64 {
            let f = crate::table::fmt_f64;
            return Err(Error::invalid(
                "release.height",
                f(h),
                format!(
                    "a fall from it needs integrator.t_end >= 3 H = {}, about {steps:.3e} steps of \
                     integrator.dt = {}, more than integrator.max_steps = {}",
                    f(3.0 * h),
                    f(self.integrator.dt),
                    self.integrator.max_steps
                ),
            ));
        }
        Ok(Some(asked))
    }

    /// Checks that `key` can be varied continuously (by `--bounds`, `--vary` or
    /// `--free`): a real number, not a count, a word or a switch. An unset
    /// optional key passes here (setting it tells whether it exists).
    pub fn check_continuous(&self, key: &str) -> Result<()> {
        let refuse = |what: &str| {
            Err(Error::Request(format!(
                "{key}: {what}, not a continuous parameter (vary it with samara sweep instead)"
            )))
        };
        if crate::config::keys::is_integer_key(key) {
            return refuse("a whole number");
        }
        let table = self.to_table();
        let mut cur = key.split('.').next().and_then(|k| table.get(k));
        for part in key.split('.').skip(1) {
            cur = cur.and_then(|v| v.as_table()).and_then(|t| t.get(part));
        }
        match cur {
            None | Some(toml::Value::Float(_)) => Ok(()),
            Some(toml::Value::Integer(_)) => refuse("a whole number"),
            Some(toml::Value::String(s)) => {
                refuse(&format!("a word (now \"{}\")", crate::error::abbreviate(s)))
            }
            Some(toml::Value::Boolean(_)) => refuse("a switch (true or false)"),
            Some(_) => refuse("not a single number"),
        }
    }

    /// Reads a numeric key path (integers as f64). `None` when the key is
    /// unset or not a number.
    pub fn get_number(&self, key: &str) -> Option<f64> {
        let table = self.to_table();
        let mut cur: &toml::Value = table.get(key.split('.').next()?)?;
        for part in key.split('.').skip(1) {
            cur = cur.as_table()?.get(part)?;
        }
        match cur {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }
}

/// Resolves the configuration the CLI describes: preset, optional file, then
/// `--set` overrides, in that order. A `--preset` flag wins over the file's
/// `preset` key.
pub fn resolve(preset: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Config> {
    resolve_with(preset, &[], file, sets)
}

/// [`resolve`] with `defaults` (`key.path=value`) laid over the preset
/// before the file and the overrides, so that both can still change them
/// (how a study sets its own defaults).
pub fn resolve_with(
    preset: Option<&str>,
    defaults: &[String],
    file: Option<&Path>,
    sets: &[String],
) -> Result<Config> {
    let base = match file {
        Some(path) => {
            let text = read_input_file(path, MAX_CONFIG_BYTES).map_err(|e| {
                Error::Config(format!(
                    "{}: cannot read the configuration file: {e}",
                    path.display()
                ))
            })?;
            from_document(
                preset,
                defaults,
                &text,
                &path.display().to_string(),
                path.parent(),
            )?
        }
        None => Config::preset(preset.unwrap_or("thesis"))?.with_overrides(defaults)?,
    };
    let mut cfg = base.with_overrides(sets)?;
    // A polar table named relative to the working directory is held as an
    // absolute path, so that the `config.toml` a command writes replays
    // from any folder (issue 40: a run's own file could not be read back).
    if let Some(t) = cfg.aero.table.as_mut() {
        if t.is_relative() {
            if let Ok(abs) = std::path::absolute(&*t) {
                *t = abs;
            }
        }
    }
    Ok(cfg)
}

/// A TOML document (`label` names it in errors) laid over its preset with
/// `defaults`; a relative `aero.table` is taken from `dir`.
fn from_document(
    preset: Option<&str>,
    defaults: &[String],
    text: &str,
    label: &str,
    dir: Option<&Path>,
) -> Result<Config> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        Error::Config(format!("{label}: not valid TOML: {}", e.message().trim()))
    })?;
    if let Some(p) = preset {
        table.insert("preset".into(), toml::Value::String(p.to_string()));
    }
    let name = match table.get("preset") {
        Some(toml::Value::String(s)) => s.clone(),
        // A measured seed's inertia is its own, never the thesis's.
        _ if table.contains_key("measured") => "thesis-geometry".to_string(),
        _ => "thesis".to_string(),
    };
    let in_doc = |e: Error| Error::Config(format!("{label}: {e}"));
    let mut merged = Config::preset(&name)
        .map_err(in_doc)?
        .with_overrides(defaults)?
        .to_table();
    // A relative outline CSV is taken from the document's folder.
    if let (Some(dir), Some(toml::Value::Table(m))) = (dir, table.get_mut("measured")) {
        if let Some(toml::Value::String(p)) = m.get("outline_csv") {
            if Path::new(p).is_relative() {
                let full = dir.join(p).to_string_lossy().into_owned();
                m.insert("outline_csv".into(), toml::Value::String(full));
            }
        }
    }
    merge_tables(&mut merged, &table);
    let mut cfg = Config::from_table(&merged, Some(&name)).map_err(in_doc)?;
    if let (Some(t), Some(dir)) = (&cfg.aero.table, dir) {
        if t.is_relative() && table.get("aero").and_then(|a| a.get("table")).is_some() {
            cfg.aero.table = Some(dir.join(t));
        }
    }
    Ok(cfg)
}

/// Where a configuration comes from, in the order every front end (the
/// CLI's flags, the Python `Config`) lays it down: a preset, a TOML
/// document, then `key.path=value` overrides. Kept as a recipe rather
/// than a resolved [`Config`] so that a command can put its own defaults
/// under the user's settings ([`Recipe::resolve_with`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recipe {
    /// The preset (default: the document's `preset`, else `thesis`).
    pub preset: Option<String>,
    /// The TOML document laid over the preset.
    pub document: Document,
    /// Overrides, `key.path=value`, applied last.
    pub sets: Vec<String>,
}

/// The TOML document of a [`Recipe`].
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Document {
    /// None: the preset alone.
    #[default]
    None,
    /// A file (relative polar-table paths are taken from its folder).
    File(PathBuf),
    /// A text (relative paths are taken from the working folder).
    Text(String),
}

impl Recipe {
    /// The configuration, checked.
    pub fn resolve(&self) -> Result<Config> {
        self.resolve_with(&[])
    }

    /// The configuration with `defaults` between the preset and the
    /// document, so that the document and the overrides still win.
    pub fn resolve_with(&self, defaults: &[String]) -> Result<Config> {
        match &self.document {
            Document::None => resolve_with(self.preset.as_deref(), defaults, None, &self.sets),
            Document::File(p) => {
                resolve_with(self.preset.as_deref(), defaults, Some(p), &self.sets)
            }
            Document::Text(t) => {
                from_document(self.preset.as_deref(), defaults, t, "the TOML text", None)?
                    .with_overrides(&self.sets)
            }
        }
    }
}

/// The keys of `a` whose values differ from those in `b`.
fn diff_tables(a: &toml::Table, b: &toml::Table) -> toml::Table {
    let mut out = toml::Table::new();
    for (k, v) in a {
        match (v, b.get(k)) {
            (toml::Value::Table(ta), Some(toml::Value::Table(tb))) => {
                let d = diff_tables(ta, tb);
                if !d.is_empty() {
                    out.insert(k.clone(), toml::Value::Table(d));
                }
            }
            (v, Some(w)) if v == w => {}
            _ => {
                out.insert(k.clone(), v.clone());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_thesis_and_round_trips() {
        let cfg = Config::default();
        assert_eq!(cfg.preset, "thesis");
        assert_eq!(cfg.mass.inertia, InertiaSource::Principal);
        let text = cfg.to_toml_string();
        let back = Config::from_toml_str(&text, None).unwrap();
        assert_eq!(cfg, back);
    }

    #[test]
    fn unknown_key_is_named_with_its_path() {
        let err = Config::from_toml_str("[geometry.rod]\nlength = 3\n", None).unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with("geometry.rod.length: unknown key"), "{msg}");
        let err = Config::from_toml_str("colour = 3\n", None).unwrap_err();
        assert!(err.to_string().starts_with("colour: unknown key"), "{err}");
    }

    #[test]
    fn wrong_type_is_named_with_its_path() {
        let err = Config::default()
            .with_overrides(&["geometry.rod.dx=abc"])
            .unwrap_err();
        assert!(err.to_string().starts_with("geometry.rod.dx:"), "{err}");
    }

    #[test]
    fn overrides_and_presets() {
        let cfg = Config::default()
            .with_overrides(&[
                "geometry.rod.dx=0.1",
                "fluid.density_ratio=250",
                "aero.polar=sinusoidal",
            ])
            .unwrap();
        assert_eq!(cfg.geometry.rod.dx, 0.1);
        assert_eq!(cfg.fluid.density_ratio, 250.0);
        assert_eq!(cfg.aero.polar, PolarKind::Sinusoidal);
        let g = Config::default()
            .with_overrides(&["preset=thesis-geometry"])
            .unwrap();
        assert_eq!(g.preset, "thesis-geometry");
        assert_eq!(g.mass.inertia, InertiaSource::Geometry);
        let err = Config::preset("nope").unwrap_err();
        assert!(err.to_string().contains("unknown preset"));
        let f = Config::default()
            .with_overrides(&["geometry.rod.mass_fraction=0.2"])
            .unwrap();
        assert_eq!(f.geometry.rod.mass_fraction, Some(0.2));
    }

    #[test]
    fn numbers_by_key_path() {
        let cfg = Config::default().with_number("aero.strips", 40.0).unwrap();
        assert_eq!(cfg.aero.strips, 40);
        assert_eq!(cfg.get_number("aero.strips"), Some(40.0));
        assert_eq!(cfg.get_number("geometry.rod.dx"), Some(0.0));
        assert_eq!(cfg.get_number("geometry.rod.mass_fraction"), None);
        let cfg = cfg.with_number("geometry.rod.mass_fraction", 0.2).unwrap();
        assert_eq!(cfg.get_number("geometry.rod.mass_fraction"), Some(0.2));
        assert!(Config::default().with_number("geometry.nope", 1.0).is_err());
    }
}
