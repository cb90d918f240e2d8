//! The sections of a configuration file that say how the seed flies —
//! fluid, aerodynamics, start, integrator, analysis, output, units, wind
//! and release — one type each, with their defaults (the `thesis`
//! preset). The seed's own sections are in `seed_sections.rs`.

use super::terms::TermValues;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// `[fluid]`: the quiescent fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidConfig {
    /// Seed density over fluid density `rho = rho_s/rho_f`. Default 300.
    pub density_ratio: f64,
    /// Whether buoyancy (`V_s` in fluid units) offsets gravity. Default true.
    pub buoyancy: bool,
    /// The fluid's added mass (MODEL §15.5): `"auto"` (the default: on
    /// when the seed's mean density is under 10 times the fluid's), `"on"`
    /// or `"off"`.
    #[serde(skip_serializing_if = "AddedMassRule::is_auto")]
    pub added_mass: AddedMassRule,
}

/// `fluid.added_mass`: when the fluid's added mass joins the seed's
/// inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AddedMassRule {
    /// On when the seed's mean density is under 10 times the fluid's
    /// (water), off in air.
    #[default]
    Auto,
    /// Always.
    On,
    /// Never.
    Off,
}

impl AddedMassRule {
    fn is_auto(&self) -> bool {
        *self == AddedMassRule::Auto
    }
}

impl Default for FluidConfig {
    fn default() -> Self {
        FluidConfig {
            density_ratio: 300.0,
            buoyancy: true,
            added_mass: AddedMassRule::Auto,
        }
    }
}

/// Name of the polar in `aero.polar`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PolarKind {
    /// Dickinson, Lehmann & Sane (1999) revolving-wing fits, folded to the full circle.
    Dickinson1999,
    /// `C_L = a sin 2α`, `C_D = b − c cos 2α` (`[aero.sinusoidal]`).
    Sinusoidal,
    /// A CSV table (`aero.table`).
    Table,
    /// The Dickinson et al. (1999) fits blended, with a continuous first
    /// derivative, into the flat-plate normal-force law near 0° and 90°.
    Dickinson1999Smooth,
}

/// How each span strip takes its share of the wing, `aero.strip_rule`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StripRule {
    /// The thesis's: the chord at the strip's middle, the load there.
    #[default]
    Midpoint,
    /// Two load points per strip, at the nodes of the two-point Gauss
    /// rule of the measure `c(y) dy` on the strip: exact for a load per
    /// unit chord that is cubic along the strip, whatever the chord does
    /// inside it (the tip, the nut). Fourth order in the strip width where
    /// the load is smooth; costs like `2N` midpoint strips.
    Gauss,
}

/// Induced inflow model in `aero.inflow` (MODEL §11.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InflowKind {
    /// No induced velocity (the thesis).
    #[default]
    None,
    /// Quasi-steady momentum theory for the disk the wing tip sweeps.
    Momentum,
}

