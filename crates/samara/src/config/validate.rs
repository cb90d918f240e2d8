//! One validation of a whole configuration, run whenever one is built
//! (`Config::from_table`, and so every file, preset, `--set` and sweep
//! point): every key's own range, checked before any command runs or
//! writes. Rules that need the geometry (the rod on the planform, the nut
//! in the trapezium, positive-definite inertia) are checked when the seed
//! is built (`Seed::from_config`), which every command that flies or
//! solves a seed does before it touches the disk.

use super::*;

/// Number of grid steps of size `dt` from `t0` to `t_end`, rounding to the
/// nearest step when `t_end − t0` is a multiple of `dt` up to round-off.
/// In floating point, so that an absurd grid is counted rather than
/// overflowing; the integrators take it as an integer.
pub fn grid_step_count(t0: f64, t_end: f64, dt: f64) -> f64 {
    let x = (t_end - t0) / dt;
    let r = x.round();
    if (x - r).abs() <= 1e-9 * r.max(1.0) {
        r.max(0.0)
    } else {
        x.ceil().max(0.0)
    }
}

/// Most strips a seed may have (a guard against typos; 100 is the default).
pub const MAX_STRIPS: usize = 100_000;

/// Most wings a rotor may have (MODEL §14).
pub const MAX_WINGS: usize = 8;

/// Largest dihedral accepted [deg]: at ±90° every wing stands on the axis.
pub const MAX_DIHEDRAL_DEG: f64 = 80.0;

fn finite(key: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be a finite number > 0"))
    }
}

/// The range of `units.chord_m` [m]: a 10 µm chord to a 100 m blade.
pub const UNITS_CHORD_M: (f64, f64) = (1e-5, 100.0);
/// The range of `units.g` [m/s²]: a small moon's to a thousand metres a
/// second squared (Earth 9.81).
pub const UNITS_G: (f64, f64) = (0.01, 1000.0);
/// The range of `units.fluid_density` [kg/m³]: thin air high up to
/// mercury (13 530) and beyond.
pub const UNITS_FLUID_DENSITY: (f64, f64) = (1e-4, 3e4);
/// The range of `units.viscosity` [m²/s]: from liquid metals (mercury
/// 1.1e-7) to heavy oils and honey (about 1e-2), air at altitude (1e-4)
/// in between.
pub const UNITS_VISCOSITY: (f64, f64) = (1e-8, 1.0);

fn within(key: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<()> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            v,
            format!("must lie in {lo}..={hi} {unit} (the range samara flies)"),
        ))
    }
}

fn non_negative(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be a finite number >= 0"))
    }
}

fn at_least_one(key: &str, v: u64) -> Result<()> {
    if v >= 1 {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be >= 1"))
    }
}

impl IntegratorConfig {
    /// Checks every `[integrator]` key and the step budget.
    pub fn validate(&self) -> Result<()> {
        positive("integrator.dt", self.dt)?;
        positive("integrator.t_end", self.t_end)?;
        positive("integrator.rtol", self.rtol)?;
        positive("integrator.atol", self.atol)?;
        at_least_one("integrator.output_every", self.output_every as u64)?;
        at_least_one("integrator.max_steps", self.max_steps)?;
        if self.dt > self.t_end {
            return Err(Error::invalid(
                "integrator.dt",
                self.dt,
                format!(
                    "must not exceed integrator.t_end = {} (a run ends at t_end)",
                    self.t_end
                ),
            ));
        }
        non_negative("integrator.late_dt", self.late_dt)?;
        non_negative("integrator.late_from", self.late_from)?;
        if self.late_dt > 0.0 && self.method != MethodKind::Rk4 {
            return Err(Error::invalid(
                "integrator.late_dt",
                self.late_dt,
                format!(
                    "is a step of rk4 (integrator.method = \"{}\" keeps equal steps or chooses its own); \
                     set integrator.method = \"rk4\", or integrator.late_dt = 0",
                    self.method.name()
                ),
            ));
        }
        if self.late_dt > self.t_end {
            return Err(Error::invalid(
                "integrator.late_dt",
                self.late_dt,
                format!("must not exceed integrator.t_end = {}", self.t_end),
            ));
        }
        let steps = self.grid_steps();
        if steps > self.max_steps as f64 {
            return Err(Error::invalid(
                "integrator.dt",
                self.dt,
                format!(
                    "gives about {steps:.3e} steps to t_end = {}, more than integrator.max_steps = {} \
                     (raise integrator.max_steps if you mean it)",
                    self.t_end, self.max_steps
                ),
            ));
        }
        Ok(())
    }

