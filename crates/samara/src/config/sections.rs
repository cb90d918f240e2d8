//! The sections of a configuration file, one type each, with their
//! defaults (the `thesis` preset).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// `[geometry]`: the parametric seed of MODEL §3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometryConfig {
    /// Nut semi-major axis `r_n` (nut radius in the wing plane) [c]. Default 0.3.
    pub nut_radius: f64,
    /// Nut oblateness `h_n/r_n` (semi-minor axis along z over `r_n`), in (0, 1]. Default 0.44.
    pub nut_oblateness: f64,
    /// Spanwise position of the maximum chord `R = y*/b`, in (0, 1). Default 0.54.
    pub max_chord_position: f64,
    /// Wing thickness `t_w` [c]. Default 0.0035.
    pub wing_thickness: f64,
    /// Nut density over seed density `rho_nut/rho_s`. Default 1.
    pub nut_density_ratio: f64,
    /// The leading-edge rod (`[geometry.rod]`).
    pub rod: RodConfig,
}

impl Default for GeometryConfig {
    fn default() -> Self {
        GeometryConfig {
            nut_radius: 0.3,
            nut_oblateness: 0.44,
            max_chord_position: 0.54,
            wing_thickness: 0.0035,
            nut_density_ratio: 1.0,
            rod: RodConfig::default(),
        }
    }
}

/// `[measured]`: a seed from its bench measurements (MODEL §13), in SI
/// units (mm, mg). When present it replaces the parametric `[geometry]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasuredConfig {
    /// Where the measurements come from (free text, kept with results).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The silhouette of the whole seed as a closed polygon `[x, y]` [mm],
    /// `y` along the span from the nut end to the tip, `x` from the leading
    /// to the trailing edge, any origin (`samara seed` writes it from a CSV).
    pub outline_mm: Vec<[f64; 2]>,
    /// Instead of `outline_mm`: a CSV of the outline (`x_mm,y_mm`), relative
    /// to the configuration file; read when the configuration is resolved,
    /// which then holds the points.
    #[serde(skip_serializing)]
    pub outline_csv: Option<PathBuf>,
    /// Total mass [mg].
    pub mass_mg: f64,
    /// Nut length along the span [mm].
    pub nut_length_mm: f64,
    /// Nut width along the chord [mm].
    pub nut_width_mm: f64,
    /// Nut thickness normal to the wing [mm].
    pub nut_thickness_mm: f64,
    /// Nut mass [mg]; or give `cg_mm`, from which it follows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nut_mass_mg: Option<f64>,
    /// The seed's balance point along the span, from the nut end [mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cg_mm: Option<f64>,
    /// Leading-edge vein diameter [mm]; 0 (default): no vein.
    pub vein_diameter_mm: f64,
    /// The vein's share of the wing's mass (nut excluded), in [0, 1).
    pub vein_share: f64,
    /// The vein's length over the distance from the nut centre to the tip.
    /// Default 0.8 (as the thesis's rod).
    pub vein_length_fraction: f64,
    /// Mean wing thickness, for the seed's volume (buoyancy) [mm]. Default 0.1.
    pub wing_thickness_mm: f64,
    /// A uniform scale of the whole seed: lengths times `scale`, masses
    /// times `scale³`. Default 1.
    pub scale: f64,
    /// Mass added at the nut after weighing [mg] (a perturbation, as a
    /// drop of glue or water on the nut). Default 0.
    pub added_mass_mg: f64,
    /// The share of the wing's area (outline less the nut) kept when the
    /// wing is cut square across the span from the tip, in (0, 1]; the cut
    /// removes the lamina and vein beyond it with their mass. Default 1.
    pub wing_area_kept: f64,
}

impl Default for MeasuredConfig {
    fn default() -> Self {
        MeasuredConfig {
            source: None,
            outline_mm: Vec::new(),
            outline_csv: None,
            mass_mg: 0.0,
            nut_length_mm: 0.0,
            nut_width_mm: 0.0,
            nut_thickness_mm: 0.0,
            nut_mass_mg: None,
            cg_mm: None,
            vein_diameter_mm: 0.0,
            vein_share: 0.0,
            vein_length_fraction: 0.8,
            wing_thickness_mm: 0.1,
            scale: 1.0,
            added_mass_mg: 0.0,
            wing_area_kept: 1.0,
        }
    }
}