/// `[aero]`: blade-element aerodynamics (MODEL §5). Its keys are those
/// below and those the terms declare ([`TermValues`], which refuses any
/// other key, as `deny_unknown_fields` does for the other sections).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AeroConfig {
    /// Whether aerodynamic loads act at all (false: a rigid body in vacuum,
    /// for physics checks). Default true.
    pub enabled: bool,
    /// Number of equal span strips `N`. Default 100.
    pub strips: usize,
    /// `"midpoint"` (default, the thesis's) or `"gauss"`: how a strip
    /// carries its part of the wing (see [`StripRule`]).
    pub strip_rule: StripRule,
    /// `"dickinson1999"` (default), `"dickinson1999-smooth"`, `"sinusoidal"`
    /// or `"table"`.
    pub polar: PolarKind,
    /// Constant quarter-chord pitching-moment coefficient `C_m`, used unless
    /// the table gives a `cm` column. Default -0.01.
    pub cm: f64,
    /// Parameters of the sinusoidal polar (`[aero.sinusoidal]`).
    pub sinusoidal: SinusoidalConfig,
    /// CSV file `alpha_deg, cl, cd[, cm]` for `polar = "table"`; relative
    /// paths are taken from the directory of the configuration file, or the
    /// working directory for `--set`. Default: unset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table: Option<PathBuf>,
    /// The switches and coefficients the optional terms declare
    /// (`nut_drag`, `nut_cd`, `rod_drag`, `rod_cd`, `spanwise_friction`,
    /// `spanwise_cf`, …; MODEL §11), each term's in its own file in
    /// `model/terms/`: all off by default. Written among the other keys.
    #[serde(flatten)]
    pub terms: TermValues,
    /// `"none"` (default) or `"momentum"` (MODEL §11.4).
    pub inflow: InflowKind,
    /// Prandtl's tip-loss factor on every strip; needs `inflow =
    /// "momentum"` (MODEL §11.5). Default false.
    pub tip_loss: bool,
    /// The drag scale `k_D` of the polar: `C_D → k_D C_D` (MODEL §15.4).
    /// Default 1.
    #[serde(skip_serializing_if = "is_one")]
    pub drag_scale: f64,
    /// The angle shift `Δα` of the polar [deg]: `C(α) → C(α + Δα)`, the
    /// usual stand-in for a section's camber (MODEL §15.4). Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub alpha_shift_deg: f64,
    /// The section's relative camber `h/c` (a parabolic or shallow
    /// circular-arc camber line of height `h`): by thin-aerofoil theory the
    /// polar is read at `α + 2h/c` and `C_m` about the quarter chord gains
    /// `−π h/c` (MODEL §15.4). Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub camber: f64,
    /// Where along the chord a strip takes its normal velocity (MODEL
    /// §15.3): `"quarter-chord"` (default, the thesis's) or
    /// `"three-quarter-chord"` (thin-aerofoil theory's rule for a section
    /// pitching about its span).
    #[serde(skip_serializing_if = "Kinematics::is_default")]
    pub kinematics: Kinematics,
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// `aero.kinematics`: the chord point whose normal velocity sets a strip's
/// angle of attack (the force always acts at the quarter chord).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Kinematics {
    /// The quarter chord (the thesis's).
    #[default]
    QuarterChord,
    /// The three-quarter chord (Pistolesi's theorem; equivalently the
    /// quarter chord plus the rotational circulation of Sane & Dickinson
    /// 2002).
    ThreeQuarterChord,
}

impl Kinematics {
    fn is_default(&self) -> bool {
        *self == Kinematics::QuarterChord
    }
}

impl Default for AeroConfig {
    fn default() -> Self {
        AeroConfig {
            enabled: true,
            strips: 100,
            strip_rule: StripRule::Midpoint,
            polar: PolarKind::Dickinson1999,
            cm: -0.01,
            sinusoidal: SinusoidalConfig::default(),
            table: None,
            terms: TermValues::default(),
            inflow: InflowKind::None,
            tip_loss: false,
            drag_scale: 1.0,
            alpha_shift_deg: 0.0,
            camber: 0.0,
            kinematics: Kinematics::QuarterChord,
        }
    }
}

/// `[aero.sinusoidal]`: `C_L = a sin 2α`, `C_D = b − c cos 2α`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SinusoidalConfig {
    /// Lift amplitude `a`. Default 1.8.
    pub a: f64,
    /// Mean drag `b`. Default 1.9.
    pub b: f64,
    /// Drag amplitude `c`. Default 1.5.
    pub c: f64,
}

impl Default for SinusoidalConfig {
    fn default() -> Self {
        SinusoidalConfig {
            a: 1.8,
            b: 1.9,
            c: 1.5,
        }
    }
}

/// `[initial]`: initial conditions (MODEL §6.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// Initial spin about the up-pointing `z_B` of the flat-lying seed
    /// [sqrt(g/c)]. Default 1.0. Ignored when `state` is given.
    pub omega0: f64,
    /// Optional full initial state, replacing the nominal one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub state: Option<InitialState>,
}

impl Default for InitialConfig {
    fn default() -> Self {
        InitialConfig {
            omega0: 1.0,
            state: None,
        }
    }
}