    /// Steps of the time grid from 0 to `t_end` (for the adaptive method,
    /// the analysis samples; its own steps adapt).
    pub fn grid_steps(&self) -> f64 {
        grid_step_count(0.0, self.t_end, self.dt)
    }

    /// Samples a run streams to its observer: every `output_every`-th grid
    /// point, plus the first and the last.
    pub fn output_samples(&self) -> f64 {
        (self.grid_steps() / self.output_every.max(1) as f64).floor() + 2.0
    }
}

impl AnalysisConfig {
    /// Checks every `[analysis]` key.
    pub fn validate(&self) -> Result<()> {
        at_least_one(
            "analysis.average_revolutions",
            self.average_revolutions as u64,
        )?;
        at_least_one("analysis.judge_revolutions", self.judge_revolutions as u64)?;
        for (k, v) in [
            ("analysis.min_revolutions", self.min_revolutions),
            ("analysis.lambda_min", self.lambda_min),
            ("analysis.beta_max_deg", self.beta_max_deg),
            ("analysis.steady_tol", self.steady_tol),
            ("analysis.amplitude_tol", self.amplitude_tol),
            ("analysis.tumble_time", self.tumble_time),
        ] {
            non_negative(k, v)?;
        }
        Ok(())
    }
}

impl UnitsConfig {
    /// Checks every `[units]` key.
    pub fn validate(&self) -> Result<()> {
        // Bounds generous beyond any seed or small rotor, so that a typo
        // (a chord of 1e-300 m) is refused instead of flown into numbers
        // of hundreds of digits.
        within("units.chord_m", self.chord_m, UNITS_CHORD_M, "m")?;
        within("units.g", self.g, UNITS_G, "m/s²")?;
        within(
            "units.fluid_density",
            self.fluid_density,
            UNITS_FLUID_DENSITY,
            "kg/m³",
        )?;
        match self.viscosity {
            Some(v) => within("units.viscosity", v, UNITS_VISCOSITY, "m²/s"),
            None => Ok(()),
        }
    }
}

impl InitialConfig {
    /// Checks the initial spin and the full state, when given.
    pub fn validate(&self) -> Result<()> {
        finite("initial.omega0", self.omega0)?;
        if let Some(s) = &self.state {
            for (k, vals) in [
                ("initial.state.x_lab", &s.x_lab[..]),
                ("initial.state.u_lab", &s.u_lab[..]),
                ("initial.state.q", &s.q[..]),
                ("initial.state.omega_body", &s.omega_body[..]),
            ] {
                if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        k,
                        bad,
                        "every component must be a finite number",
                    ));
                }
            }
            if s.q.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-12 {
                return Err(Error::invalid(
                    "initial.state.q",
                    format!("{:?}", s.q),
                    "must not be zero",
                ));
            }
        }
        Ok(())
    }
}