/// `[geometry.rod]`: the leading-edge rod (LER).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RodConfig {
    /// Whether the seed has a rod at all. Default true.
    pub enabled: bool,
    /// Rod diameter `D_LER` [c]. Default 0.03.
    pub diameter: f64,
    /// Rod length over span, `L_LER/b`. Default 0.8.
    pub length_fraction: f64,
    /// Chordwise displacement of the rod centroid from its nominal position
    /// `x = -r_n` (positive towards the trailing edge) [c]. Default 0.
    pub dx: f64,
    /// Spanwise displacement of the rod centroid from its nominal position
    /// `y = 0.4 b` (positive towards the tip) [c]. Default 0.
    pub dy: f64,
    /// Rod density over seed density `rho_LER/rho_s`. Default 5 (MODEL §10.1).
    pub density_ratio: f64,
    /// Rod mass fraction `f = m_LER/m_s` (MODEL §4.7). When set, the rod and
    /// nut densities are tuned so that the total mass and all volumes stay
    /// those of the densities above. Default: unset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_fraction: Option<f64>,
}

impl Default for RodConfig {
    fn default() -> Self {
        RodConfig {
            enabled: true,
            diameter: 0.03,
            length_fraction: 0.8,
            dx: 0.0,
            dy: 0.0,
            density_ratio: 5.0,
            mass_fraction: None,
        }
    }
}

/// Where the inertia tensor comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InertiaSource {
    /// Exact integration of the geometry (MODEL §4.3).
    Geometry,
    /// Imposed principal moments and `gamma` (`[mass.principal]`).
    Principal,
    /// Imposed full tensor in B axes (`[mass.tensor]`).
    Tensor,
}

/// Where the centre of gravity comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CgSource {
    /// Computed from the parts (MODEL §4.2).
    Geometry,
    /// Imposed `(mass.cg_x, mass.cg_y)` in the C frame.
    Fixed,
}

/// `[mass]`: overrides of the computed mass properties (MODEL §4.5). The
/// overrides are independent: imposing the CG does not change the inertia
/// and vice versa. The aerodynamics always use the geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MassConfig {
    /// `"geometry"` (exact, default of `thesis-geometry`), `"principal"`
    /// (default of `thesis`) or `"tensor"`.
    pub inertia: InertiaSource,
    /// Imposed principal moments and angle, used when `inertia = "principal"`.
    /// Default: the thesis's Table 2.2.
    pub principal: PrincipalInertia,
    /// Imposed tensor about G in B axes, used when `inertia = "tensor"`.
    /// Default: Table 2.2 expressed in B axes.
    pub tensor: TensorInertia,
    /// `"geometry"` (default) or `"fixed"` (use `cg_x`, `cg_y`).
    pub cg: CgSource,
    /// Imposed CG x in the C frame [c], used when `cg = "fixed"`. Default -0.018647 (nominal).
    pub cg_x: f64,
    /// Imposed CG y in the C frame [c], used when `cg = "fixed"`. Default 0.191464 (nominal).
    pub cg_y: f64,
    /// Imposed total mass `m_s` [rho_s c^3]. Default: unset (from the geometry).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total: Option<f64>,
}

impl Default for MassConfig {
    fn default() -> Self {
        MassConfig {
            inertia: InertiaSource::Geometry,
            principal: PrincipalInertia::default(),
            tensor: TensorInertia::default(),
            cg: CgSource::Geometry,
            cg_x: -0.018647,
            cg_y: 0.191464,
            total: None,
        }
    }
}

/// `[mass.principal]`: principal moments [rho_s c^5] and the angle `gamma`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrincipalInertia {
    /// Chordwise principal moment `I_px`. Default 0.0201.
    #[serde(rename = "I_px")]
    pub i_px: f64,
    /// Spanwise principal moment `I_py`. Default 0.0017.
    #[serde(rename = "I_py")]
    pub i_py: f64,
    /// Normal principal moment `I_pz`. Default 0.0215.
    #[serde(rename = "I_pz")]
    pub i_pz: f64,
    /// Rotation about `+z` from `y_C` to the spanwise principal axis [deg],
    /// positive towards the leading edge (MODEL §4.4). Default 9.5797.
    pub gamma_deg: f64,
}

impl Default for PrincipalInertia {
    fn default() -> Self {
        PrincipalInertia {
            i_px: 0.0201,
            i_py: 0.0017,
            i_pz: 0.0215,
            gamma_deg: 9.5797,
        }
    }
}

