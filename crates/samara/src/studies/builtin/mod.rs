//! The thesis's validation and parametric studies (MODEL §9), each a thin
//! definition over the sweep engine, with a text summary.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::seed::Seed;
use crate::studies::engine::{Axis, Sweep, SweepOptions, SweepOutcome};
use crate::studies::evaluate::Simulate;
use std::fmt::Write as _;
use std::path::Path;

mod timestep;
pub use timestep::*;
mod summary;
pub use summary::*;

/// The built-in studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Study {
    /// Error against time step, per integrator, with the fitted order.
    Timestep,
    /// Steady values against the strip count.
    Strips,
    /// Rod moved over the MODEL §9 grid (21 × 18), exact mass properties.
    RodPosition,
    /// Rod mass fraction 0–0.5 at constant total mass.
    RodMass,
    /// `rod-position` and `rod-mass` with the CG fixed at its base value.
    FixedCg,
    /// The principal-axis angle varied with moments and CG held.
    Gamma,
    /// Every on/off combination of the optional terms of MODEL §11 on
    /// both thesis presets, judged against the measured envelope.
    Physics,
    /// A measured seed perturbed as Schaeffer et al. (2024) perturbed real
    /// ones: mass added at the nut, the wing cut from the tip, the whole
    /// seed scaled, the balance point moved along the span.
    Robustness,
    /// A rotor of several wings (MODEL §14): descent, spin and stability
    /// against the number of wings, the dihedral and the fold angle.
    Rotor,
}

/// Names, in the order they are listed.
pub const STUDIES: &[&str] = &[
    "timestep",
    "strips",
    "rod-position",
    "rod-mass",
    "fixed-cg",
    "gamma",
    "physics",
    "robustness",
    "rotor",
];

impl Study {
    /// Parses a study name.
    pub fn from_name(name: &str) -> Result<Study> {
        Ok(match name {
            "timestep" => Study::Timestep,
            "strips" => Study::Strips,
            "rod-position" => Study::RodPosition,
            "rod-mass" => Study::RodMass,
            "fixed-cg" => Study::FixedCg,
            "gamma" => Study::Gamma,
            "physics" => Study::Physics,
            "robustness" => Study::Robustness,
            "rotor" => Study::Rotor,
            other => {
                return Err(Error::Request(format!(
                    "unknown study `{other}` (known: {})",
                    STUDIES.join(", ")
                )))
            }
        })
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Study::Timestep => "timestep",
            Study::Strips => "strips",
            Study::RodPosition => "rod-position",
            Study::RodMass => "rod-mass",
            Study::FixedCg => "fixed-cg",
            Study::Gamma => "gamma",
            Study::Physics => "physics",
            Study::Robustness => "robustness",
            Study::Rotor => "rotor",
        }
    }

    /// The preset used when the user gives neither a preset nor a file: the
    /// rod and inertia studies need mass properties that follow the
    /// geometry, so they start from `thesis-geometry`.
    pub fn default_preset(self) -> &'static str {
        match self {
            Study::Timestep | Study::Strips | Study::Physics => "thesis",
            _ => "thesis-geometry",
        }
    }

    /// Settings the study makes unless the user's file or `--set` says
    /// otherwise.
    pub fn defaults(self) -> Vec<String> {
        match self {
            // A smooth polar, so the integrators show their order (the
            // default polar's jumps at 0°/90° cap it), and full-length runs.
            Study::Timestep => vec![
                "aero.polar=sinusoidal".into(),
                "analysis.stop_when_steady=false".into(),
            ],
            Study::Strips => vec!["analysis.stop_when_steady=false".into()],
            _ => vec!["analysis.stop_when_steady=true".into()],
        }
    }
}

/// The first line of a study's summary: the study and the case it flew
/// (a named seed by its name, otherwise the preset it starts from).
pub fn header(study: Study, base: &Config) -> String {
    match &base.name {
        Some(name) => format!("samara study {} (seed {name})", study.name()),
        None => format!(
            "samara study {} (base preset {})",
            study.name(),
            base.preset
        ),
    }
}

/// What a study produced.
#[derive(Debug, Clone)]
pub struct StudyReport {
    /// The printed summary.
    pub text: String,
    /// The sweeps run (one, or two for `fixed-cg`), with their folders.
    pub sweeps: Vec<SweepOutcome>,
}

/// Runs a study on `base` into `dir` and leaves its summary in
/// `summary.txt` beside the results.
pub fn run(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    run_with(
        study,
        base,
        dir,
        opts,
        Simulate::default(),
        command,
        progress,
    )
}