impl AeroConfig {
    /// Checks the strip count, the pitching moment and the sinusoidal
    /// polar's coefficients (a polar table is checked when it is read).
    pub fn validate(&self) -> Result<()> {
        if self.strips == 0 || self.strips > MAX_STRIPS {
            return Err(Error::invalid(
                "aero.strips",
                self.strips,
                format!("must be in 1..={MAX_STRIPS}"),
            ));
        }
        for (k, v) in self.terms.coefficients() {
            non_negative(k, v)?;
        }
        if self.tip_loss && self.inflow != InflowKind::Momentum {
            return Err(Error::invalid(
                "aero.tip_loss",
                true,
                "needs aero.inflow = \"momentum\" (the tip-loss factor is that of the momentum disk)",
            ));
        }
        finite("aero.cm", self.cm)?;
        if !(self.drag_scale.is_finite() && self.drag_scale > 0.0 && self.drag_scale <= 10.0) {
            return Err(Error::invalid(
                "aero.drag_scale",
                self.drag_scale,
                "must be a factor in (0, 10] on the polar's drag",
            ));
        }
        if !(self.alpha_shift_deg.is_finite() && self.alpha_shift_deg.abs() <= 20.0) {
            return Err(Error::invalid(
                "aero.alpha_shift_deg",
                self.alpha_shift_deg,
                "must be an angle in -20..=20 deg",
            ));
        }
        if !(self.camber.is_finite() && self.camber.abs() <= 0.2) {
            return Err(Error::invalid(
                "aero.camber",
                self.camber,
                "must be a relative camber h/c in -0.2..=0.2 (thin-aerofoil theory is for thin, \
                 gently cambered sections)",
            ));
        }
        let s = &self.sinusoidal;
        finite("aero.sinusoidal.a", s.a)?;
        finite("aero.sinusoidal.b", s.b)?;
        finite("aero.sinusoidal.c", s.c)?;
        if self.polar == PolarKind::Sinusoidal && s.b < s.c.abs() {
            return Err(Error::invalid(
                "aero.sinusoidal.b",
                s.b,
                format!(
                    "must be >= |aero.sinusoidal.c| = {} (C_D = b - c cos 2 alpha must not be negative)",
                    s.c.abs()
                ),
            ));
        }
        Ok(())
    }
}

impl Config {
    /// Checks every key's own range (see the module comment), naming the
    /// first bad key.
    pub fn validate(&self) -> Result<()> {
        if let Some(name) = &self.name {
            check_case_name(name)?;
        }
        positive("fluid.density_ratio", self.fluid.density_ratio)?;
        // A measured seed's density ratio follows from its weighings and
        // the fluid's density; a ratio set for it would be ignored.
        let default_ratio = crate::config::FluidConfig::default().density_ratio;
        if self.measured.is_some() && self.fluid.density_ratio != default_ratio {
            return Err(Error::invalid(
                "fluid.density_ratio",
                self.fluid.density_ratio,
                "a measured seed takes its density ratio from its weighings ([measured]) and \
                 units.fluid_density; set units.fluid_density (kg/m³) for another fluid",
            ));
        }
        // The thesis preset imposes the thesis seed's tabulated principal
        // moments; on a measured seed they would be another seed's.
        if self.measured.is_some()
            && self.mass.inertia == crate::config::InertiaSource::Principal
            && self.mass.principal == crate::config::MassConfig::default().principal
        {
            return Err(Error::invalid(
                "preset",
                &self.preset,
                "imposes the thesis seed's tabulated principal moments (mass.inertia = \
                 \"principal\"), not this measured seed's own: use preset thesis-geometry (the \
                 default for a measured seed) or samara-plus, or give [mass.principal] values",
            ));
        }
        self.aero.validate()?;
        self.rotor.validate()?;
        self.initial.validate()?;
        self.integrator.validate()?;
        self.analysis.validate()?;
        at_least_one("output.max_bytes", self.output.max_bytes)?;
        if let Some(u) = &self.units {
            u.validate()?;
        }
        self.validate_air()
    }
}

/// A case name becomes one folder name (`out/run-<name>`): it must be one
/// plain path component.
pub fn check_case_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name.len() <= 100
        && name != "."
        && name != ".."
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | '.' | '+'));
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(
            "name",
            format!("{name:?}"),
            "must be 1 to 100 letters, digits, '-', '_', '.' or '+' (it names one output folder)",
        ))
    }
}