/// `[initial.state]`: a full initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// CG position in the lab frame [c].
    pub x_lab: [f64; 3],
    /// CG velocity in the lab frame [sqrt(g c)].
    pub u_lab: [f64; 3],
    /// Attitude quaternion `(w, x, y, z)` mapping body to lab vectors;
    /// normalised on use.
    pub q: [f64; 4],
    /// Angular velocity in the body frame [sqrt(g/c)].
    pub omega_body: [f64; 3],
}

/// Integration method (`integrator.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodKind {
    /// 4-step Adams–Bashforth, started with three RK4 steps (default).
    Ab4,
    /// Classical fixed-step Runge–Kutta 4.
    Rk4,
    /// Dormand–Prince 5(4) at fixed step (its 5th-order solution, no control).
    Dp5,
    /// Dormand–Prince 5(4) with error control and dense output.
    Adaptive,
}

impl MethodKind {
    /// The name used in configuration files.
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Ab4 => "ab4",
            MethodKind::Rk4 => "rk4",
            MethodKind::Dp5 => "dp5",
            MethodKind::Adaptive => "adaptive",
        }
    }
}

/// `[integrator]`: time integration (MODEL §6.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorConfig {
    /// `"ab4"` (default), `"rk4"`, `"dp5"` or `"adaptive"`.
    pub method: MethodKind,
    /// Time step of the fixed-step methods, and the analysis sampling
    /// interval of the adaptive one [sqrt(c/g)]. Default 0.01.
    pub dt: f64,
    /// End time [sqrt(c/g)]. Default 60.
    pub t_end: f64,
    /// Relative tolerance of the adaptive method. Default 1e-8.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive method. Default 1e-10.
    pub atol: f64,
    /// Write every n-th analysis sample to `timeseries.csv`. Default 1.
    pub output_every: usize,
    /// Most steps of the time grid (`t_end / dt`) a run may take; a larger
    /// grid is refused before anything runs (it is almost always a `dt`
    /// typo). Default 100 000 000 (about two minutes of work).
    pub max_steps: u64,
    /// RK4's step from the time `late_from` on, once the seed's spin has
    /// settled [sqrt(c/g)]; 0 (default): `dt` throughout. The fast
    /// accuracy of `samara disperse` sets it (MODEL §12.5).
    pub late_dt: f64,
    /// When `late_dt` takes over [sqrt(c/g)]. Default 0.
    pub late_from: f64,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            method: MethodKind::Ab4,
            dt: 0.01,
            t_end: 60.0,
            rtol: 1e-8,
            atol: 1e-10,
            output_every: 1,
            max_steps: 100_000_000,
            late_dt: 0.0,
            late_from: 0.0,
        }
    }
}

/// `[analysis]`: steady averages and outcome classification (MODEL §7.2–7.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnalysisConfig {
    /// Number `K` of complete revolutions ending at the end of the run over
    /// which steady values are averaged. Default 1.
    pub average_revolutions: usize,
    /// Number of revolutions in the judged window at the end of the run (the
    /// last quarter of the run when fewer were done). Default 5.
    pub judge_revolutions: usize,
    /// Minimum number of revolutions for autorotation. Default 3.
    pub min_revolutions: f64,
    /// Tip speed ratio below which the spin counts as lost. Default 0.5.
    pub lambda_min: f64,
    /// Coning angle magnitude above which the seed counts as tumbling [deg]. Default 75.
    pub beta_max_deg: f64,
    /// Relative difference of the last two revolution averages of `w_d` and
    /// `Ω` below which autorotation counts as steady. Default 1e-3.
    pub steady_tol: f64,
    /// Largest relative peak-to-peak variation of `w_d` and `Ω` over the
    /// last revolution for "steady"; a larger one is a wobble ("oscillating")
    /// even when revolution averages agree (a limit cycle whose period is
    /// close to the spin period averages out per revolution). Default 1e-2.
    pub amplitude_tol: f64,
    /// Stop early once the run is classified steady. Default false.
    pub stop_when_steady: bool,
    /// Stop early once the seed has been tumbling (or without spin) for
    /// `tumble_time` without interruption. Default true.
    pub stop_when_tumbling: bool,
    /// Persistence that makes tumbling or spin loss certain [sqrt(c/g)]. Default 5.
    pub tumble_time: f64,
}

