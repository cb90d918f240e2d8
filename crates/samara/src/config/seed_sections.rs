//! The sections of a configuration file that describe the seed — its
//! parametric geometry, a measured specimen, the rod, the mass model and
//! the rotor — one type each, with their defaults (the `thesis` preset).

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
    /// The volume the seed displaces [mm³], when the nut ellipsoid plus the
    /// wing's area times its thickness is not it (a hollow nut that floods
    /// counts its shell only; MODEL §15.5). Default: that sum.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volume_mm3: Option<f64>,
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
            volume_mm3: None,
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
    /// More hinges along every wing's spine (MODEL §15.1), each a station
    /// (a fraction of the span from the root end, as `fold_station`) and an
    /// angle [deg] positive toward `+z_C`; with the fold, in order of
    /// station. Default none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub hinges: Vec<HingeConfig>,
    /// A curved spine (MODEL §15.1): a straight root and a circular arc,
    /// resolved into hinges. Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spine: Option<SpineConfig>,
    /// A pitch of every section about its own span line [deg], nose up
    /// (leading edge toward `+z_C`) positive (MODEL §15.2). Default 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub incidence_deg: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// One hinge of `rotor.hinges`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HingeConfig {
    /// Span station, a fraction of the span from the root end, in (0, 1).
    pub station: f64,
    /// Turn of the wing beyond it [deg], in -180..=180.
    pub angle_deg: f64,
}

/// `[rotor.spine]`: a wing's spine as a straight root leaving the nut at a
/// base angle from the spin axis, then a circular arc bending outward and
/// down (Rabault, Fauli & Carlson 2019), in mm along the flat wing's span.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpineConfig {
    /// Distance of the spine's start from the spin axis [mm]: where, on the
    /// flat wing's span line from the nut centre, the root turns up. Default 0.
    pub root_offset_mm: f64,
    /// Angle of the straight root from the spin axis `+z_C` [deg], in
    /// [0, 90]: 0 points straight up the axis, 90 lies in the rotor plane.
    /// Default 90.
    pub base_angle_deg: f64,
    /// Length of the straight root [mm]. Default 0.
    pub root_length_mm: f64,
    /// Length of the arc after the root [mm]. Default 0: no arc.
    pub arc_length_mm: f64,
    /// Radius of curvature of the arc [mm] (bending outward and down:
    /// `dφ/ds = −1/R`). Default 10000 (nearly straight).
    pub arc_radius_mm: f64,
    /// Hinges the arc is resolved into (the error falls like `1/n²`).
    /// Default 32.
    pub arc_hinges: u64,
}

impl Default for SpineConfig {
    fn default() -> Self {
        SpineConfig {
            root_offset_mm: 0.0,
            base_angle_deg: 90.0,
            root_length_mm: 0.0,
            arc_length_mm: 0.0,
            arc_radius_mm: 10000.0,
            arc_hinges: 32,
        }
    }
}

impl Default for RotorConfig {
    fn default() -> Self {
        RotorConfig {
            wings: 1,
            dihedral_deg: 0.0,
            fold_station: 0.5,
            fold_deg: 0.0,
            hinges: Vec::new(),
            spine: None,
            incidence_deg: 0.0,
        }
    }
}

impl RotorConfig {
    /// One flat wing: the default, left out of a written configuration.
    pub fn is_single(&self) -> bool {
        *self == RotorConfig::default()
    }
}