impl Config {
    /// `[wind]` and `[release]`, and how they fit together.
    fn validate_air(&self) -> Result<()> {
        let w = &self.wind;
        let r = &self.release;
        for (k, v) in [
            ("wind.speed", w.speed),
            ("wind.direction_deg", w.direction_deg),
            ("wind.displacement", w.displacement),
            ("wind.exponent", w.exponent),
        ] {
            finite(k, v)?;
        }
        non_negative("wind.u_star", w.u_star)?;
        positive("wind.roughness", w.roughness)?;
        positive("wind.z_ref", w.z_ref)?;
        positive("wind.lagrangian_time", w.lagrangian_time)?;
        non_negative("wind.displacement", w.displacement)?;
        for (k, v) in [
            ("wind.sigma_u", w.sigma_u),
            ("wind.sigma_v", w.sigma_v),
            ("wind.sigma_w", w.sigma_w),
        ] {
            if let Some(v) = v {
                non_negative(k, v)?;
            }
        }
        if let Some(h) = r.height {
            positive("release.height", h)?;
        }
        if let Some(h) = r.height_m {
            positive("release.height_m", h)?;
            if r.height.is_some() {
                return Err(Error::invalid(
                    "release.height_m",
                    h,
                    "give release.height (in c) or release.height_m, not both",
                ));
            }
            if self.units.is_none() {
                return Err(Error::invalid(
                    "release.height_m",
                    h,
                    "needs [units] (units.chord_m) to be converted to chords",
                ));
            }
        }
        let height = self.release_height();
        // u_star is finite and >= 0 here.
        if w.model == WindModel::Log && w.u_star == 0.0 {
            return Err(Error::invalid(
                "wind.u_star",
                w.u_star,
                "must be > 0 for wind.model = \"log\"",
            ));
        }
        if matches!(w.model, WindModel::Log | WindModel::Power) {
            let Some(h) = height else {
                return Err(Error::invalid(
                    "wind.model",
                    format!("{:?}", w.model).to_lowercase(),
                    "a wind that changes with height needs release.height (the height above the ground)",
                ));
            };
            if w.model == WindModel::Log && h <= w.displacement + w.roughness {
                return Err(Error::invalid(
                    "release.height",
                    h,
                    format!(
                        "must be above wind.displacement + wind.roughness = {} (the log profile starts there)",
                        w.displacement + w.roughness
                    ),
                ));
            }
        }
        if w.turbulence != TurbulenceKind::None {
            let sig = [w.sigma_u, w.sigma_v, w.sigma_w];
            if sig.iter().any(Option::is_none) && w.u_star == 0.0 {
                return Err(Error::invalid(
                    "wind.turbulence",
                    format!("{:?}", w.turbulence).to_lowercase(),
                    "needs wind.u_star > 0 or all of wind.sigma_u, sigma_v, sigma_w",
                ));
            }
        }
        self.validate_canopy(height)
    }