impl Default for AnalysisConfig {
    fn default() -> Self {
        AnalysisConfig {
            average_revolutions: 1,
            judge_revolutions: 5,
            min_revolutions: 3.0,
            lambda_min: 0.5,
            beta_max_deg: 75.0,
            steady_tol: 1e-3,
            amplitude_tol: 1e-2,
            stop_when_steady: false,
            stop_when_tumbling: true,
            tumble_time: 5.0,
        }
    }
}

/// `[output]`: what `samara run` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Write `timeseries.csv`. Default true.
    pub timeseries: bool,
    /// Draw figures and `report.html`. Default true.
    pub plots: bool,
    /// Largest estimated size of `timeseries.csv` a run may write [bytes];
    /// a larger estimate is refused before anything is written. Raise it,
    /// or write fewer samples with `integrator.output_every`. Default
    /// 1 000 000 000 (1 GB).
    pub max_bytes: u64,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            timeseries: true,
            plots: true,
            max_bytes: 1_000_000_000,
        }
    }
}

/// `[units]`: dimensional scales; when present, runs add SI columns and an
/// SI summary. The solver itself stays non-dimensional.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UnitsConfig {
    /// Maximum chord `c` [m]. Default 0.01.
    pub chord_m: f64,
    /// Gravitational acceleration [m/s^2]. Default 9.81.
    pub g: f64,
    /// Fluid density [kg/m^3]. Default 1.204 (air at 20 °C).
    pub fluid_density: f64,
    /// Kinematic viscosity `ν` [m²/s], for the strips' Reynolds numbers
    /// (MODEL §15.4). Default: water's 1.0e-6 when `fluid_density` is at
    /// least 500 kg/m³ (a liquid), else air's 1.5e-5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<f64>,
}

/// The fluid density from which `units.viscosity` defaults to water's
/// [kg/m³]: no gas at ordinary pressure comes near it, every common
/// liquid is above it.
pub const LIQUID_DENSITY: f64 = 500.0;

impl Default for UnitsConfig {
    fn default() -> Self {
        UnitsConfig {
            chord_m: 0.01,
            g: 9.81,
            fluid_density: 1.204,
            viscosity: None,
        }
    }
}

impl UnitsConfig {
    /// The velocity scale `sqrt(g c)` [m/s].
    pub fn velocity_m_s(&self) -> f64 {
        (self.g * self.chord_m).sqrt()
    }

    /// The kinematic viscosity `ν` [m²/s]: the given one, or water's
    /// (1.0e-6, at 20 °C) for a fluid at least 500 kg/m³ dense and air's
    /// (1.5e-5, at 20 °C) otherwise.
    pub fn kinematic_viscosity(&self) -> f64 {
        self.viscosity
            .unwrap_or(if self.fluid_density >= LIQUID_DENSITY {
                1.0e-6
            } else {
                1.5e-5
            })
    }

    /// The rate scale `sqrt(g/c)` [rad/s].
    pub fn rate_rad_s(&self) -> f64 {
        (self.g / self.chord_m).sqrt()
    }
}

/// Mean wind profile in `wind.model` (MODEL §12.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WindModel {
    /// Still air (the thesis).
    #[default]
    None,
    /// The same wind everywhere: `wind.speed` toward `wind.direction_deg`.
    Uniform,
    /// Neutral surface layer, `U(Z) = (u*/κ) ln((Z − d)/z_0)`.
    Log,
    /// Power law, `U(Z) = U_ref (Z/Z_ref)^p`.
    Power,
    /// A forest or crop of height `wind.canopy_height`: the wind decays
    /// exponentially into it and follows the log profile above (MODEL §12.6).
    Canopy,
}

/// Turbulence model in `wind.turbulence` (MODEL §12.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceKind {
    /// No fluctuations.
    #[default]
    None,
    /// Independent Ornstein–Uhlenbeck velocity fluctuations along the path.
    Ou,
    /// Thomson's (1987) well-mixed Lagrangian stochastic model: variances
    /// and time scale that change with height (MODEL §12.6).
    Lsm,
}