/// [`run`] with the evaluator's options (`--steady`).
pub fn run_with(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    sim: Simulate,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    // The base case is a seed before any of its variants is flown: a study
    // of an invalid base would fill its tables with invalid rows.
    Seed::from_config(base)?;
    let mut report = run_inner(study, base, dir, opts, sim, command, progress)?;
    if let Some(sh) = opts.shard {
        // A shard holds a slice of the points: no summary of it would be true.
        report.text = format!(
            "shard {}/{}: {} of the study's points; `samara merge` joins the shard folders \
             into the study's results\n",
            sh.index,
            sh.count,
            report
                .sweeps
                .iter()
                .map(|o| o.table.rows.len())
                .sum::<usize>()
        );
        return Ok(report);
    }
    for o in &report.sweeps {
        let path = o.dir.join("summary.txt");
        let text = format!("{}\n{}", header(study, base), report.text);
        crate::folder::write_file(&path, text)?;
    }
    Ok(report)
}

fn run_inner(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    sim: Simulate,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    let sweep = |name: &str, base: Config, axes: Vec<Axis>| Sweep {
        name: name.to_string(),
        base,
        axes,
        command: command.to_string(),
    };
    match study {
        Study::RodPosition => {
            let s = sweep("rod-position", base.clone(), rod_position_axes());
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_2d(&s, &o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::RodMass => {
            let s = sweep("rod-mass", base.clone(), vec![rod_mass_axis()]);
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_1d(
                &o.table,
                "geometry.rod.mass_fraction",
                "rod mass fraction f",
            );
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::FixedCg => {
            let fixed = with_fixed_cg(base)?;
            let s1 = sweep("fixed-cg/rod-position", fixed.clone(), rod_position_axes());
            let o1 = s1.run(&sim, &dir.join("rod-position"), opts, progress)?;
            let s2 = sweep("fixed-cg/rod-mass", fixed.clone(), vec![rod_mass_axis()]);
            let o2 = s2.run(&sim, &dir.join("rod-mass"), opts, progress)?;
            let mut text = format!(
                "CG fixed at (x_G, y_G) = ({:.6}, {:.6}) for every point; only the inertia follows the rod.\n\n",
                fixed.mass.cg_x, fixed.mass.cg_y
            );
            text += "rod position:\n";
            text += &summarize_2d(&s1, &o1.table);
            text += "\nrod mass:\n";
            text += &summarize_1d(
                &o2.table,
                "geometry.rod.mass_fraction",
                "rod mass fraction f",
            );
            Ok(StudyReport {
                text,
                sweeps: vec![o1, o2],
            })
        }
        Study::Gamma => {
            let seed = Seed::from_config(base)?;
            let p = seed.mass.principal;
            let held = with_fixed_cg(base)?.with_overrides(&[
                "mass.inertia=principal".to_string(),
                format!("mass.principal.I_px={}", p.i_px),
                format!("mass.principal.I_py={}", p.i_py),
                format!("mass.principal.I_pz={}", p.i_pz),
            ])?;
            let axis = Axis::numbers(
                "mass.principal.gamma_deg",
                (0..=25).map(|k| -5.0 + k as f64),
            );
            let s = sweep("gamma", held, vec![axis]);
            let o = s.run(&sim, dir, opts, progress)?;
            let mut text = format!(
                "principal moments held at I_px = {:.7}, I_py = {:.7}, I_pz = {:.7}, CG at ({:.6}, {:.6}); base gamma = {:.3} deg\n",
                p.i_px, p.i_py, p.i_pz, seed.mass.cg_c.x, seed.mass.cg_c.y, p.gamma_deg
            );
            text += &summarize_1d(&o.table, "mass.principal.gamma_deg", "gamma [deg]");
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::Strips => {
            let axis = Axis::numbers(
                "aero.strips",
                [
                    10.0, 20.0, 25.0, 40.0, 50.0, 80.0, 100.0, 200.0, 400.0, 800.0,
                ],
            );
            let s = sweep("strips", base.clone(), vec![axis]);
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_strips(&o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::Physics => {
            // The study sets the preset and every term itself: a base on
            // another preset would be silently replaced, so say so.
            if !matches!(base.preset.as_str(), "thesis" | "thesis-geometry") {
                return Err(Error::Request(format!(
                    "--preset {}: study physics flies both thesis presets with every term of \
                     MODEL §11 on and off, so samara-plus is already among its rows; run it \
                     without --preset (or with thesis or thesis-geometry)",
                    base.preset
                )));
            }
            // Stability needs the equilibrium: the steady columns are on.
            let sim = Simulate { steady: true };
            let s1 = sweep("physics", base.clone(), physics_axes());
            let o1 = s1.run(&sim, dir, opts, progress)?;
            // Tip loss applies only with inflow: its combinations apart.
            let tip = base.with_overrides(&["aero.inflow=\"momentum\"", "aero.tip_loss=true"])?;
            let mut axes = physics_axes();
            axes.pop();
            let s2 = sweep("physics/tip-loss", tip, axes);
            let o2 = s2.run(&sim, &dir.join("tip-loss"), opts, progress)?;
            let names: Vec<&str> = crate::config::term_switches()
                .iter()
                .map(|t| t.name)
                .collect();
            let mut text = format!(
                "each term on and off ({}; the inflow without tip loss):\n",
                names.join(", ")
            );
            text += &summarize_physics(&o1.table);
            text += "\nwith momentum inflow and tip loss:\n";
            text += &summarize_physics(&o2.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o1, o2],
            })
        }
        Study::Robustness => {
            let base = robustness_base(base)?;
            let sim = Simulate { steady: true };
            let mut text = format!(
                "seed: `{}` ({})\n",
                base.case_name(),
                base.measured
                    .as_ref()
                    .and_then(|m| m.source.as_deref())
                    .unwrap_or("measured seed")
            );
            let mut sweeps = Vec::new();
            for (sub, axis, label) in robustness_axes(&base)? {
                let s = sweep(&format!("robustness/{sub}"), base.clone(), vec![axis]);
                let o = s.run(&sim, &dir.join(sub), opts, progress)?;
                let key = s.axes[0].key.clone();
                let _ = writeln!(text, "{label}:");
                text += &summarize_robustness(&o.table, &key, &base);
                sweeps.push(o);
            }
            Ok(StudyReport { text, sweeps })
        }
        Study::Rotor => {
            let base = rotor_base(base)?;
            let sim = Simulate { steady: true };
            let r = &base.rotor;
            let f = crate::table::fmt_f64;
            let mut text = format!(
                "rotor of `{}`: {} wings, dihedral {} deg, fold {} deg at {} of the span; \
                 each sweep varies one of them (MODEL §14)\n",
                base.case_name(),
                r.wings,
                f(r.dihedral_deg),
                f(r.fold_deg),
                f(r.fold_station)
            );
            let mut sweeps = Vec::new();
            for (sub, axis, label) in rotor_axes(&base) {
                let s = sweep(&format!("rotor/{sub}"), base.clone(), vec![axis]);
                let o = s.run(&sim, &dir.join(sub), opts, progress)?;
                let key = s.axes[0].key.clone();
                let _ = writeln!(text, "\n{label}:");
                text += &summarize_rotor(&o.table, &key);
                sweeps.push(o);
            }
            Ok(StudyReport { text, sweeps })
        }
        Study::Timestep => {
            let ev = TimestepEval::new(base)?;
            let axes = vec![
                Axis::words("integrator.method", &["ab4", "rk4", "dp5"]),
                Axis::numbers("integrator.dt", TIMESTEPS.iter().copied()),
            ];
            let s = sweep("timestep", base.clone(), axes);
            let o = s.run(&ev, dir, opts, progress)?;
            let text = summarize_timestep(&o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
    }
}

/// MODEL §9: `Δx ∈ [0, 0.30]` step 0.015 (21), `Δy ∈ [0, 0.425]` step 0.025 (18).
pub fn rod_position_axes() -> Vec<Axis> {
    vec![
        Axis::numbers("geometry.rod.dx", (0..21).map(|i| 0.015 * i as f64)),
        Axis::numbers("geometry.rod.dy", (0..18).map(|j| 0.025 * j as f64)),
    ]
}

/// Both thesis presets × each switchable term of MODEL §11 on or off (the
/// inflow as `none` or `momentum`).
pub fn physics_axes() -> Vec<Axis> {
    let on_off = |key: &str| Axis {
        key: key.to_string(),
        values: crate::studies::engine::Values::List(vec![
            toml::Value::Boolean(false),
            toml::Value::Boolean(true),
        ]),
    };
    // Each declared switch (config::term_switches) off, then on: a choice
    // of words by its words, a switch as false and true.
    std::iter::once(Axis::words("preset", &["thesis", "thesis-geometry"]))
        .chain(crate::config::term_switches().iter().map(|t| {
            let word = |v: &str| v.trim_matches('"').to_string();
            if t.on.starts_with('"') {
                Axis::words(t.key, &[&word(t.off), &word(t.on)])
            } else {
                on_off(t.key)
            }
        }))
        .collect()
}

/// `f` from 0 to 0.5 in 41 points.
pub fn rod_mass_axis() -> Axis {
    Axis::numbers(
        "geometry.rod.mass_fraction",
        (0..41).map(|i| 0.0125 * i as f64),
    )
}

/// The base with its CG imposed at its own computed value.
pub fn with_fixed_cg(base: &Config) -> Result<Config> {
    let seed = Seed::from_config(base)?;
    base.with_overrides(&[
        "mass.cg=fixed".to_string(),
        format!("mass.cg_x={}", seed.mass.cg_c.x),
        format!("mass.cg_y={}", seed.mass.cg_c.y),
    ])
}

/// The seed of the rotor study: the user's rotor, or two of the user's
/// wings when the configuration has one.
pub fn rotor_base(base: &Config) -> Result<Config> {
    if base.rotor.wings > 1 {
        return Ok(base.clone());
    }
    base.with_overrides(&["rotor.wings=2"])
}

/// The three sweeps of the rotor study, each in its own sub-folder: every
/// number of wings that fits about the nut, the dihedral from 0 to 40°,
/// and the fold angle from 0 to 60° at the configured fold station.
pub fn rotor_axes(base: &Config) -> Vec<(&'static str, Axis, &'static str)> {
    let fits: Vec<f64> = (1..=crate::config::MAX_WINGS)
        .filter(|n| {
            base.with_overrides(&[format!("rotor.wings={n}")])
                .and_then(|c| Seed::from_config(&c))
                .is_ok()
        })
        .map(|n| n as f64)
        .collect();
    vec![
        (
            "wings",
            Axis::numbers("rotor.wings", fits),
            "number of wings (every count that fits about the nut)",
        ),
        (
            "dihedral",
            Axis::numbers("rotor.dihedral_deg", (0..=8).map(|i| 5.0 * i as f64)),
            "dihedral [deg]",
        ),
        (
            "fold",
            Axis::numbers("rotor.fold_deg", (0..=12).map(|i| 5.0 * i as f64)),
            "fold angle [deg]",
        ),
    ]
}

/// The seed of the robustness study: the measured seed of the user's
/// configuration, or else Sycamore A of the library.
pub fn robustness_base(base: &Config) -> Result<Config> {
    if base.measured.is_some() {
        return Ok(base.clone());
    }
    let mut cfg = crate::model::library::LibrarySeed::named("sycamore-a")?
        .config()?
        .with_overrides(&Study::Robustness.defaults())?;
    // Named for the seed it flies (its folder, `study-robustness-sycamore-a`).
    if cfg.name.is_none() {
        cfg.name = Some("sycamore-a".into());
    }
    Ok(cfg)
}

/// The four perturbations, each a sweep in its own sub-folder: mass added
/// at the nut up to +200 % of the seed's mass, the wing cut from the tip
/// down to 40 % of its area, the whole seed scaled by 0.5–2, and the nut's
/// mass (or the balance point, whichever the seed gives) from 0.8 to 1.2 of
/// its own, which moves the balance point along the span.
pub fn robustness_axes(base: &Config) -> Result<Vec<(&'static str, Axis, &'static str)>> {
    let m = base
        .measured
        .as_ref()
        .ok_or_else(|| Error::Request("the robustness study needs a measured seed".into()))?;
    let mass = m.mass_mg;
    let factors = [0.8, 0.9, 1.0, 1.1, 1.2];
    Ok(vec![
        (
            "added-mass",
            Axis::numbers(
                "measured.added_mass_mg",
                (0..=8).map(|i| mass * 0.25 * i as f64),
            ),
            "mass added at the nut, 0 to +200 % of the seed's mass [mg]",
        ),
        (
            "trim",
            Axis::numbers(
                "measured.wing_area_kept",
                (0..=6).map(|i| 1.0 - 0.1 * i as f64),
            ),
            "wing cut from the tip: share of the wing area kept",
        ),
        (
            "scale",
            Axis::numbers("measured.scale", [0.5, 0.7, 1.0, 1.4, 2.0]),
            "the whole seed scaled (lengths x k, masses x k^3)",
        ),
        match (m.nut_mass_mg, m.cg_mm) {
            (Some(n), _) => (
                "nut-mass",
                Axis::numbers("measured.nut_mass_mg", factors.map(|f| n * f)),
                "nut mass at the same total, x0.8 to x1.2 (the balance point moves along the span) [mg]",
            ),
            (None, cg) => (
                "cg",
                Axis::numbers("measured.cg_mm", factors.map(|f| cg.unwrap_or(0.0) * f)),
                "balance point along the span, x0.8 to x1.2 [mm from the nut end]",
            ),
        },
    ])
}