    /// The keys of `wind.model = "canopy"` and `wind.turbulence = "lsm"`
    /// (MODEL §12.6).
    fn validate_canopy(&self, height: Option<f64>) -> Result<()> {
        let w = &self.wind;
        let canopy = w.model == WindModel::Canopy;
        let own = [
            ("wind.canopy_height", w.canopy_height),
            ("wind.canopy_height_m", w.canopy_height_m),
            ("wind.canopy_attenuation", w.canopy_attenuation),
            ("wind.canopy_displacement", w.canopy_displacement),
            ("wind.canopy_roughness", w.canopy_roughness),
            ("wind.canopy_sigma_attenuation", w.canopy_sigma_attenuation),
            ("wind.canopy_lagrangian_time", w.canopy_lagrangian_time),
        ];
        for (k, v) in own {
            let Some(v) = v else { continue };
            if !canopy {
                return Err(Error::invalid(
                    k,
                    v,
                    "is used only by wind.model = \"canopy\"",
                ));
            }
            if !v.is_finite() || v < 0.0 {
                return Err(Error::invalid(k, v, "must be finite and >= 0"));
            }
        }
        if let Some(b) = w.crossing_beta {
            if w.turbulence != TurbulenceKind::Lsm {
                return Err(Error::invalid(
                    "wind.crossing_beta",
                    b,
                    "is used only by wind.turbulence = \"lsm\"",
                ));
            }
            non_negative("wind.crossing_beta", b)?;
        }
        if !canopy {
            return Ok(());
        }
        if let Some(m) = w.canopy_height_m {
            if w.canopy_height.is_some() {
                return Err(Error::invalid(
                    "wind.canopy_height_m",
                    m,
                    "give wind.canopy_height (in c) or wind.canopy_height_m, not both",
                ));
            }
            if self.units.is_none() {
                return Err(Error::invalid(
                    "wind.canopy_height_m",
                    m,
                    "needs [units] (units.chord_m) to be converted to chords",
                ));
            }
        }
        let Some(h) = self.canopy_height() else {
            return Err(Error::invalid(
                "wind.canopy_height",
                "unset",
                "wind.model = \"canopy\" needs the canopy height (0: no canopy, the log wind)",
            ));
        };
        if w.u_star == 0.0 {
            return Err(Error::invalid(
                "wind.u_star",
                w.u_star,
                "must be > 0 for wind.model = \"canopy\" (the friction velocity at its top)",
            ));
        }
        let Some(z) = height else {
            return Err(Error::invalid(
                "wind.model",
                "canopy",
                "a wind that changes with height needs release.height (the height above the ground)",
            ));
        };
        if h == 0.0 {
            // No canopy: the log profile of wind.roughness and wind.displacement.
            if z <= w.displacement + w.roughness {
                return Err(Error::invalid(
                    "release.height",
                    z,
                    format!(
                        "must be above wind.displacement + wind.roughness = {} (the log profile starts there; wind.canopy_height is 0)",
                        w.displacement + w.roughness
                    ),
                ));
            }
            return Ok(());
        }
        use crate::config::wind_defaults::{
            CANOPY_DISPLACEMENT, CANOPY_LAGRANGIAN_TIME, CANOPY_ROUGHNESS,
        };
        let d = w.canopy_displacement.unwrap_or(CANOPY_DISPLACEMENT);
        let z0 = w.canopy_roughness.unwrap_or(CANOPY_ROUGHNESS);
        if z0 == 0.0 {
            return Err(Error::invalid(
                "wind.canopy_roughness",
                z0,
                "must be > 0 (the roughness length over the canopy height)",
            ));
        }
        if d + z0 >= 1.0 {
            return Err(Error::invalid(
                "wind.canopy_displacement",
                d,
                format!(
                    "plus wind.canopy_roughness ({z0}) must be below 1: the log profile above the canopy must start below its top"
                ),
            ));
        }
        if w.turbulence == TurbulenceKind::Lsm
            && w.sigma_w
                .unwrap_or(crate::config::wind_defaults::SIGMA_RATIOS[2] * w.u_star)
                == 0.0
        {
            return Err(Error::invalid(
                "wind.sigma_w",
                0.0,
                "must be > 0 for wind.turbulence = \"lsm\" over a canopy (it sets T_L above the canopy)",
            ));
        }
        if w.canopy_lagrangian_time.unwrap_or(CANOPY_LAGRANGIAN_TIME) == 0.0 {
            return Err(Error::invalid(
                "wind.canopy_lagrangian_time",
                0.0,
                "must be > 0 (T_L u*/h inside the canopy)",
            ));
        }
        Ok(())
    }
}