/// `[mass.tensor]`: tensor elements about G in B axes [rho_s c^5]
/// (`xy` is `-∫ x y dm`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TensorInertia {
    /// `I_xx`. Default 0.0195904.
    pub xx: f64,
    /// `I_yy`. Default 0.0022096.
    pub yy: f64,
    /// `I_zz`. Default 0.0215.
    pub zz: f64,
    /// `I_xy`. Default 0.0030194.
    pub xy: f64,
    /// `I_xz`. Default 0.
    pub xz: f64,
    /// `I_yz`. Default 0.
    pub yz: f64,
}

impl Default for TensorInertia {
    fn default() -> Self {
        TensorInertia {
            xx: 0.0195904,
            yy: 0.0022096,
            zz: 0.0215,
            xy: 0.0030194,
            xz: 0.0,
            yz: 0.0,
        }
    }
}

/// `[fluid]`: the quiescent fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidConfig {
    /// Seed density over fluid density `rho = rho_s/rho_f`. Default 300.
    pub density_ratio: f64,
    /// Whether buoyancy (`V_s` in fluid units) offsets gravity. Default true.
    pub buoyancy: bool,
}

impl Default for FluidConfig {
    fn default() -> Self {
        FluidConfig {
            density_ratio: 300.0,
            buoyancy: true,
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

/// `[aero]`: blade-element aerodynamics (MODEL §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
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
    /// Drag on the nut as a spheroid (MODEL §11.1). Default false.
    pub nut_drag: bool,
    /// Drag coefficient of the nut on its projected area. Default 0.5.
    pub nut_cd: f64,
    /// Cross-flow drag on the leading-edge rod (MODEL §11.2). Default false.
    pub rod_drag: bool,
    /// Drag coefficient of the rod on `D_LER` × length. Default 1.2.
    pub rod_cd: f64,
    /// Skin friction of the spanwise flow on both wing faces (MODEL §11.3).
    /// Default false.
    pub spanwise_friction: bool,
    /// Skin-friction coefficient. Default 0.02.
    pub spanwise_cf: f64,
    /// `"none"` (default) or `"momentum"` (MODEL §11.4).
    pub inflow: InflowKind,
    /// Prandtl's tip-loss factor on every strip; needs `inflow =
    /// "momentum"` (MODEL §11.5). Default false.
    pub tip_loss: bool,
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
            nut_drag: false,
            nut_cd: 0.5,
            rod_drag: false,
            rod_cd: 1.2,
            spanwise_friction: false,
            spanwise_cf: 0.02,
            inflow: InflowKind::None,
            tip_loss: false,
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
}

impl Default for UnitsConfig {
    fn default() -> Self {
        UnitsConfig {
            chord_m: 0.01,
            g: 9.81,
            fluid_density: 1.204,
        }
    }
}

impl UnitsConfig {
    /// The velocity scale `sqrt(g c)` [m/s].
    pub fn velocity_m_s(&self) -> f64 {
        (self.g * self.chord_m).sqrt()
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
    /// `"none"` (default) or `"ou"`.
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

/// `[rotor]`: several wings about the nut (MODEL §14). The default, one
/// flat wing, is the seed of MODEL §3–§13 and is not written out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotorConfig {
    /// Number of identical wings `N`, spaced evenly about the nut's axis
    /// (1–8). Default 1.
    pub wings: u64,
    /// Dihedral of every wing about its root line [deg], positive with the
    /// tips raised toward `+z_C` (the wing's upper side). Default 0.
    pub dihedral_deg: f64,
    /// Where each wing is folded, as a fraction of its span from the root
    /// end, in (0, 1); the fold line runs across the wing, along `x_C`.
    /// Default 0.5 (used only with a fold angle).
    pub fold_station: f64,
    /// The angle the part of each wing beyond the fold is bent about the
    /// fold line [deg], positive toward `+z_C` (further up, as the sepals of
    /// Rabault et al. 2019). Default 0: no fold.
    pub fold_deg: f64,
}

impl Default for RotorConfig {
    fn default() -> Self {
        RotorConfig {
            wings: 1,
            dihedral_deg: 0.0,
            fold_station: 0.5,
            fold_deg: 0.0,
        }
    }
}

impl RotorConfig {
    /// One flat wing: the default, left out of a written configuration.
    pub fn is_single(&self) -> bool {
        *self == RotorConfig::default()
    }
}