/// `[wind]`: the ambient air (MODEL §12). Heights above the ground `Z` and
/// lengths in `c`, speeds in `sqrt(g c)`, times in `sqrt(c/g)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// `"none"` (default), `"uniform"`, `"log"` or `"power"`.
    pub model: WindModel,
    /// Uniform speed, or `U_ref` at `z_ref` for `"power"`. Default 0.
    pub speed: f64,
    /// Direction the air moves toward, from `x_L` toward `y_L` [deg].
    /// Default 0.
    pub direction_deg: f64,
    /// Friction velocity `u*` of `"log"` (and the default σ's). Default 0.
    pub u_star: f64,
    /// Roughness length `z_0` of `"log"`. Default 1.
    pub roughness: f64,
    /// Displacement height `d` of `"log"`. Default 0.
    pub displacement: f64,
    /// Exponent `p` of `"power"`. Default 0.14.
    pub exponent: f64,
    /// Reference height `Z_ref` of `"power"`. Default 300.
    pub z_ref: f64,
    /// `"none"` (default), `"ou"` or `"lsm"`.
    pub turbulence: TurbulenceKind,
    /// Standard deviations of the fluctuations along, across the mean wind
    /// and vertically; default `2.4 u*`, `1.9 u*`, `1.25 u*` (neutral
    /// surface layer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma_u: Option<f64>,
    /// See `sigma_u`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma_v: Option<f64>,
    /// See `sigma_u`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma_w: Option<f64>,
    /// Lagrangian time scale `T_L` of the fluctuations. Default 10.
    pub lagrangian_time: f64,
    /// Seed of the turbulence generator. Default 0.
    pub seed: u64,
    /// Canopy height `h` of `"canopy"` [c]; 0: no canopy (the log wind).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_height: Option<f64>,
    /// The same in metres (needs `[units]`); give one or the other.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_height_m: Option<f64>,
    /// Attenuation `a` of the wind inside the canopy,
    /// `U = U_h e^{a (Z/h − 1)}`. Default 3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_attenuation: Option<f64>,
    /// Displacement height of the log profile above the canopy, as a
    /// fraction of `h`. Default 0.67.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_displacement: Option<f64>,
    /// Roughness length above the canopy, as a fraction of `h`. Default 0.1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_roughness: Option<f64>,
    /// Attenuation `α` of the fluctuations' standard deviations inside
    /// the canopy, `σ = σ_h e^{α (Z/h − 1)}`. Default 1.5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_sigma_attenuation: Option<f64>,
    /// Lagrangian time inside the canopy, `T_L u*/h`. Default 0.3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub canopy_lagrangian_time: Option<f64>,
    /// Csanady's `β` of the crossing-trajectory effect in `"lsm"` (a seed
    /// falling at `w_s` sees `T_L / sqrt(1 + (β w_s/σ_w)²)`); 0: off.
    /// Default 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossing_beta: Option<f64>,
}

impl Default for WindConfig {
    fn default() -> Self {
        WindConfig {
            model: WindModel::None,
            speed: 0.0,
            direction_deg: 0.0,
            u_star: 0.0,
            roughness: 1.0,
            displacement: 0.0,
            exponent: 0.14,
            z_ref: 300.0,
            turbulence: TurbulenceKind::None,
            sigma_u: None,
            sigma_v: None,
            sigma_w: None,
            lagrangian_time: 10.0,
            seed: 0,
            canopy_height: None,
            canopy_height_m: None,
            canopy_attenuation: None,
            canopy_displacement: None,
            canopy_roughness: None,
            canopy_sigma_attenuation: None,
            canopy_lagrangian_time: None,
            crossing_beta: None,
        }
    }
}

/// `[release]`: where the seed starts above the ground (MODEL §12.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ReleaseConfig {
    /// Release height of G above the ground [c]; unset: no ground.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// The same in metres (needs `[units]`); give one or the other.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Draw the release attitude at random (uniform over rotations) per
    /// ensemble member, from `wind.seed`. Default false.
    pub random_attitude: bool,
}