impl RotorConfig {
    /// `rotor.wings` in 1..=8, `rotor.dihedral_deg` within ±80, the fold
    /// inside the span and within ±90°.
    pub fn validate(&self) -> Result<()> {
        let max = MAX_WINGS as u64;
        if !(1..=max).contains(&self.wings) {
            return Err(Error::invalid(
                "rotor.wings",
                self.wings,
                format!("must be in 1..={max}"),
            ));
        }
        let d = MAX_DIHEDRAL_DEG;
        if !(self.dihedral_deg.is_finite() && self.dihedral_deg.abs() <= d) {
            return Err(Error::invalid(
                "rotor.dihedral_deg",
                self.dihedral_deg,
                format!(
                    "must be a finite number in -{d}..={d} (at 90 every wing stands on the axis)"
                ),
            ));
        }
        let f = self.fold_station;
        if !(f.is_finite() && f > 0.0 && f < 1.0) {
            return Err(Error::invalid(
                "rotor.fold_station",
                f,
                "must be a fraction of the span strictly between 0 and 1",
            ));
        }
        if !(self.fold_deg.is_finite() && self.fold_deg.abs() <= 90.0) {
            return Err(Error::invalid(
                "rotor.fold_deg",
                self.fold_deg,
                "must be a finite number in -90..=90",
            ));
        }
        for (i, h) in self.hinges.iter().enumerate() {
            if !(h.station.is_finite() && h.station > 0.0 && h.station < 1.0) {
                return Err(Error::invalid(
                    format!("rotor.hinges[{i}].station"),
                    h.station,
                    "must be a fraction of the span strictly between 0 and 1",
                ));
            }
            if !(h.angle_deg.is_finite() && h.angle_deg.abs() <= 180.0) {
                return Err(Error::invalid(
                    format!("rotor.hinges[{i}].angle_deg"),
                    h.angle_deg,
                    "must be a finite number in -180..=180",
                ));
            }
        }
        if !(self.incidence_deg.is_finite() && self.incidence_deg.abs() <= 45.0) {
            return Err(Error::invalid(
                "rotor.incidence_deg",
                self.incidence_deg,
                "must be a finite number in -45..=45",
            ));
        }
        if let Some(sp) = &self.spine {
            let nonneg = [
                ("rotor.spine.root_offset_mm", sp.root_offset_mm),
                ("rotor.spine.root_length_mm", sp.root_length_mm),
                ("rotor.spine.arc_length_mm", sp.arc_length_mm),
            ];
            for (k, v) in nonneg {
                if !(v.is_finite() && (0.0..=1e4).contains(&v)) {
                    return Err(Error::invalid(k, v, "must be a length in 0..=10000 mm"));
                }
            }
            if !(sp.base_angle_deg.is_finite() && (0.0..=90.0).contains(&sp.base_angle_deg)) {
                return Err(Error::invalid(
                    "rotor.spine.base_angle_deg",
                    sp.base_angle_deg,
                    "must be an angle from the spin axis in 0..=90",
                ));
            }
            if !(sp.arc_radius_mm.is_finite() && sp.arc_radius_mm >= 0.1 && sp.arc_radius_mm <= 1e7)
            {
                return Err(Error::invalid(
                    "rotor.spine.arc_radius_mm",
                    sp.arc_radius_mm,
                    "must be a radius of curvature in 0.1..=1e7 mm (10000 is all but straight)",
                ));
            }
            if !(1..=512).contains(&sp.arc_hinges) {
                return Err(Error::invalid(
                    "rotor.spine.arc_hinges",
                    sp.arc_hinges,
                    "must be in 1..=512",
                ));
            }
            if sp.arc_length_mm / sp.arc_radius_mm > 2.0 * std::f64::consts::PI {
                return Err(Error::invalid(
                    "rotor.spine.arc_length_mm",
                    sp.arc_length_mm,
                    format!(
                        "turns the arc by more than a full circle at rotor.spine.arc_radius_mm = {}",
                        sp.arc_radius_mm
                    ),
                ));
            }
        }
        Ok(())
    }
}
